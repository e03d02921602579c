#!/usr/bin/env python3
"""Run time against error from `penumbra bench`'s results.csv.

One panel per (scene, size): median wall time (ms) against the V RMSE on the
penumbra, both on log axes, one marker per technique (Embree reference rows
included), every configuration labelled, and the Pareto front drawn: the
configurations no other one beats on both time and error. Writes PLOT.png
and PLOT.svg (default: plot.png / plot.svg beside the CSV).

    python3 bench/plot.py out/bench/results.csv [--out out/bench/plot]
    python3 bench/plot.py --self-test
"""
import argparse
import csv
import math
import os
import sys

# One marker and one colour per technique; later techniques get the rest.
MARKERS = {"none": "x", "hard-sv": "s", "hard-sm": "D", "pcf": "v", "accum": "o",
           "reference": "*"}
COLOURS = ["tab:gray", "tab:orange", "tab:green", "tab:red", "tab:blue", "black", "tab:purple",
           "tab:brown", "tab:pink", "tab:olive", "tab:cyan"]


def style(technique, seen):
    if technique not in seen:
        seen[technique] = COLOURS[len(seen) % len(COLOURS)]
    return MARKERS.get(technique, "^"), seen[technique]


def pareto_front(points):
    """Indices of the points (time, error) not dominated by another: none is
    at most as slow and at most as wrong and strictly better in one. Sorted by
    time."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def self_test():
    pts = [(1.0, 0.5), (2.0, 0.6), (3.0, 0.1), (0.5, 0.9), (3.0, 0.1), (4.0, 0.05), (2.0, 0.5)]
    front = pareto_front(pts)
    # (2, 0.6) and (2, 0.5) are beaten by (1, 0.5); the second (3, 0.1) ties the first.
    assert front == [3, 0, 2, 5], front
    assert pareto_front([]) == []
    assert pareto_front([(1.0, 1.0)]) == [0]
    print("plot.py self-test passed")


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"scene", "width", "height", "configuration", "median_ms", "penumbra_rmse"}
    if not rows:
        raise ValueError(f"{path}: no rows")
    missing = need - set(rows[0])
    if missing:
        raise ValueError(f"{path}: missing columns {', '.join(sorted(missing))}")
    return rows


def plot(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "penumbra"  # the same SVG every run
    import matplotlib.pyplot as plt

    panels = {}
    for r in rows:
        panels.setdefault((r["scene"], f'{r["width"]}x{r["height"]}'), []).append(r)
    fig, axes = plt.subplots(1, len(panels), figsize=(7 * len(panels), 5.5), squeeze=False)
    colours = {t: COLOURS[i] for i, t in enumerate(MARKERS)}
    for ax, ((scene, size), group) in zip(axes[0], sorted(panels.items())):
        pts, labels = [], []
        for r in group:
            t, e = float(r["median_ms"]), float(r["penumbra_rmse"])
            if not (t > 0 and e > 0):
                continue  # log axes: an exact row has no place (and none exists)
            technique = r["configuration"].split()[0]
            pts.append((t, e))
            labels.append(r["configuration"])
            marker, colour = style(technique, colours)
            ax.scatter([t], [e], marker=marker, color=colour, s=60, label=technique, zorder=3)
            ax.annotate(r["configuration"], (t, e), textcoords="offset points", xytext=(5, 4),
                        fontsize=7)
        front = pareto_front(pts)
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "k--", lw=1,
                label="Pareto front", zorder=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("median wall time per frame (ms)")
        ax.set_ylabel("V RMSE on the penumbra")
        ax.set_title(f"{scene} {size}")
        ax.grid(True, which="both", alpha=0.3)
        handles, names = ax.get_legend_handles_labels()
        unique = dict(zip(names, handles))
        ax.legend(unique.values(), unique.keys(), fontsize=8)
    fig.tight_layout()
    written = []
    for ext in ("png", "svg"):
        final = f"{out}.{ext}"
        tmp = f"{final}.tmp-{os.getpid()}"
        fig.savefig(tmp, format=ext, dpi=120, metadata={"Date": None} if ext == "svg" else {})
        os.replace(tmp, final)  # nothing half-written under the real name
        written.append(final)
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="?", help="results.csv from penumbra bench")
    ap.add_argument("--out", help="output path without extension (default: CSV folder/plot)")
    ap.add_argument("--self-test", action="store_true", help="check the Pareto front and exit")
    args = ap.parse_args()
    if args.self_test:
        self_test()
        return 0
    if not args.csv:
        print("plot.py: a results.csv is needed (or --self-test)", file=sys.stderr)
        return 2
    try:
        rows = read_rows(args.csv)
    except (OSError, ValueError, csv.Error) as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 2
    out = args.out or os.path.join(os.path.dirname(os.path.abspath(args.csv)), "plot")
    for path in plot(rows, out):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
