#!/usr/bin/python3
"""Panels of time series for the ground tools (ground/plot/plot.cpp writes the CSVs and calls this).

usage: lfe_plot.py CSV PNG [CSV PNG ...]   (one figure per pair: matplotlib is imported once)

CSV: optional lines '# title: T', '# xlabel: X', '# ylabel: Y', then a header and rows; the first
column is x; every other column NAME gets its own panel, drawn as points, and a column NAME:fit is
drawn as a line in NAME's panel. Empty cells are gaps (NaN).
Exit codes: 0 written, 2 bad input, 3 matplotlib not installed.
"""
import csv
import math
import sys


def figure(plt, csv_path, png):
    meta = {}
    try:
        with open(csv_path, newline="") as f:
            lines = f.read().splitlines()
    except OSError as e:
        print(f"lfe_plot: cannot read '{csv_path}': {e}", file=sys.stderr)
        return False
    while lines and lines[0].startswith("# "):
        key, _, value = lines.pop(0)[2:].partition(": ")
        meta[key] = value
    rows = list(csv.reader(lines))
    if not rows or len(rows[0]) < 2:
        print(f"lfe_plot: '{csv_path}' has no data columns", file=sys.stderr)
        return False
    header = rows[0]
    cols = [[(float(v) if v != "" else math.nan) for v in c] for c in zip(*rows[1:])] if rows[1:] \
        else [[] for _ in header]
    x = cols[0]
    panels = [h for h in header[1:] if not h.endswith(":fit")]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                             figsize=(10, 2.4 * len(panels) + 0.8))
    ylabel = meta.get("ylabel", "")
    for i, name in enumerate(panels):
        ax = axes[i][0]
        ax.plot(x, cols[header.index(name)], ".", markersize=1.5, color="tab:blue", label=name)
        if name + ":fit" in header:
            ax.plot(x, cols[header.index(name + ":fit")], "-", linewidth=1.0, color="tab:red",
                    label="fit")
            ax.legend(loc="upper right", fontsize=8)
        ax.set_ylabel(f"{name} [{ylabel}]" if ylabel else name)
        ax.grid(True, alpha=0.3)
    axes[-1][0].set_xlabel(meta.get("xlabel", ""))
    fig.suptitle(meta.get("title", ""))
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return True


def main():
    args = sys.argv[1:]
    if not args or len(args) % 2 or args[0] in ("-h", "--help"):
        print(__doc__, file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("lfe_plot: matplotlib is not installed (Debian: apt-get install python3-matplotlib)",
              file=sys.stderr)
        return 3
    ok = True
    for i in range(0, len(args), 2):
        ok = figure(plt, args[i], args[i + 1]) and ok
    return 0 if ok else 2


if __name__ == "__main__":
    sys.exit(main())
