#!/usr/bin/env bash
# `plumb correct` against the NumPy script bench/numpy_correct.py, side by
# side on 1,000,000 frames, and the limits of each step; writes the section
# "Speed against a NumPy script" of docs/performance.md (between the markers
# <!-- speed:begin --> and <!-- speed:end -->; nothing else of the file).
#
#   bench/run_speed.sh [BUILD_DIR] [WORK_DIR]
#     BUILD_DIR  a Release build with PLUMB_BUILD_BENCHMARKS=ON, targets
#                plumb_cli and bench_csv_io built (default: build)
#     WORK_DIR   scratch files, about 2.5 GB (default: /tmp/plumb-speed)
#   Environment: RUNS runs of each command (5), FRAMES (1000000), BIG_MB the
#   size of the memory check's input in 10^6 bytes (1000), PYTHON a python3
#   with NumPy (default: the first of python3, /usr/bin/python3 that imports
#   it), DOC the file to write (docs/performance.md of this checkout; DOC=-
#   prints the section instead), REPORT_ONLY=1 writes the section again from
#   the last run's measurements in WORK_DIR, COMMIT what to call the plumb
#   measured (default: the checkout's commit, "with uncommitted changes" when
#   its tracked files differ from it).
#
# Generates once (kept in WORK_DIR while the plan is unchanged):
#   survey.csv  plumb simulate survey --seed 1, FRAMES frames 1 cm apart
#   six.csv     its md and six triad columns, md to 0.01 m and the triads to 7
#               significant digits, as a tool writes them (~65 MB)
#   table.json  plumb simulate stand --seed 1 + plumb calibrate: 7 x 12
#   big.csv     six.csv's data lines repeated to BIG_MB (memory check)
# Runs RUNS rounds; each round runs every command once, in turn (so that a
# change of the machine's load falls on all of them alike), each writing a new
# file in WORK_DIR, timed by /usr/bin/time (wall, user + sys, peak RSS):
# the NumPy script; plumb correct for each method with --threads 1 and 2;
# plumb angles with --threads 1 and 2; plumb correct --method linear reading a
# pipe (cat six.csv | plumb correct TABLE - ...). Without --threads in
# `plumb correct --help` each plumb command runs once per round with its
# default. Then: the limits (cat of the file, bench_csv_io: read loop, line
# ends, parsing, formatting), the byte identity of the outputs (cmp: 1 against 2
# threads, file against pipe) and the peak RSS on big.csv.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build=$(cd "${1:-build}" && pwd)
work=${2:-/tmp/plumb-speed}
runs=${RUNS:-5}
frames=${FRAMES:-1000000}
big_mb=${BIG_MB:-1000}
doc=${DOC:-$root/docs/performance.md}
plumb=$build/plumb
bench=$build/bench/bench_csv_io
die() { echo "run_speed: $*" >&2; exit 2; }
[[ -x $plumb ]] || die "no executable $plumb (build target plumb_cli)"
[[ -x $bench ]] || die "no executable $bench (configure with -DPLUMB_BUILD_BENCHMARKS=ON, build target bench_csv_io)"
[[ -x /usr/bin/time ]] || die "needs /usr/bin/time (Debian package time)"
py=${PYTHON:-}
if [[ -z $py ]]; then
  for c in $(command -v python3 || true) /usr/bin/python3; do
    if "$c" -c "import numpy" 2>/dev/null; then py=$c; break; fi
  done
fi
[[ -n $py ]] || die "no python3 with NumPy (Debian python3-numpy); set PYTHON"
mkdir -p "$work"
cd "$work"

# ---------------------------------------------------------------- the inputs
length=$(awk -v n="$frames" 'BEGIN { printf "%.2f", (n - 1) / 100 }')
plan="simulate survey --seed 1 --md-step 0.01 --length $length --samples 10"
if [[ ! -f six.csv || "$(cat six.plan 2>/dev/null)" != "$plan" ]]; then
  echo "run_speed: generating the inputs: plumb $plan" >&2
  rm -f six.plan big.csv
  "$plumb" $plan -o survey.csv
  awk -F, '/^#/ { next } !h { h = 1; print "md,gx,gy,gz,bx,by,bz"; next }
           { printf "%.2f,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g\n", $1, $3, $4, $5, $6, $7, $8 }' survey.csv >six.csv
  rm -f survey.csv
  echo "$plan" >six.plan
fi
if [[ ! -f table.json ]]; then
  "$plumb" simulate stand --seed 1 -o stand.csv
  "$plumb" calibrate stand.csv -o table.json >/dev/null
fi
rows=$(($(wc -l <six.csv) - 1))
[[ $rows -eq $frames ]] || die "six.csv has $rows frames, expected $frames"
bytes=$(stat -L -c %s six.csv)
big_bytes=$((big_mb * 1000000))
data_bytes=$((bytes - $(head -1 six.csv | wc -c)))
copies=$(((big_bytes + data_bytes - 1) / data_bytes))
if [[ ! -f big.csv || $(stat -L -c %s big.csv) -lt $big_bytes ]]; then
  echo "run_speed: generating big.csv: the data lines of six.csv $copies times (>= $big_mb MB)" >&2
  { head -1 six.csv; for ((k = 0; k < copies; k++)); do tail -n +2 six.csv; done; } >big.csv
fi
big_size=$(stat -L -c %s big.csv)

# ---------------------------------------------------------------- the commands
threads=""
if "$plumb" correct --help | grep -q -- --threads; then threads="1 2"; fi
names=() cmds=()
add() { names+=("$1"); cmds+=("$2"); }
add numpy "$py $here/numpy_correct.py table.json six.csv -o out.csv"
for m in linear spline triangulation model; do
  if [[ -n $threads ]]; then
    for t in $threads; do add "correct_${m}_t$t" "$plumb correct table.json six.csv --method $m --threads $t -o out.csv"; done
  else
    add "correct_${m}" "$plumb correct table.json six.csv --method $m -o out.csv"
  fi
done
if [[ -n $threads ]]; then
  for t in $threads; do add "angles_t$t" "$plumb angles six.csv --threads $t -o out.csv"; done
  add pipe_linear_t2 "cat six.csv | $plumb correct table.json - --method linear --threads 2 -o out.csv"
  # What the machine gives two threads at best: two independent one-thread
  # runs side by side (no shared work at all); 2 x t1 / t_pair is the ceiling.
  add pair_linear "$plumb correct table.json six.csv --method linear --threads 1 -o out.csv & \
$plumb correct table.json six.csv --method linear --threads 1 -o out2.csv; wait"
else
  add angles "$plumb angles six.csv -o out.csv"
  add pipe_linear "cat six.csv | $plumb correct table.json - --method linear -o out.csv"
fi

if [[ ${REPORT_ONLY:-0} != 1 ]]; then
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
echo "$load_before" >load_before.txt
cat six.csv >/dev/null  # into the page cache
: >times.tsv            # name run wall_s user_s sys_s rss_kb
for ((r = 1; r <= runs; r++)); do
  echo "run_speed: round $r of $runs" >&2
  for i in "${!names[@]}"; do
    rm -f out.csv out2.csv
    /usr/bin/time -o time.txt -f "%e %U %S %M" sh -c "${cmds[$i]}" 2>/dev/null >/dev/null ||
      die "failed: ${cmds[$i]}"
    echo "${names[$i]} $r $(tail -1 time.txt)" >>times.tsv
  done
done
rm -f out.csv out2.csv
cut -d' ' -f1-3 /proc/loadavg >load_after.txt
"$py" "$here/numpy_correct.py" table.json six.csv -o out.csv --timings 2>numpy_steps.txt  # where its time goes
rm -f out.csv
commit=${COMMIT:-$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)}
[[ -n ${COMMIT:-} || -z $(git -C "$root" status --porcelain --untracked-files=no 2>/dev/null) ]] ||
  commit="$commit with uncommitted changes"
echo "$commit" >commit.txt

# ---------------------------------------------------------- identity, memory
: >checks.tsv  # what result
same() { if cmp -s "$1" "$2"; then echo "$3 identical"; else echo "$3 DIFFERENT"; fi >>checks.tsv; }
if [[ -n $threads ]]; then
  for m in linear spline triangulation model; do
    "$plumb" correct table.json six.csv --method $m --threads 1 -o id1.csv 2>/dev/null
    "$plumb" correct table.json six.csv --method $m --threads 2 -o id2.csv 2>/dev/null
    same id1.csv id2.csv "correct_$m threads_1_vs_2"
    if [[ $m == linear ]]; then
      cat six.csv | "$plumb" correct table.json - --method linear --threads 2 -o idp.csv 2>/dev/null
      same id2.csv idp.csv "correct_linear file_vs_pipe"
      rm -f idp.csv
    fi
  done
  "$plumb" angles six.csv --threads 1 -o id1.csv
  "$plumb" angles six.csv --threads 2 -o id2.csv
  same id1.csv id2.csv "angles threads_1_vs_2"
  rm -f id1.csv id2.csv
fi
: >rss.tsv  # name rss_kb wall_s
for v in ${threads:-default}; do
  topt=""; [[ $v == default ]] || topt="--threads $v"
  /usr/bin/time -o time.txt -f "%M %e" "$plumb" correct table.json big.csv --method linear $topt -o out_big.csv 2>/dev/null
  echo "big_correct_linear_t$v $(tail -1 time.txt)" >>rss.tsv
  rm -f out_big.csv
done
/usr/bin/time -o time.txt -f "%M %e" sh -c "cat big.csv | $plumb correct table.json - --method linear ${threads:+--threads 2} -o out_big.csv" 2>/dev/null
echo "big_pipe_linear $(tail -1 time.txt)" >>rss.tsv
rm -f out_big.csv

# ---------------------------------------------------------------- the limits
: >cat.tsv
for ((r = 1; r <= runs; r++)); do
  /usr/bin/time -o time.txt -f "%e" cat six.csv >/dev/null
  echo "cat $(tail -1 time.txt)" >>cat.tsv
done
PLUMB_SPEED_CSV=$work/six.csv "$bench" --benchmark_repetitions="$runs" --benchmark_report_aggregates_only=true \
  --benchmark_format=json >bench_csv_io.json 2>/dev/null
date -u '+%Y-%m-%d %H:%M UTC' >when.txt
fi

# ------------------------------------------------------------------ the page
machine=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
cores=$(nproc)
gcc_version=$(grep -m1 '^CMAKE_CXX_COMPILER:' "$build/CMakeCache.txt" | cut -d= -f2- || true)
gcc_version=$("${gcc_version:-c++}" --version | head -1)
commit=$(cat commit.txt)
numpy_version=$("$py" -c "import numpy, platform; print(numpy.__version__, 'on Python', platform.python_version())")
export RUNS=$runs FRAMES=$frames BYTES=$bytes BIG_SIZE=$big_size MACHINE=$machine CORES=$cores GCC="$gcc_version" \
  COMMIT=$commit NUMPY="$numpy_version" LOAD_BEFORE="$(cat load_before.txt)" LOAD_AFTER="$(cat load_after.txt)" THREADS="$threads" \
  WHEN="$(cat when.txt)" DOC="$doc"
"$py" - <<'PY'
import json, os, statistics as st

E = os.environ
runs, frames, nbytes = int(E["RUNS"]), int(E["FRAMES"]), int(E["BYTES"])
mb = nbytes / 1e6
times = {}
for line in open("times.tsv"):
    name, _, wall, user, sys_, rss = line.split()
    times.setdefault(name, []).append((float(wall), float(user) + float(sys_), int(rss)))

def med(name, k):
    return st.median(t[k] for t in times[name])

def row_label(name):
    if name == "numpy":
        return "NumPy script (`bench/numpy_correct.py`, linear)"
    if name == "pair_linear":
        return "two `plumb correct --method linear --threads 1` at once, on the same input (the machine's ceiling)"
    if name.startswith("pipe_linear"):
        t = name[len("pipe_linear"):]
        return "`cat six.csv \\| plumb correct --method linear -`" + (f" --threads {t[2:]}" if t else "")
    cmd, _, rest = name.partition("_")
    if cmd == "angles":
        return "`plumb angles`" + (f" --threads {rest[1:]}" if rest else "")
    method, _, t = rest.partition("_")
    return f"`plumb correct --method {method}`" + (f" --threads {t[1:]}" if t else "")

np_wall, np_cpu = med("numpy", 0), med("numpy", 1)
out = []
w = out.append
w(f"Generated by `bench/run_speed.sh` on {E['WHEN']} (commit {E['COMMIT']}): {E['MACHINE']}, {E['CORES']} cores, "
  f"{E['GCC']}, Release build; NumPy {E['NUMPY']}. Load average (1, 5, 15 min) {E['LOAD_BEFORE']} before the "
  f"runs, {E['LOAD_AFTER']} after: the machine is shared, so wall times carry the others' load; CPU time "
  "(user + sys) is the steadier figure for one thread, wall time the only one for two.")
w("")
w(f"Input: `six.csv`, {frames:,} frames of md and the six triad columns (md to 0.01 m, triads to 7 significant "
  f"digits: `plumb simulate survey --seed 1 --samples 10`, columns cut by awk), {mb:.1f} MB; table 7 x 12 "
  "(`plumb simulate stand --seed 1` + `plumb calibrate`). Every command writes a new CSV on the local disk; "
  f"{runs} rounds, each running every command once in turn. Medians of the {runs} runs; MB/s = 10^6 bytes of "
  "input per second of median wall time; \"x NumPy\" = the NumPy script's median over the command's, "
  "measured in the same rounds (with two threads the CPU time is the sum over both, so its ratio is not a speed).")
w("")
w("| command | wall s, median (min - max) | CPU s, median | input MB/s (wall) | x NumPy, wall | x NumPy, CPU | peak RSS MB |")
w("|---|---|---|---|---|---|---|")
for name in times:
    wall, cpu = med(name, 0), med(name, 1)
    lo, hi = min(t[0] for t in times[name]), max(t[0] for t in times[name])
    rss = max(t[2] for t in times[name]) / 1024
    w(f"| {row_label(name)} | {wall:.3f} ({lo:.3f} - {hi:.3f}) | {cpu:.3f} | {mb / wall:.0f} | "
      f"{np_wall / wall:.1f} | {np_cpu / cpu:.1f} | {rss:.0f} |")
w("")
steps = open("numpy_steps.txt").read().split()
w(f"Where the NumPy script's time goes (one more run, `--timings`): reading {steps[1]} s (np.loadtxt and the "
  f"line offsets), computing {steps[3]} s, writing {steps[5]} s.")
w("")
threads = E["THREADS"].split()
if threads:
    w("Two threads against one (median wall time of `--threads 1` over `--threads 2`): " + ", ".join(
        f"{m} {med(f'correct_{m}_t1', 0) / med(f'correct_{m}_t2', 0):.2f}x"
        for m in ("linear", "spline", "triangulation", "model")) +
      f", angles {med('angles_t1', 0) / med('angles_t2', 0):.2f}x. Two independent one-thread runs at once (no "
      "work shared, nothing to wait for) finish in "
      f"{med('pair_linear', 0):.3f} s against {med('correct_linear_t1', 0):.3f} s for one: this machine gives two "
      f"threads at most {2 * med('correct_linear_t1', 0) / med('pair_linear', 0):.2f}x one, whatever the program.")
else:
    w("This plumb has no `--threads`: each plumb command ran with its default.")
w("")
checks = [l.split() for l in open("checks.tsv")]
if checks:
    w("Byte identity (`cmp` of the whole outputs): " + "; ".join(
        f"{c[0].replace('_', ' ', 1)} {c[1].replace('_', ' ')}: {c[2]}" for c in checks) + ".")
    w("")
big = [l.split() for l in open("rss.tsv")]
w(f"Memory: `plumb correct --method linear` on `big.csv` ({int(E['BIG_SIZE']) / 1e6:.0f} MB, the data lines of "
  "`six.csv` repeated), peak RSS (`/usr/bin/time -f %M`): " + "; ".join(
      f"{b[0].replace('big_', '').replace('_', ' ')} {int(b[1]) / 1024:.1f} MB ({float(b[2]):.1f} s)" for b in big) +
  f". The NumPy script holds the whole file: {max(t[2] for t in times['numpy']) / 1024:.0f} MB on the "
  f"{mb:.0f} MB input.")
w("")

# The limits: one core's rate of each step, in MB/s of input.
bench = {}  # per benchmark: the median of the repetitions (the one run when there is one)
for b in json.load(open("bench_csv_io.json"))["benchmarks"]:
    if b.get("aggregate_name") == "median" or (b.get("run_type") == "iteration" and b["run_name"] not in bench):
        bench[b["run_name"]] = b
def rate(name):
    b = bench.get(name)
    return b["bytes_per_second"] / 1e6 if b and "bytes_per_second" in b else float("nan")
cat = st.median(float(l.split()[1]) for l in open("cat.tsv"))
parse, fmt_rate = rate("BM_ParseFromChars"), rate("BM_FormatAngles")
serial = 1 / (1 / parse + 1 / fmt_rate)
one = "correct_linear_t1" if threads else "correct_linear"
plumb_mb_wall, plumb_mb_cpu = mb / med(one, 0), mb / med(one, 1)
w("How far each step is from its limit, one core (`bench/bench_csv_io.cpp`, median of "
  f"{runs} repetitions, CPU time; MB/s of input, for the formatters the input rate at which they keep up):")
w("")
w("| step | limit, MB/s of input | what measures it |")
w("|---|---|---|")
w(f"| reading the file (warm page cache) | {mb / cat:.0f} | `cat six.csv > /dev/null`, median wall |")
w(f"| reading the file in 1 MiB blocks | {rate('BM_ReadFile'):.0f} | `BM_ReadFile`, read(2) |")
w(f"| finding the line ends | {rate('BM_FindLines'):.0f} | `BM_FindLines`, memchr |")
w(f"| splitting lines and parsing the six numbers | {parse:.0f} | `BM_ParseFromChars`, std::from_chars |")
w(f"| the same with `csv::parse_number` | {rate('BM_ParseNumber'):.0f} | `BM_ParseNumber` |")
w(f"| formatting the computed columns | {fmt_rate:.0f} | `BM_FormatAngles`, csv::append_fixed / append_significant |")
w(f"| the same with fmt | {rate('BM_FormatFmt'):.0f} | `BM_FormatFmt`, fmt::format_to |")
w(f"| parse + format, one after the other | {serial:.0f} | 1 / (1 / parse + 1 / format) |")
w("")
def ns_per_item(name):
    b = bench.get(name)
    return 1e9 / b["items_per_second"] if b and "items_per_second" in b else float("nan")
w(f"Per number: `csv::append_fixed` (6 decimals) {ns_per_item('BM_AppendFixed'):.0f} ns, `csv::append_significant` "
  f"(9 digits) {ns_per_item('BM_AppendSignificant'):.0f} ns (`BM_AppendFixed`, `BM_AppendSignificant`); parsing "
  f"{ns_per_item('BM_ParseFromChars') / 7:.0f} ns per field of the line (`BM_ParseFromChars` per line / 7).")
w("")
w(f"`plumb correct --method linear` on one thread: {plumb_mb_wall:.0f} MB/s by wall time, {plumb_mb_cpu:.0f} MB/s "
  f"by CPU time: {100 * plumb_mb_cpu / serial:.0f} % of the parse + format limit (the rest: the kernel, copying "
  "the input fields, writing the output file). The kernel alone: \"Per frame, without CSV\" above.")
w("")
def verdict(ok):
    return "met" if ok else "**not met**"
w("Against the targets of this work:")
w("")
lin = [n for n in times if n.startswith("correct_linear")]
best_ratio = max(np_wall / med(n, 0) for n in lin)
cpu_ratio = np_cpu / med(one, 1)
w(f"- at least 10x the NumPy script end to end: {best_ratio:.1f}x (best thread count, wall; one thread by CPU time "
  f"{cpu_ratio:.1f}x) - {verdict(best_ratio >= 10)}")
w(f"- one core at least 100 MB/s of input: {plumb_mb_wall:.0f} MB/s wall, {plumb_mb_cpu:.0f} MB/s CPU - "
  f"{verdict(plumb_mb_wall >= 100)}")
if threads:
    s = med("correct_linear_t1", 0) / med("correct_linear_t2", 0)
    ceiling = 2 * med("correct_linear_t1", 0) / med("pair_linear", 0)
    w(f"- two threads at least 1.7x one: {s:.2f}x (linear, wall), against the machine's {ceiling:.2f}x for two "
      f"independent runs - {verdict(s >= 1.7)}")
peak = max(int(b[1]) for b in big) / 1024
w(f"- peak RSS under 64 MB on a 1 GB input: {peak:.1f} MB - {verdict(peak < 64)}")
if checks:
    w(f"- identical bytes for 1 and 2 threads and from a file or a pipe: "
      f"{verdict(all(c[2] == 'identical' for c in checks))}")

section = "\n".join(out)
if E["DOC"] == "-":
    print(section)
else:
    path = E["DOC"]
    text = open(path, encoding="utf-8").read()
    begin, end = "<!-- speed:begin -->", "<!-- speed:end -->"
    block = f"{begin}\n{section}\n{end}"
    if begin in text and end in text:
        a, b = text.index(begin), text.index(end) + len(end)
        text = text[:a] + block + text[b:]
    else:  # a new section after "## Correction...": before the heading that follows it
        head = ("## Speed against a NumPy script\n\n`bench/run_speed.sh BUILD` runs it again and rewrites what "
                "follows (up to the end marker).\n\n")
        c = text.find("\n## Correction")
        nxt = text.find("\n## ", c + 1) if c >= 0 else -1
        at = nxt + 1 if nxt >= 0 else len(text)
        text = text[:at] + head + block + "\n\n" + text[at:]
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    print(f"run_speed: wrote the section of {path}")
PY
