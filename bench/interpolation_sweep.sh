#!/usr/bin/env bash
# The table interpolators compared on simulated stand and check data over
# seeds (docs/interpolation.md, "Which interpolation, measured"), with the
# built CLI only:
#
#   bench/interpolation_sweep.sh [BUILD_DIR] [WORK_DIR]
#     BUILD_DIR  holds the plumb executable (default: build)
#     WORK_DIR   scratch files (default: /tmp/plumb-interpolation-sweep)
#   Environment: SEEDS (default "1 2 3 4 5 6 7 8"), METHODS (default
#   "spline triangulation linear"; ratios are to linear when it is listed, to
#   the first method otherwise; `model`, the residual-error model's absolute
#   correction, may be added: it removes the reference row's error itself, so
#   the tables "with that error removed" show its plain error).
#
# Cases, each over SEEDS (stand seed S, check seed S + 100):
#   default   the built-in sensor, the stand's 100 frames per position
#   x3        the built-in sensor with 3x its residual transverse accelerometer
#             bias (bias[0], bias[1]) and axial misalignment
#             (misalignment_rad[0][2], [1][2])
#   one-frame the built-in sensor, one frame per stand position (--samples 1)
#   exact     x3 without noise (white and Gauss-Markov sigma 0), without the
#             stand's inclination and roll errors and the check's toolface
#             jitter, first seed only: the interpolation error proper, i.e.
#             |corrected error - the reference row's own error at the
#             check's toolface| (the latter read by a check run at 16 deg,
#             the reference row, with the same set toolfaces): what is left
#             when the table's values are exact and only the interpolation
#             between them errs.
# For each case: per band (the check's tilt) the mean corrected |dtf| (deg)
# of each method averaged over the seeds, its ratio to linear, and the raw;
# then the same with the reference row's own error removed (|corrected error
# - that error|, that error taken from a noise-free run of the case's sensor
# at 16 deg). When BUILD_DIR/bench/interpolation_variants is built
# (-DPLUMB_BUILD_BENCHMARKS=ON), the same cases for the interpolation's parts
# taken apart (row curves and rules across rows, bench/interpolation_variants.cpp)
# and the methods' gain on independent node noise.
set -euo pipefail

build=${1:-build}
work=${2:-/tmp/plumb-interpolation-sweep}
seeds=${SEEDS:-1 2 3 4 5 6 7 8}
methods=${METHODS:-spline triangulation linear}
plumb=$(cd "$build" && pwd)/plumb
variants=$(cd "$build" && pwd)/bench/interpolation_variants
[[ -x $plumb ]] || { echo "interpolation_sweep: no executable $plumb (build target plumb_cli)" >&2; exit 2; }
mkdir -p "$work"
cd "$work"

"$plumb" simulate sensor > default.json
python3 - <<'EOF'
import json
s = json.load(open("default.json"))
a = s["accelerometer"]
for k in (0, 1):
    a["bias"][k] *= 3
    a["misalignment_rad"][k][2] *= 3
s["name"] = "built-in sensor, 3x residual transverse bias and axial misalignment"
json.dump(s, open("x3.json", "w"), indent=1)
for name in ("default", "x3"):
    s = json.load(open(name + ".json"))
    for part in ("accelerometer", "magnetometer"):
        s[part]["white_sigma"] = [0.0, 0.0, 0.0]
        s[part]["gm_sigma"] = [0.0, 0.0, 0.0]
    s["name"] += ", no noise"
    json.dump(s, open(name + "-exact.json", "w"), indent=1)
EOF

incs=7.03,3.13,1.56,0.77,0.4,0.23  # simulate check's default bands
# run CASE SEED SENSOR STAND_ARGS CHECK_ARGS: stand, check, table, one positions CSV per method
run() {
  local c=$1 s=$2 sensor=$3 stand_args=$4 check_args=$5
  local d=$c/$s
  mkdir -p "$d"
  "$plumb" simulate stand --sensor "$sensor" --seed "$s" $stand_args -o "$d/stand.csv"
  "$plumb" simulate check --sensor "$sensor" --seed $((s + 100)) --incs $incs $check_args -o "$d/check.csv"
  "$plumb" calibrate "$d/stand.csv" -o "$d/table.json" > /dev/null
  for m in $methods; do "$plumb" evaluate "$d/table.json" "$d/check.csv" --method "$m" -o "$d/$m.csv" > /dev/null; done
}
for s in $seeds; do
  run default "$s" default.json "" ""
  run x3 "$s" x3.json "" ""
  run one-frame "$s" default.json "--samples 1" ""
done
first=${seeds%% *}
run exact "$first" x3-exact.json "--inc-error 0 --roll-jitter 0" "--inc-error 0 --tf-jitter 0"
# The reference row's own error (its toolface error at 16 deg, which eq. (5)
# copies into every table value) at the check toolfaces, per sensor: a check
# run at 16 deg by the sensor without noise, at the nominal toolfaces.
for sensor in default x3; do
  "$plumb" simulate check --sensor $sensor-exact.json --seed $((first + 100)) --incs 16,16,16,16,16,16 \
    --inc-error 0 --tf-jitter 0 -o $sensor-reference.csv
  "$plumb" evaluate "exact/$first/table.json" $sensor-reference.csv -o $sensor-reference-positions.csv > /dev/null
done

METHODS="$methods" SEEDS="$seeds" python3 - <<'EOF'
import csv, os, re
from collections import defaultdict

methods = os.environ["METHODS"].split()
seeds = os.environ["SEEDS"].split()

def positions(path):
    with open(path) as f:
        return list(csv.DictReader(f))

def tilt(station):
    return int(re.search(r"T(\d+)", station).group(1))

def table(case, seed_list, reference=None):
    # mean over positions per band per seed, then the mean over seeds
    acc = defaultdict(lambda: defaultdict(list))
    inc = defaultdict(list)
    for s in seed_list:
        for m in methods + ["raw"]:
            rows = positions(f"{case}/{s}/{(methods[0] if m == 'raw' else m)}.csv")
            per = defaultdict(list)
            for r in rows:
                e = float(r["dtf_raw_deg" if m == "raw" else "dtf_corr_deg"])
                if reference is not None and m not in ("raw", "model"):  # model: absolute already
                    e -= reference[(s, r["station"])]
                per[tilt(r["station"])].append(abs(e))
                if m == "raw":
                    inc[tilt(r["station"])].append(float(r["inc_deg"]))
            for b, v in per.items():
                acc[b][m].append(sum(v) / len(v))
    ref = "linear" if "linear" in methods else methods[0]
    print(f"| band | inc, deg | " + " | ".join(methods) + " | raw |")
    print("|---|---|" + "---|" * (len(methods) + 1))
    for b in sorted(acc):
        mean = {m: sum(acc[b][m]) / len(acc[b][m]) for m in acc[b]}
        cells = [f"{mean[m]:.4f} ({mean[m] / mean[ref]:.2f})" for m in methods]
        print(f"| {b} | {sum(inc[b]) / len(inc[b]):.3f} | " + " | ".join(cells) + f" | {mean['raw']:.4f} |")
    print()

for case, what in [("default", "built-in sensor"), ("x3", "3x residual bias and axial misalignment"),
                   ("one-frame", "built-in sensor, one frame per stand position")]:
    print(f"{case} ({what}): mean corrected |dtf|, deg, over seeds {' '.join(seeds)} (ratio to linear)\n")
    table(case, seeds)
def reference_error(sensor, case, seed_list):
    """The reference row's own toolface error at every check position of the
    case: linear in the set toolface between the 16-deg run's nominal ones."""
    by_azimuth = defaultdict(list)
    for r in positions(f"{sensor}-reference-positions.csv"):
        a = re.search(r"A(\d+)", r["station"]).group(1)
        by_azimuth[a].append((float(r["set_tf"]) % 360.0, float(r["dtf_raw_deg"])))
    out = {}
    for s in seed_list:
        for r in positions(f"{case}/{s}/{methods[0]}.csv"):
            nodes = sorted(by_azimuth[re.search(r"A(\d+)", r["station"]).group(1)])
            tf = float(r["set_tf"]) % 360.0
            ext = [(nodes[-1][0] - 360.0, nodes[-1][1])] + nodes + [(nodes[0][0] + 360.0, nodes[0][1])]
            for (x0, y0), (x1, y1) in zip(ext, ext[1:]):
                if x0 <= tf <= x1:
                    out[(s, r["station"])] = y0 + (tf - x0) / (x1 - x0) * (y1 - y0)
                    break
    return out

first = seeds[0]
print(f"exact (x3 without noise, seed {first}): mean corrected |dtf|, deg (ratio to linear)\n")
table("exact", [first])
print(f"exact, interpolation error proper: mean |corrected error - the reference row's own error|, deg\n")
table("exact", [first], reference_error("x3", "exact", [first]))
for case, sensor in [("default", "default"), ("x3", "x3"), ("one-frame", "default")]:
    print(f"{case}, the reference row's own error removed: mean |corrected error - that error|, deg, "
          f"over seeds {' '.join(seeds)}\n")
    e = reference_error(sensor, case, seeds)
    table(case, seeds, e)
    for s in seeds:  # for interpolation_variants
        with open(f"{case}/{s}/eref.csv", "w") as f:
            for (seed, station), v in e.items():
                if seed == s:
                    f.write(f"{station},{v!r}\n")
with open(f"exact/{first}/eref.csv", "w") as f:
    for (seed, station), v in reference_error("x3", "exact", [first]).items():
        f.write(f"{station},{v!r}\n")
EOF

[[ -x $variants ]] || exit 0
for c in default x3 one-frame; do
  pairs=() triples=()
  for s in $seeds; do
    pairs+=("$c/$s/table.json" "$c/$s/check.csv")
    triples+=("$c/$s/table.json" "$c/$s/check.csv" "$c/$s/eref.csv")
  done
  echo "$c, variants: mean corrected |dtf|, deg, over seeds $seeds (ratio to linear)"
  echo
  "$variants" compare "${pairs[@]}"
  echo
  echo "$c, variants, the reference row's own error removed"
  echo
  "$variants" compare --eref "${triples[@]}"
  echo
done
echo "exact, variants: interpolation error proper"
echo
"$variants" compare --eref "exact/$first/table.json" "exact/$first/check.csv" "exact/$first/eref.csv"
echo
echo "noise gain: rms of the interpolated node noise / the node noise's sd at the query inclination"
echo
"$variants" noise-gain
