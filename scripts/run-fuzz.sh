#!/usr/bin/env bash
# Runs every libFuzzer target of BUILD_DIR (default build-fuzz, `make fuzz` builds it) for
# SECONDS each (default 40) on a scratch copy of its seed corpus fuzz/corpus/<target>/, one job.
# Prints each target's executions; a crash, leak, timeout or sanitizer report fails the run and
# leaves the input in BUILD_DIR/fuzz-artifacts/ (reproduce: BUILD_DIR/fuzz_<target> FILE).
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-fuzz}"
seconds="${2:-40}"
targets=(scenario_loader bench_suite input_file trajectory_decoder)
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
passed=0
failed=0
for t in "${targets[@]}"; do
  work="$(mktemp -d)"
  cp -r "$root/fuzz/corpus/$t/." "$work/"
  log="$build/fuzz-$t.log"
  "$build/fuzz_$t" "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/$t-" >"$log" 2>&1
  rc=$?
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  if [ $rc -eq 0 ]; then
    passed=$((passed + 1))
    echo "fuzz $t: ${execs:-?} executions in ${seconds} s, 0 crashes (corpus $(ls "$work" | wc -l) inputs)"
  else
    failed=$((failed + 1))
    echo "fuzz $t: FAILED (exit $rc) after ${execs:-?} executions; log $log, input in $artifacts/"
    grep -m5 -E 'ERROR|SUMMARY|terminate|what\(\)' "$log" || true
  fi
  rm -rf "$work"
done
echo "fuzz: $passed passed, $failed failed"
[ $failed -eq 0 ]
