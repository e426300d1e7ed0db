#!/usr/bin/env bash
# A real test of the SLURM recipe (study.sbatch, merge.sbatch) on a one-node SLURM started by
# hand on 127.0.0.1: munged, slurmctld and slurmd from Debian's packages (no systemd), all
# state in a temporary folder, stopped by PID at the end. It submits a 3-task array and the
# merge with afterok, makes shard 2 fail once, checks that the merge did not run, reruns only
# shard 2 and a merge, and compares the merged files with an unsharded run (study.json
# without its wall_s fields).
#
# Needs root and the packages slurmctld slurmd slurm-client munge (installed with apt-get when
# missing and possible); otherwise it is skipped with a message (exit 0).
# Usage: examples/slurm/test_local_slurm.sh [path/to/rotordyn]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
bin=${1:-$repo/target/release/rotordyn}

skip() { echo "test_local_slurm: skipped: $*"; exit 0; }
have() { command -v slurmctld >/dev/null && command -v slurmd >/dev/null \
  && command -v sbatch >/dev/null && command -v munged >/dev/null; }
[ "$(id -u)" = 0 ] || skip "needs root (the daemons run as root here)"
if ! have && command -v apt-get >/dev/null 2>&1; then
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
    slurmctld slurmd slurm-client munge >/dev/null) || true
fi
have || skip "slurmctld, slurmd, slurm-client and munge are not installed"
if [ ! -x "$bin" ]; then
  (cd "$repo" && cargo build --release -q -p rotordyn-cli)
fi
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

t=$(mktemp -d /tmp/rotordyn-slurm.XXXXXX)
chmod 755 "$t"
pids=()
cleanup() {
  local status=$?
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [ "$status" != 0 ]; then
    echo "test_local_slurm: FAILED; logs:" >&2
    tail -n 20 "$t"/*.log "$t"/*.out 2>/dev/null >&2 || true
  fi
  rm -rf "$t"
}
trap cleanup EXIT

# munge: a key of our own, its socket in the temporary folder
mkdir -m 711 "$t/munge"
dd if=/dev/urandom of="$t/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$t/munge/munge.key"
munged --force --foreground --key-file="$t/munge/munge.key" --socket="$t/munge/socket" \
  --pid-file="$t/munge/munged.pid" --log-file="$t/munged.log" --seed-file="$t/munge/seed" \
  >"$t/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$t/munge/socket" ] && break; sleep 0.1; done
[ -S "$t/munge/socket" ] || { echo "munged did not start" >&2; exit 1; }

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
ctld_port=$(free_port)
slurmd_port=$(free_port)
mkdir -p "$t/state" "$t/spool"
cat > "$t/slurm.conf" <<EOF
ClusterName=rotordyntest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$t/munge/socket
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$t/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" >"$t/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" >"$t/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n1 || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "the node did not come up (state: '$state')" >&2; exit 1; }

# the study: 4 points of a short sweep, 3 shards (1, 1 and 2 points)
cd "$t"
cat > study.toml <<'EOF'
[study]
analysis = "sweep"
[study.options]
omega_bars = [2.0, 2.9]
direction = "up"
[study.vary]
"excitation.spin_bar" = [0.3, 0.5]
"preload.force_n" = { from = 200.0, to = 300.0, points = 2 }
EOF
"$bin" study study.toml --out "$t/reference" --quiet

# the first attempt of shard 2 fails (a node lost, say): a wrapper in place of the binary
cat > rotordyn-flaky <<EOF
#!/bin/bash
if [ "\${SLURM_ARRAY_TASK_ID:-}" = 2 ] && [ ! -e "$t/failed-once" ]; then
  touch "$t/failed-once"
  echo "shard 2: simulated failure" >&2
  exit 1
fi
exec "$bin" "\$@"
EOF
chmod +x rotordyn-flaky
export ROTORDYN=$t/rotordyn-flaky

wait_jobs() {
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  echo "jobs $1 did not finish" >&2
  squeue >&2 || true
  return 1
}
job_state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n1; }

array=$(sbatch --parsable --array=1-3 "$here/study.sbatch" study.toml "$t/out" 3)
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  "$here/merge.sbatch" "$t/out")
wait_jobs "$array,$merge"
[ -f "$t/failed-once" ] || { echo "shard 2 did not run" >&2; exit 1; }
[ -f "$t/out/shard-0001-of-0003.json" ] && [ -f "$t/out/shard-0003-of-0003.json" ] \
  || { echo "shards 1 and 3 are missing" >&2; exit 1; }
[ ! -e "$t/out/shard-0002-of-0003.json" ] || { echo "the failed shard wrote its file" >&2; exit 1; }
[ ! -e "$t/out/study.csv" ] || { echo "the merge ran after a failed shard" >&2; exit 1; }
echo "test_local_slurm: shard 2 failed, the merge did not run ($(job_state "$merge"))"
# merging by hand now names the missing shard
if "$bin" merge "$t/out" 2>"$t/merge-early.err"; then
  echo "merge succeeded with a missing shard" >&2; exit 1
fi
grep -q "shard-0002-of-0003.json" "$t/merge-early.err" \
  || { echo "the merge does not name the missing shard" >&2; cat "$t/merge-early.err" >&2; exit 1; }

# rerun only shard 2 (N stays explicit), then the merge
rerun=$(sbatch --parsable --array=2 "$here/study.sbatch" study.toml "$t/out" 3)
merge2=$(sbatch --parsable --dependency="afterok:$rerun" --kill-on-invalid-dep=yes \
  "$here/merge.sbatch" "$t/out")
wait_jobs "$rerun,$merge2"
[ -f "$t/out/study.csv" ] || { echo "the merge after the rerun wrote no study.csv ($(job_state "$merge2"))" >&2; exit 1; }
cmp "$t/reference/study.csv" "$t/out/study.csv"
cmp "$t/reference/study_points.csv" "$t/out/study_points.csv"
python3 - "$t/reference/study.json" "$t/out/study.json" <<'EOF'
import json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if "wall_s" not in k}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
a, b = (strip(json.load(open(p))) for p in sys.argv[1:3])
assert a == b, "study.json of the merge differs from the unsharded run's"
assert a["complete"] and a["points_total"] == 4
EOF
echo "test_local_slurm: ok (3-task array, shard 2 failed and rerun alone, merge = unsharded run)"
