#!/usr/bin/env bash
# The long fuzz run (`make fuzz`): every libFuzzer target for RUNS executions (default 1e6) from its
# seed corpus, open defects tolerated by name (build/fuzz-tolerate.txt), then a table of executions,
# seconds and executions per second, also written as JSON.
#   [FUZZ_TARGETS="float_app mission_log"] firmware/fuzz/run_fuzz.sh [BUILD_DIR] [RUNS] [OUT_JSON]
# New inputs go to BUILD_DIR/fuzz/long/<target>; a crash leaves BUILD_DIR/fuzz/long/<target>-crash-*
# and the script exits non-zero after the table.
set -u
build=${1:-build}
runs=${2:-1000000}
out=${3:-$build/fuzz/fuzz-report.json}
here=$(cd "$(dirname "$0")" && pwd)
bin=$build/fuzz
if [ ! -x "$bin/fuzz_command_line" ]; then
  echo "no fuzz targets in $bin: configure with clang available (apt-get install clang libclang-rt-dev)" >&2
  exit 2
fi
tolerate=$(cat "$build/fuzz-tolerate.txt" 2>/dev/null || true)
rows=()
status=0
printf '%-14s %12s %9s %10s  %s\n' target executions seconds exec/s result
for t in ${FUZZ_TARGETS:-command_line frames bridge float_app mission_log}; do
  work=$bin/long/$t
  mkdir -p "$work"
  log=$bin/long/$t.log
  start=$(date +%s.%N)
  FS_FUZZ_TOLERATE=$tolerate UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$bin/fuzz_$t" -seed=1 -runs="$runs" -max_len=512 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$bin/long/$t-" "$work" "$here/corpus/$t" >"$log" 2>&1
  rc=$?
  end=$(date +%s.%N)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  execs=${execs:-0}
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  rate=$(awk -v n="$execs" -v s="$secs" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')
  result=ok
  if [ $rc -ne 0 ]; then result="FAILED (rc $rc, see $log)"; status=1; fi
  printf '%-14s %12s %9s %10s  %s\n' "$t" "$execs" "$secs" "$rate" "$result"
  rows+=("{\"target\": \"$t\", \"executions\": $execs, \"seconds\": $secs, \"exec_per_s\": $rate, \"ok\": $([ $rc -eq 0 ] && echo true || echo false)}")
done
mkdir -p "$(dirname "$out")"
{ printf '[\n'; (IFS=$'\n'; echo "${rows[*]}" | sed '$!s/$/,/; s/^/  /'); printf ']\n'; } >"$out"
echo "wrote $out (tolerated open defects: ${tolerate:-none})"
exit $status
