#!/usr/bin/env bash
# The golden set (configs/bench/golden.yaml): seed-pinned regression flights under fixed compute.
#
#   scripts/golden.sh check  [BIN]   fly the set afresh, compare with configs/bench/golden.csv
#   scripts/golden.sh update [BIN]   fly the set afresh, rewrite configs/bench/golden.csv
#
# BIN is the swarmplan binary (default build/swarmplan). The runs go to build/golden/ (removed
# first: a golden flight is never reused from disk). check exits 1 on any difference and names
# each changed row, separating a flipped outcome (collision_free, obstacle_collision_free,
# all_reached_goal: the case may no longer show what its name says) from changed figures.
# Regenerate only on purpose, and review the diff of golden.csv in the commit.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
action="${1:-check}"
bin="${2:-build/swarmplan}"
expected="configs/bench/golden.csv"
out="build/golden"
case "$action" in
  check|update) ;;
  -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "golden.sh: unknown action '$action' (allowed: check, update)" >&2; exit 2 ;;
esac
[ -x "$bin" ] || { echo "golden.sh: $bin is not an executable (run make build)" >&2; exit 2; }

rm -rf "$out"
"$bin" bench configs/bench/golden.yaml --out "$out" --jobs "${GOLDEN_JOBS:-2}" --quiet
# The pinned columns, by name, rows sorted by flight name (results.csv's order is the grid's).
cols="scenario mode delay_ms seed map_seed collision_free obstacle_collision_free all_reached_goal mean_travel_time_s min_inter_agent_distance_m replans plan_failures"
awk -F, -v cols="$cols" '
  NR == 1 { n = split(cols, want, " "); for (i = 1; i <= NF; i++) at[$i] = i
            for (j = 1; j <= n; j++) if (!(want[j] in at)) { print "results.csv has no column " want[j] > "/dev/stderr"; exit 3 }
            line = want[1]; for (j = 2; j <= n; j++) line = line "," want[j]; print line; next }
  { line = $(at[want[1]]); for (j = 2; j <= n; j++) line = line "," $(at[want[j]]); print line | "sort" }
' "$out/results.csv" > "$out/golden.csv"

if [ "$action" = update ]; then
  cp "$out/golden.csv" "$expected"
  echo "golden.sh: wrote $expected ($(($(wc -l < "$expected") - 1)) flights); review its diff"
  exit 0
fi
[ -f "$expected" ] || { echo "golden.sh: $expected is missing (scripts/golden.sh update)" >&2; exit 2; }
if cmp -s "$expected" "$out/golden.csv"; then
  echo "golden.sh: $(($(wc -l < "$expected") - 1)) golden flights as recorded in $expected"
  exit 0
fi
# Name what changed: outcome columns 6-8, figures 9 on.
awk -F, 'NR == FNR { if (FNR == 1) for (i = 1; i <= NF; i++) h[i] = $i; else old[$1] = $0; next }
  FNR == 1 { next }
  { seen[$1] = 1
    if (!($1 in old)) { print "golden.sh:   new flight " $1; next }
    if (old[$1] == $0) next
    split(old[$1], o, ",")
    for (i = 6; i <= 8; i++) if (o[i] != $i) printf "golden.sh:   %s: OUTCOME %s %s -> %s\n", $1, h[i], o[i], $i
    for (i = 9; i <= NF; i++) if (o[i] != $i) printf "golden.sh:   %s: %s %s -> %s\n", $1, h[i], o[i], $i }
  END { for (k in old) if (!(k in seen)) print "golden.sh:   flight " k " no longer flown" }
' "$expected" "$out/golden.csv" >&2
echo "golden.sh: the golden flights differ from $expected (above). If the change is intended," \
     "run 'make golden-update' and review the diff; flights in $out/runs/" >&2
exit 1
