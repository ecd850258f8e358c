#!/usr/bin/env bash
# `plumb correct` LAS -> LAS beside CSV -> CSV on the same 300,000 frames, at
# the library level (bench/bench_log_blocks.cpp: correct_las_blocks against
# correct_csv_blocks, from the header to the last row, inputs in memory,
# outputs counted): both benchmarks, 1 and 2 threads, run RUNS times each in
# a random interleaving (so the machine's other load falls on both alike),
# then a Markdown table of the medians and LAS's over CSV's.
#
#   bench/run_las_blocks.sh [BUILD_DIR]
#     BUILD_DIR  holds bench/bench_log_blocks (default: build; cmake
#                -DPLUMB_BUILD_BENCHMARKS=ON, target bench_log_blocks)
#   Environment: RUNS repetitions of each (15).
set -euo pipefail

build=${1:-build}
runs=${RUNS:-15}
bench=$(cd "$build" && pwd)/bench/bench_log_blocks
[[ -x $bench ]] || { echo "run_las_blocks: no executable $bench (build target bench_log_blocks)" >&2; exit 2; }
command -v python3 >/dev/null || { echo "run_las_blocks: needs python3" >&2; exit 2; }
json=$(mktemp)
trap 'rm -f "$json"' EXIT

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
"$bench" --benchmark_repetitions="$runs" --benchmark_enable_random_interleaving=true \
  --benchmark_format=json --benchmark_out="$json" --benchmark_out_format=json >/dev/null
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs))," \
  "$runs runs each; load average (1, 5, 15 min) $load_before before, $load_after after"
echo
python3 - "$json" <<'EOF'
import json, statistics, sys
runs = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") != "iteration":
        continue
    name = b["run_name"].split("/")  # BM_CsvToCsv/threads:1/process_time/real_time
    runs.setdefault((name[0], name[1]), []).append((b["real_time"], b["cpu_time"]))
print("| threads | CSV -> CSV wall ms (median, best) | LAS -> LAS wall ms (median, best) | wall LAS / CSV | "
      "CPU ms CSV, LAS (median) | CPU LAS / CSV |")
print("|---|---|---|---|---|---|")
for threads in sorted({t for _, t in runs}):
    csv, las = runs[("BM_CsvToCsv", threads)], runs[("BM_LasToLas", threads)]
    cw, lw = statistics.median(r[0] for r in csv), statistics.median(r[0] for r in las)
    cc, lc = statistics.median(r[1] for r in csv), statistics.median(r[1] for r in las)
    print(f"| {threads.split(':')[1]} | {cw:.1f}, {min(r[0] for r in csv):.1f} | {lw:.1f}, {min(r[0] for r in las):.1f} "
          f"| {lw / cw:.2f} | {cc:.1f}, {lc:.1f} | {lc / cc:.2f} |")
EOF
