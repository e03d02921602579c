#!/usr/bin/env python3
"""Plots penumbra's stability curves (penumbra stress --curves): receivers
RMSE against the scene's scale and against its distance from the origin, one
line per configuration, log x; writes curves.png and curves.svg beside the csv.

    python3 bench/plot_curves.py OUT/curves.csv [--configs LABEL ...]
    python3 bench/plot_curves.py --self-test
"""
import argparse
import csv
import os
import sys


def read(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            r["value"] = float(r["value"])
            r["finished"] = r["finished"] == "1"
            r["not_finite"] = int(r["not_finite"])
            r["receivers_rmse"] = float(r["receivers_rmse"])
            rows.append(r)
    return rows


def series(rows, axis, config):
    """(x, y) of one configuration on one axis, x sorted; offset 0 is drawn
    at 1 (a log axis has no 0), failed or non-finite points at y = 1."""
    pts = []
    for r in rows:
        if r["axis"] != axis or r["config"] != config:
            continue
        x = r["value"] if r["value"] > 0 else 1.0
        ok = r["finished"] and r["not_finite"] == 0
        pts.append((x, r["receivers_rmse"] if ok else 1.0))
    pts.sort()
    return [p[0] for p in pts], [p[1] for p in pts]


def plot(rows, out_base, configs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    if not configs:
        configs = []
        for r in rows:
            if r["config"] not in configs:
                configs.append(r["config"])
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.5))
    for ax, axis, label in ((axes[0], "scale", "scene scale"),
                            (axes[1], "offset", "distance from the origin (0 drawn at 1)")):
        for c in configs:
            x, y = series(rows, axis, c)
            if x:
                style = "--" if "arithmetic=exact" in c else "-"
                width = 2.5 if c == "reference" else 1.2
                ax.plot(x, [max(v, 1e-4) for v in y], style, marker="o", markersize=3,
                        linewidth=width, label=c)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("receivers RMSE of V (failed or NaN: 1)")
        ax.grid(True, which="both", alpha=0.3)
    axes[1].legend(fontsize=7, loc="upper left", ncol=2)
    fig.suptitle("penumbra stress --curves: the plate case, judged against its untransformed reference")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(out_base + "." + ext, dpi=110)
    return out_base + ".png"


def self_test():
    rows = [
        {"axis": "offset", "value": 0.0, "config": "a", "finished": True, "not_finite": 0, "receivers_rmse": 0.1},
        {"axis": "offset", "value": 10.0, "config": "a", "finished": False, "not_finite": 0, "receivers_rmse": 0.0},
        {"axis": "offset", "value": 100.0, "config": "a", "finished": True, "not_finite": 3, "receivers_rmse": 0.2},
        {"axis": "scale", "value": 1.0, "config": "a", "finished": True, "not_finite": 0, "receivers_rmse": 0.1},
    ]
    x, y = series(rows, "offset", "a")
    assert x == [1.0, 10.0, 100.0], x
    assert y == [0.1, 1.0, 1.0], y
    assert series(rows, "scale", "b") == ([], [])
    print("plot_curves self-test passed")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", nargs="?")
    p.add_argument("--configs", nargs="*", default=[])
    p.add_argument("--self-test", action="store_true")
    a = p.parse_args()
    if a.self_test:
        self_test()
        return 0
    if not a.csv:
        p.error("give curves.csv, or --self-test")
    rows = read(a.csv)
    if not rows:
        print(f"plot_curves: {a.csv}: no rows", file=sys.stderr)
        return 2
    out = plot(rows, os.path.splitext(a.csv)[0], a.configs)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
