#!/usr/bin/env bash
# The accuracy study (docs/accuracy.md): every correction method against the
# noise limit - the error a perfect correction would leave - on simulated
# sensors, through the built command line, averaged over seeds.
#
#   bench/accuracy_study.sh [BUILD_DIR] [WORK_DIR]
#     BUILD_DIR  holds the plumb executable (default: build)
#     WORK_DIR   scratch files, a few MB per run (default: /tmp/plumb-accuracy)
#   Environment: SEEDS (3) seeds per case, SENSORS (the examples/sensors/*.json
#   of the study), STANDS ("100 1": frames averaged per stand position),
#   METHODS (spline,triangulation,linear,model).
#
# For every sensor, stand averaging and seed s:
#   plumb simulate stand --sensor S --samples N --seed 100+s
#   plumb simulate check --sensor S --seed 200+s --incs <the paper's, 0.12, 0.06>
#                                        (one frame per position, with clean readings)
#   plumb calibrate stand.csv --sigma <paper> --inc-accuracy <paper> --json   (theta_lim, the CV's default)
#   plumb evaluate table.json check.csv --method METHODS --json
# and prints, per sensor x stand, one table per quantity (toolface, azimuth):
# per check band the mean |error| raw, per method, of the default the
# cross-validation chose (per seed), and the noise limit from the clean
# readings, all means over seeds; then the ratios to the noise limit. Bands
# below theta_lim (eq. 7) are listed apart, with a check that no method makes
# the mean error worse than raw. At the end the claims of docs/accuracy.md,
# each PASS or FAIL with its numbers. Exit status 0 even when a claim fails
# (the study reports; tests/test_accuracy.cpp asserts).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
work=${2:-/tmp/plumb-accuracy}
seeds=${SEEDS:-3}
stands=${STANDS:-"100 1"}
methods=${METHODS:-spline,triangulation,linear,model}
sensors=${SENSORS:-"$here/../examples/sensors/default.json $here/../examples/sensors/large_residual.json $here/../examples/sensors/outside_model.json"}
plumb=$(cd "$build" && pwd)/plumb
[[ -x $plumb ]] || { echo "accuracy_study: no executable $plumb (build target plumb_cli)" >&2; exit 2; }
command -v python3 >/dev/null || { echo "accuracy_study: needs python3" >&2; exit 2; }
mkdir -p "$work"

# The paper's accelerometer sigmas and inclination accuracy (include/plumb/core/paper.hpp), for theta_lim.
sigma=1.274e-4,1.223e-4,1.211e-4
inc_accuracy=0.15
# The paper's check inclinations (Figs. 6-7) and two below theta_lim (about 0.16 deg with these).
check_incs=7.03,3.13,1.56,0.77,0.40,0.23,0.12,0.06

runs=()
for sensor in $sensors; do
  name=$(basename "$sensor" .json)
  for n in $stands; do
    for s in $(seq 1 "$seeds"); do
      d=$work/$name/stand$n/seed$s
      mkdir -p "$d"
      "$plumb" simulate stand --sensor "$sensor" --samples "$n" --seed $((100 + s)) -o "$d/stand.csv"
      "$plumb" simulate check --sensor "$sensor" --seed $((200 + s)) --incs "$check_incs" -o "$d/check.csv"
      "$plumb" calibrate "$d/stand.csv" -o "$d/table.json" --sigma "$sigma" --inc-accuracy "$inc_accuracy" \
        --json >"$d/calibrate.json"
      "$plumb" evaluate "$d/table.json" "$d/check.csv" --method "$methods" --json >"$d/evaluate.json"
      runs+=("$name" "$n" "$s" "$d")
    done
  done
done

python3 - "$methods" "${runs[@]}" <<'EOF'
import json, sys
from collections import defaultdict

methods = sys.argv[1].split(",")
args = sys.argv[2:]
cases = defaultdict(list)  # (sensor, stand) -> [(seed, calibrate, evaluate)]
for i in range(0, len(args), 4):
    name, n, s, d = args[i:i + 4]
    cal = json.load(open(f"{d}/calibrate.json"))
    ev = json.load(open(f"{d}/evaluate.json"))
    cases[(name, int(n))].append((int(s), cal, ev))

claims = []

def mean(v):
    return sum(v) / len(v)

def summarize(runs):
    """Per band (by its label): mean over seeds of inc, raw, limit, each method and the CV default."""
    bands = {}
    for _, cal, ev in runs:
        default = cal["default_method"]["method"]
        for b in ev["bands"]:
            e = bands.setdefault(b["band"], defaultdict(list))
            e["inc"].append(b["inc_mean_deg"])
            for q in ("tf", "azi"):
                e[q + ":raw"].append(b[q + "_raw_mean_deg"])
                e[q + ":limit"].append(b[q + "_limit_clean_mean_deg"])
                for c in b["corrected"]:
                    e[q + ":" + c["method"]].append(c[q + "_mean_deg"])
                    if c["method"] == default:
                        e[q + ":default"].append(c[q + "_mean_deg"])
    out = []
    for label, e in bands.items():
        out.append({k: mean(v) for k, v in e.items()} | {"band": label})
    return sorted(out, key=lambda r: -r["inc"])

for (name, n), runs in cases.items():
    inc_lim = mean([cal["limits"]["inc_lim_deg"] for _, cal, _ in runs])
    defaults = [cal["default_method"]["method"] for _, cal, _ in runs]
    rows = summarize(runs)
    cols = ["raw"] + methods + ["default", "limit"]
    print(f"\n## sensor {name}, stand {n} frame(s) per position, {len(runs)} seeds; theta_lim {inc_lim:.3f} deg; "
          f"CV default per seed: {', '.join(defaults)}")
    for _, cal, _ in runs[:1]:
        print(f"   (seed 1: {cal['default_method']['reason']})")
    for q, qname in (("tf", "toolface"), ("azi", "azimuth")):
        print(f"\n{qname}: mean |error|, deg (means over seeds)")
        print("  inc_deg " + "".join(f"{c:>14}" for c in cols))
        for r in rows:
            mark = "" if r["inc"] >= inc_lim else "   (below theta_lim)"
            print(f"  {r['inc']:7.3f} " + "".join(f"{r.get(q + ':' + c, float('nan')):14.4f}" for c in cols) + mark)
        print(f"{qname}: ratio to the noise limit")
        print("  inc_deg " + "".join(f"{c:>14}" for c in cols[:-1]))
        for r in rows:
            lim = r[q + ":limit"]
            print(f"  {r['inc']:7.3f} " +
                  "".join(f"{r.get(q + ':' + c, float('nan')) / lim:14.2f}" for c in cols[:-1]))

    # Below theta_lim: never worse than raw (each method and the default), else flagged.
    for r in rows:
        if r["inc"] >= inc_lim:
            continue
        for q in ("tf", "azi"):
            worse = [c for c in methods + ["default"] if q + ":" + c in r and r[q + ":" + c] > r[q + ":raw"]]
            claims.append((f"{name}, stand {n}: below theta_lim ({r['inc']:.3f} deg) {q} never worse than raw",
                           not worse, "worse: " + ", ".join(worse) if worse else "all methods <= raw"))

    inside = [r for r in rows if inc_lim <= r["inc"] <= 7.5]
    if "model" in methods and inside:
        if name == "default":
            worst = max(r["tf:model"] / r["tf:limit"] for r in inside)
            claims.append((f"default, stand {n}: model within 1.25x of the noise limit, theta_lim..7 deg (tf)",
                           worst <= 1.25, f"worst {worst:.3f}x"))
            others = [m for m in methods if m != "model"]
            worst = max(r["tf:model"] / min(r["tf:" + m] for m in others) for r in inside)
            claims.append((f"default, stand {n}: model nowhere > 1.05x the best other method (tf)",
                           worst <= 1.05, f"worst {worst:.3f}x"))
        if name == "large_residual":
            top = inside[0]
            pre = top["tf:spline"] / top["tf:limit"]
            claims.append((f"large_residual, stand {n}: spline >= 3x the noise limit at {top['inc']:.2f} deg",
                           pre >= 3.0, f"{pre:.2f}x"))
            worst = max(r["tf:model"] / r["tf:limit"] for r in inside)
            claims.append((f"large_residual, stand {n}: model within 1.5x of the noise limit, theta_lim..7 deg (tf)",
                           worst <= 1.5, f"worst {worst:.3f}x"))
    if name == "outside_model" and inside:
        picked = sum(d != "model" for d in defaults)
        claims.append((f"outside_model, stand {n}: the CV picks another method than model",
                       picked == len(defaults), f"{picked} of {len(defaults)} seeds ({', '.join(defaults)})"))
        worst = max(r["tf:default"] / r["tf:spline"] for r in inside)
        claims.append((f"outside_model, stand {n}: the chosen method no worse than the spline, theta_lim..7 deg (tf)",
                       worst <= 1.0 + 1e-12, f"worst {worst:.3f}x the spline"))

print("\n## claims")
for text, ok, detail in claims:
    print(f"  {'PASS' if ok else 'FAIL'}  {text}: {detail}")
EOF
