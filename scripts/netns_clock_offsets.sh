#!/usr/bin/env bash
# Namespace launches with injected clock offsets (issue 30 item 4, DDS part): each scenario of
# configs/scenarios/clock/ below flown with `swarmplan launch --hosts netns` (every drone and the
# recorder on a host of its own; docs/multi-host.md), each drone's network.clock_offset_ms
# injected as agent --clock-offset-ms. Within agent.clock_offset_limit_ms (250 ms) every flight
# must be collision-free with every drone home; beyond it every drone must exit 6 (the
# disagreement found before its first plan) and nothing may move. Needs root. Real time: run it
# on a quiet machine.
#
#   sudo scripts/netns_clock_offsets.sh [BUILD] [OUT]     (default build/, results/netns_clock_offsets)
#
# Each launch's run directory is OUT/runs/SCENARIO/run_I/ (with launcher.exit: the launcher's exit
# status); afterwards scripts/netns_clock_table.py recomputes OUT/table.md and OUT/launches.csv
# from them. Only each run's summary.json, launch.json and agents/*.json are meant to be committed
# (the throwaway credentials under security/ and hosts/ never are).
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
OUT=${2:-results/netns_clock_offsets}
BIN=$BUILD/swarmplan
[ -x "$BIN" ] || { echo "no $BIN: make build first" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "network namespaces need root" >&2; exit 2; }

# scenario and how many launches of it (11 in all: 7 within the limit, 4 beyond).
PLAN=(
  "launch3_offsets_within 3"
  "launch3_offsets_small 2"
  "circle10_offset50 1"
  "circle10_offset100 1"
  "launch3_one_1s_ahead 2"
  "launch3_one_400ms_behind 1"
  "circle10_one_1s_ahead 1"
)
domain=$((100 + $$ % 100))
for entry in "${PLAN[@]}"; do
  read -r scenario runs <<<"$entry"
  for ((i = 0; i < runs; i++)); do
    dir=$OUT/runs/$scenario/run_$i
    rm -rf "$dir"
    mkdir -p "$dir"
    start=$(date +%s.%N)
    "$BIN" launch "configs/scenarios/clock/$scenario.yaml" --hosts netns --out "$dir" \
      --domain "$domain" --linger-s 0.5 --quiet >"$dir/launcher.log" 2>&1
    code=$?
    echo "$code" >"$dir/launcher.exit"
    printf '%s run %d: launcher exit %d, %.1f s\n' "$scenario" "$i" "$code" \
      "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')"
  done
done
echo "sudo scripts/netns_clock_offsets.sh $BUILD $OUT" >"$OUT/command"
python3 scripts/netns_clock_table.py "$OUT"
