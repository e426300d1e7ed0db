#!/usr/bin/env bash
# Runs the same commands with two rotordyn binaries and compares every file they write and what
# they print, except what differs by design between two runs (wall times, the manifest).
#   scripts/compare_outputs.sh OLD_BIN NEW_BIN [WORK_DIR]
# Exit 0 when the outputs are identical, 1 with the differing files listed otherwise. Both
# binaries should be named `rotordyn` (help texts print the name they were called by).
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
  "frc --method qp --from 0.4 --to 0.7"
  "orbit --method qp --omega-bar 0.5"
  "resonances --from 0.4 --to 1.2 --points 20"
  "study STUDY"
  "--help"
  "sweep --help"
  "frc --help"
  "orbit --help"
  "study --help"
  "sweep --points 0"
  "frc --harmonics 0"
  "frc --from 2 --to 1"
  "--set bearing.ball_count=2 check"
)
status=0
for i in "${!cases[@]}"; do
  for side in old new; do
    bin=${!side}
    dir="$work/$side/$i"; rm -rf "$dir"; mkdir -p "$dir"
    # a small study: modes over two preloads, each point a child process of the binary
    printf '[study]\nanalysis = "modes"\n[study.vary]\n"preload.force_n" = [200.0, 300.0]\n' > "$dir/STUDY"
    # shellcheck disable=SC2086
    (cd "$dir" && "$bin" --quiet ${cases[$i]} --out out > stdout.txt 2> stderr.txt; echo $? > status.txt)
  done
  # wall-clock fields and the manifest (hashes of files, new fields) differ by design
  for side in old new; do
    find "$work/$side/$i" -name '*.json' -print0 | xargs -0 -r sed -i -E 's/"(wall_s|[a-z_]*wall[a-z_]*)": *[0-9.e+-]+/"\1": T/g'
    # a study point's record hashes its result, wall time included
    find "$work/$side/$i" -name point.json -print0 | xargs -0 -r sed -i -E 's/"sha256": *"[0-9a-f]+"/"sha256": H/'
    sed -i -E 's/[0-9]+\.[0-9]+ s wall/T s wall/' "$work/$side/$i/stdout.txt"
    find "$work/$side/$i/out" -name manifest.json -delete 2>/dev/null
  done
  if ! diff -rq "$work/old/$i" "$work/new/$i" >/dev/null; then
    echo "differs: ${cases[$i]}"; diff -rq "$work/old/$i" "$work/new/$i"; status=1
  else
    echo "same:    ${cases[$i]}"
  fi
done
exit $status
