#!/usr/bin/env python3
"""plumb.correct (the Python module) against `plumb correct --threads 1`,
side by side on 1,000,000 frames; writes the section "The Python module
against the command line" of docs/performance.md (between the markers
<!-- python:begin --> and <!-- python:end -->; nothing else of the file).

    PYTHONPATH=BUILD/python /usr/bin/python3 bench/python_correct.py [BUILD_DIR] [WORK_DIR]

BUILD_DIR: a Release build with PLUMB_BUILD_PYTHON=ON, targets plumb_cli and
plumb_python built (default: build); WORK_DIR: scratch files, about 250 MB
(default: /tmp/plumb-python-speed). Environment: RUNS rounds (5), FRAMES
(1000000), DOC the file to write (docs/performance.md of this checkout; DOC=-
prints the section instead).

The input is the one of bench/run_speed.sh: `plumb simulate survey --seed 1
--md-step 0.01 --samples 10` cut to md and the six triads (triads to 7
significant digits), and the table of `plumb simulate stand --seed 1` +
`plumb calibrate`. The module gets the same numbers as (N, 3) float64 arrays,
read from that CSV once before the rounds. Each round runs, in turn, for every
method: the command line on one thread (CSV in, CSV out: what a user of the
command runs) and plumb.correct on the arrays (arrays in, a dict of arrays
out); then `plumb angles` and plumb.angles. Wall time by perf_counter, CPU
time by getrusage (the child's for the command, the process's for the module).
"""
import datetime
import os
import platform
import resource
import statistics
import subprocess
import sys
import time

import numpy as np

import plumb

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build"))
work = sys.argv[2] if len(sys.argv) > 2 else "/tmp/plumb-python-speed"
runs = int(os.environ.get("RUNS", "5"))
frames = int(os.environ.get("FRAMES", "1000000"))
doc = os.environ.get("DOC", os.path.join(root, "docs", "performance.md"))
exe = os.path.join(build, "plumb")
methods = ["linear", "spline", "triangulation", "model"]


def sh(*args, **kw):
    subprocess.run([exe, *args], check=True, stdout=subprocess.DEVNULL, **kw)


def make_inputs():
    os.makedirs(work, exist_ok=True)
    six = os.path.join(work, "six.csv")
    plan = f"simulate survey --seed 1 --md-step 0.01 --length {(frames - 1) / 100:.2f} --samples 10"
    plan_file = os.path.join(work, "six.plan")
    current = os.path.exists(six) and os.path.exists(plan_file) and open(plan_file).read() == plan
    if not current:
        print(f"python_correct: generating the inputs: plumb {plan}", file=sys.stderr)
        survey = os.path.join(work, "survey.csv")
        sh(*plan.split(), "-o", survey)
        with open(survey) as f, open(six, "w") as out:
            header = None
            for line in f:
                if line.startswith("#"):
                    continue
                v = line.rstrip("\n").split(",")
                if header is None:
                    header = v
                    out.write("md,gx,gy,gz,bx,by,bz\n")
                    continue
                out.write(f"{float(v[0]):.2f}," + ",".join(f"{float(x):.7g}" for x in v[2:8]) + "\n")
        os.remove(survey)
        with open(plan_file, "w") as f:
            f.write(plan)
    table = os.path.join(work, "table.json")
    if not os.path.exists(table):
        sh("simulate", "stand", "--seed", "1", "-o", os.path.join(work, "stand.csv"))
        sh("calibrate", os.path.join(work, "stand.csv"), "-o", table)
    return six, table


def timed_cli(args):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([exe, *args], check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def timed_module(f, *args, **kw):
    c0, t0 = time.process_time(), time.perf_counter()
    f(*args, **kw)
    return time.perf_counter() - t0, time.process_time() - c0


def main():
    six, table_file = make_inputs()
    data = np.loadtxt(six, delimiter=",", skiprows=1)
    assert len(data) == frames, f"{six} has {len(data)} frames, expected {frames}"
    g, b = np.ascontiguousarray(data[:, 1:4]), np.ascontiguousarray(data[:, 4:7])
    table = plumb.load_table(table_file)
    load_before = os.getloadavg()
    out = os.path.join(work, "out.csv")
    times = {}
    for _ in range(runs):
        for m in methods:
            times.setdefault(("cli", m), []).append(
                timed_cli(["correct", table_file, six, "--method", m, "--threads", "1", "-o", out]))
            times.setdefault(("py", m), []).append(timed_module(plumb.correct, table, g, b, method=m))
        times.setdefault(("cli", "angles"), []).append(timed_cli(["angles", six, "--threads", "1", "-o", out]))
        times.setdefault(("py", "angles"), []).append(timed_module(plumb.angles, g, b))
    load_after = os.getloadavg()

    def med(key, k):
        return statistics.median(t[k] for t in times[key])

    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    commit = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", root, "diff", "--quiet", "HEAD"]).returncode != 0
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    lines = [
        f"Generated by `bench/python_correct.py` on {now} (commit {commit}{', with uncommitted changes' if dirty else ''}): "
        f"{cpu}, {os.cpu_count()} cores, Release build; Python {platform.python_version()}, NumPy {np.__version__}. "
        f"Load average (1, 5, 15 min) {' '.join(f'{x:.2f}' for x in load_before)} before the runs, "
        f"{' '.join(f'{x:.2f}' for x in load_after)} after: the machine is shared.",
        "",
        f"{frames:,} frames (the input of `bench/run_speed.sh`: md and six triad columns, "
        f"{os.path.getsize(six) / 1e6:.1f} MB of CSV); the command reads the CSV and writes one, the module takes "
        f"the same numbers as two (N, 3) float64 arrays and returns a dict of arrays; {runs} rounds, medians. "
        "\"x command\" = the command's median time over the module's (wall; CPU, the steadier figure on a shared "
        "machine). The module's time includes building the table's corrector, as each call does.",
        "",
        "| what | command `--threads 1`, wall s (CPU s) | module, wall s (CPU s) | module, frames/s (wall) | "
        "x command, wall | x command, CPU |",
        "|---|---|---|---|---|---|",
    ]
    for m in methods + ["angles"]:
        what = f"`correct --method {m}` / `plumb.correct(method='{m}')`" if m != "angles" else \
            "`angles` / `plumb.angles`"
        cw, cc, pw, pc = med(("cli", m), 0), med(("cli", m), 1), med(("py", m), 0), med(("py", m), 1)
        lines.append(f"| {what} | {cw:.3f} ({cc:.3f}) | {pw:.3f} ({pc:.3f}) | {frames / pw / 1e6:.2f} M | "
                     f"{cw / pw:.1f}x | {cc / pc:.1f}x |")
    worst = min(min(med(("cli", m), k) / med(("py", m), k) for m in methods) for k in (0, 1))
    lines += ["", f"Target: plumb.correct at least as fast as the command on one thread: the least ratio over the "
              f"methods, wall or CPU, is {worst:.1f}x - {'met' if worst >= 1 else 'NOT met'}. The command's time includes reading "
              "and writing the CSV, the module's does not; reading the same CSV into arrays with np.loadtxt is "
              "several seconds on its own."]
    section = "\n".join(lines)
    if doc == "-":
        print(section)
        return
    text = open(doc).read()
    begin, end = "<!-- python:begin -->\n", "<!-- python:end -->"
    i, j = text.index(begin) + len(begin), text.index(end)
    with open(doc, "w") as f:
        f.write(text[:i] + section + "\n" + text[j:])
    print(section)


if __name__ == "__main__":
    main()
