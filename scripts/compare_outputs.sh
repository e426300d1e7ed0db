#!/usr/bin/env bash
# Runs the same commands with two rotordyn binaries and compares every file they write and what
# they print, except what differs by design between two runs (wall times, the manifest).
#   scripts/compare_outputs.sh OLD_BIN NEW_BIN [WORK_DIR]
# Exit 0 when the outputs are identical, 1 with the differing files listed otherwise.
set -uo pipefail
old=$(realpath "$1"); new=$(realpath "$2")
work=${3:-$(mktemp -d)}
mkdir -p "$work"
cases=(
  "check --format json"
  "modes --format json"
  "campbell --points 7"
  "sweep --from 0.5 --to 2.5 --points 6 --plot all"
  "--set excitation.unbalance_eccentricity_m=0 frc --from 1.5 --to 2.5 --harmonics 5"
  "orbit --omega-bar 0.5 --samples 1024"
)
status=0
for i in "${!cases[@]}"; do
  for side in old new; do
    bin=${!side}
    dir="$work/$side/$i"; rm -rf "$dir"; mkdir -p "$dir"
    # shellcheck disable=SC2086
    (cd "$dir" && "$bin" --quiet ${cases[$i]} --out out > stdout.txt 2> stderr.txt; echo $? > status.txt)
  done
  # wall-clock fields and the manifest (hashes of files, new fields) differ by design
  for side in old new; do
    find "$work/$side/$i" -name '*.json' -print0 | xargs -0 -r sed -i -E 's/"(wall_s|[a-z_]*wall[a-z_]*)": *[0-9.e+-]+/"\1": T/g'
    sed -i -E 's/[0-9]+\.[0-9]+ s wall/T s wall/' "$work/$side/$i/stdout.txt"
    rm -f "$work/$side/$i/out/manifest.json"
  done
  if ! diff -rq "$work/old/$i" "$work/new/$i" >/dev/null; then
    echo "differs: ${cases[$i]}"; diff -rq "$work/old/$i" "$work/new/$i"; status=1
  else
    echo "same:    ${cases[$i]}"
  fi
done
exit $status
