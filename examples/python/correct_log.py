#!/usr/bin/env python3
"""Correct a log with the Python module plumb, and plot it (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/correct_log.py TABLE.json LOG.csv [PLOT.png]

LOG.csv is a log in the project's CSV (docs/formats.md): a header, '#' comment
lines, columns gx,gy,gz and, for the azimuth, bx,by,bz; any other column is
left alone. Prints a summary of the corrected angles and the rows' flags;
with matplotlib installed (Debian's python3-matplotlib) draws the raw and the
corrected toolface and azimuth against the row into PLOT.png (default
corrected.png), without it says so and skips the plot.
"""
import collections
import sys

import numpy as np

import plumb


def read_log(path):
    """The triads of a plumb CSV log: g and b as (N, 3) float64 arrays (b None without bx,by,bz)."""
    with open(path) as f:  # the header is the first line that is neither blank nor a '#' comment
        lines = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    log = np.genfromtxt(lines, delimiter=",", names=True, dtype=float, ndmin=1)
    names = log.dtype.names
    if not all(c in names for c in ("gx", "gy", "gz")):
        sys.exit(f"{path}: no gx,gy,gz columns (it has {', '.join(names)})")
    g = np.column_stack([log[c] for c in ("gx", "gy", "gz")])
    b = np.column_stack([log[c] for c in ("bx", "by", "bz")]) if all(c in names for c in ("bx", "by", "bz")) else None
    return g, b


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__.strip().splitlines()[2].strip())
    table_path, log_path = sys.argv[1], sys.argv[2]
    plot_path = sys.argv[3] if len(sys.argv) == 4 else "corrected.png"
    try:
        table = plumb.load_table(table_path)
        g, b = read_log(log_path)
        r = plumb.correct(table, g, b)  # the table's recorded method
    except (ValueError, OSError) as e:
        sys.exit(f"correct_log: {e}")

    print(f"{log_path}: {len(g)} rows corrected by {table_path} (method {table.default_method})")
    for name in ("inc_corr_deg", "tf_corr_deg", "azi_corr_deg"):
        v = r[name]
        ok = ~np.isnan(v)
        print(f"  {name:<13} {ok.sum():>7} values, {len(v) - ok.sum()} empty")
    dtf = (r["tf_corr_deg"] - r["tf_deg"] + 180) % 360 - 180
    print(f"  toolface correction: mean {np.nanmean(dtf):+.3f} deg, largest {np.nanmax(np.abs(dtf)):.3f} deg")
    words = collections.Counter("|".join(plumb.flag_names(int(f))) or "none" for f in r["flags"])
    for w, n in words.most_common():
        print(f"  flags {w}: {n} rows")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: python3-matplotlib): no plot")
        return
    rows = np.arange(len(g))
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    for ax, raw, corr, what in [(axes[0], "tf_deg", "tf_corr_deg", "toolface"),
                                (axes[1], "azi_deg", "azi_corr_deg", "azimuth")]:
        ax.plot(rows, r[raw], ".", ms=2, label=f"{what}, raw")
        ax.plot(rows, r[corr], ".", ms=2, label=f"{what}, corrected")
        ax.set_ylabel(f"{what}, deg")
        ax.legend(loc="upper right")
    axes[1].set_xlabel("row")
    fig.suptitle(f"{log_path} corrected by {table_path}")
    fig.savefig(plot_path, dpi=120)
    print(f"plot: {plot_path}")


if __name__ == "__main__":
    main()
