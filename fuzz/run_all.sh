#!/usr/bin/env bash
# fuzz/run_all.sh MINUTES [BUILD_DIR] - runs every fuzzer of BUILD_DIR
# (default build-asan, configured with -DPLUMB_BUILD_FUZZERS=ON as
# ./scripts/dev test configures it) for MINUTES of wall time each, FUZZ_JOBS at
# a time (default 1: one fuzzer is one process on one core, so MINUTES is its
# CPU minutes too), then prints the executions of each. The corpus each builds
# is kept in BUILD_DIR/fuzz/long/NAME/ (a later run goes on from it; the seeds
# in fuzz/corpus/ are never written); findings go to BUILD_DIR/fuzz/artifacts/.
# Exit 1 when any fuzzer found something. docs/testing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 1 || ! "$1" =~ ^[0-9]+$ || "$1" -lt 1 ]]; then
  echo "usage: fuzz/run_all.sh MINUTES [BUILD_DIR]" >&2
  exit 2
fi
minutes=$1
build=${2:-build-asan}
jobs=${FUZZ_JOBS:-1}
fuzzers=(fuzz_csv fuzz_las fuzz_table_json fuzz_noise_json fuzz_sensor_json fuzz_cli_options)
for f in "${fuzzers[@]}"; do
  if [[ ! -x "$build/fuzz/$f" ]]; then
    echo "run_all.sh: $build/fuzz/$f is not built (cmake -DPLUMB_BUILD_FUZZERS=ON; cmake --build $build)" >&2
    exit 2
  fi
done
# The options the ctest entries give (fuzz/CMakeLists.txt), but for the time.
options_of() {
  sed -n "s/^$1:OPTIONS=//p" "$build/fuzz/fuzz_options.txt"
}
mkdir -p "$build/fuzz/artifacts" "$build/fuzz/logs"
run_one() {
  local f=$1 log="$build/fuzz/logs/$1.log"
  mkdir -p "$build/fuzz/long/$f"
  # shellcheck disable=SC2046  # the options are words
  if "$build/fuzz/$f" $(options_of "$f") -max_total_time=$((minutes * 60)) \
      -artifact_prefix="$build/fuzz/artifacts/$f-" "$build/fuzz/long/$f" "fuzz/corpus/$f" >"$log" 2>&1; then
    echo "$f: clean"
  else
    echo "$f: FAILED, see $log and $build/fuzz/artifacts/$f-*"
  fi
}
running=0
for f in "${fuzzers[@]}"; do
  run_one "$f" &
  running=$((running + 1))
  if [[ $running -ge $jobs ]]; then
    wait -n
    running=$((running - 1))
  fi
done
wait
status=0
printf '%-18s %14s %10s %8s %s\n' fuzzer executions exec/s corpus result
for f in "${fuzzers[@]}"; do
  log="$build/fuzz/logs/$f.log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  corpus=$(find "$build/fuzz/long/$f" -type f | wc -l)
  if grep -qE '^(==[0-9]+==ERROR|SUMMARY: |.*runtime error:)|deadly signal|fuzz_check failed' "$log" || [[ -z "$execs" ]]; then
    result=FAILED
    status=1
  else
    result=clean
  fi
  printf '%-18s %14s %10s %8s %s\n' "$f" "${execs:-?}" "${rate:-?}" "$corpus" "$result"
done
exit $status
