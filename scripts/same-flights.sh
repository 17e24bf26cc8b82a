#!/usr/bin/env bash
# same-flights.sh BEFORE_BIN BEFORE_SRC AFTER_BIN AFTER_SRC OUT: flies eight fixed-compute flights
# (paper_table1 at 50 ms and with perception, circle10, live_circle10, live_gap, live_gap_lossy,
# live_maze, scale_10) with each binary from its own source tree's configs, and compares
# states.csv and trajectories.jsonl byte for byte: the check a refactor that must not change a
# flight passes. Exit 1 when any file differs.
set -euo pipefail
[ $# -eq 5 ] || { echo "usage: $0 BEFORE_BIN BEFORE_SRC AFTER_BIN AFTER_SRC OUT" >&2; exit 2; }
fly_all() {
  local bin=$1 src=$2 out=$3 s=$2/configs/scenarios
  mkdir -p "$out"
  fly() {
    local name=$1; shift
    "$bin" sim "$@" --compute fixed --threads 1 --quiet --out "$out/$name" >/dev/null
  }
  fly table1_cdd50 "$s/paper_table1.yaml" --mode cdd --delay-ms 50
  fly circle10_cdd100 "$s/circle10.yaml" --mode cdd --delay-ms 100
  fly live_circle10_all "$s/live_circle10.yaml" --mode all --delay-ms 100
  fly live_gap_cdd "$s/live_gap.yaml" --mode cdd --delay-ms 100
  fly live_maze_cdd "$s/live_maze.yaml" --mode cdd --delay-ms 100
  fly scale_10_cdd "$s/scale_10.yaml" --mode cdd --delay-ms 100
  fly table1_perception "$s/paper_table1.yaml" --mode cdd --delay-ms 100 --perception on \
    --time-limit-s 30
  fly live_gap_lossy "$s/live_gap_lossy.yaml" --mode cdd --delay-ms 200 --time-limit-s 40
}
fly_all "$1" "$2" "$5/before"
fly_all "$3" "$4" "$5/after"
bad=0
for d in "$5"/before/*/; do
  n=$(basename "$d")
  for f in states.csv trajectories.jsonl; do
    if cmp -s "$d/$f" "$5/after/$n/$f"; then echo "same  $n/$f"; else echo "DIFF  $n/$f"; bad=1; fi
  done
done
exit $bad
