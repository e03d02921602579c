#!/usr/bin/env python3
"""Frame time and memory against resolution and triangle count, per technique.

Two sweeps of `penumbra render`, each row the warm frames' median (the first
frame of every process is dropped), the frame's buffers (stats.json
buffer_bytes) and the process's peak resident memory (getrusage):

    pixels     the default scene at SIZE x SIZE for each of --sizes
    triangles  the default scene with its bunny replaced by a g x g grid of
               bunnies scaled 1/g over the same footprint, for each g of
               --grids (g = 17: 1,061,786 caster triangles), at --size

Each sweep writes OUT/pixels.csv or OUT/triangles.csv and prints a markdown
table with the log-log slope of time against pixels or triangles (1 = linear),
fitted over every point and between the two largest. `plot` draws both CSVs
as log-log panels (OUT/scale.png, OUT/scale.svg) through Debian's matplotlib.

    python3 bench/scale.py pixels [--techniques none hard-sv ...] [--out out/scale]
    python3 bench/scale.py triangles [--grids 1 3 10 17] [--out out/scale]
    /usr/bin/python3 bench/scale.py plot out/scale
    python3 bench/scale.py --self-test
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

TECHNIQUES = ["none", "hard-sv", "hard-sm", "pcf", "accum", "wedge02", "ssv03", "ssoc07",
              "flood04", "dcs08"]
COLUMNS = ["technique", "pixels", "triangles", "median_ms", "buffer_mb", "peak_rss_mb"]
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fit_slope(xs, ys):
    """Least-squares slope of log y against log x."""
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    den = sum((a - mx) ** 2 for a in lx)
    if den == 0:
        raise ValueError("a slope needs two different x")
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / den


def last_slope(xs, ys):
    """Slope of log y against log x between the two largest x."""
    (x0, y0), (x1, y1) = sorted(zip(xs, ys))[-2:]
    return math.log(y1 / y0) / math.log(x1 / x0)


def grid_scene(g, path):
    """The default scene with a g x g grid of bunnies, each scaled 1/g."""
    with open(os.path.join(ROOT, "data/scenes/default.json")) as f:
        scene = json.load(f)
    bunny, ground = scene["objects"]
    ground["mesh"] = os.path.join(ROOT, "data/meshes/plane.drc")
    objects = []
    for i in range(g):
        for j in range(g):
            b = json.loads(json.dumps(bunny))
            b["mesh"] = os.path.join(ROOT, "data/meshes/bunny.drc")
            b["name"] = f"bunny_{i}_{j}"
            if g > 1:
                b["transform"] = {"scale": 1.0 / g,
                                  "translate": [-0.5 + (i + 0.5) / g, 0.0, -0.5 + (j + 0.5) / g]}
            objects.append(b)
    scene["objects"] = objects + [ground]
    scene["name"] = f"grid{g}"
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)


def run_measured(cmd):
    """Runs cmd; its peak resident memory in MB (getrusage of that child)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with {proc.returncode}")
    return usage.ru_maxrss / 1024  # Linux gives kilobytes


def render(binary, scene, technique, size, repeat, out):
    """One `penumbra render` process: its warm median, buffers and peak RSS."""
    rss = run_measured([binary, "render", scene, "-t", technique, "--size", f"{size}x{size}",
                        "--out", out, "--repeat", str(repeat), "-q"])
    with open(os.path.join(out, "stats.json")) as f:
        stats = json.load(f)
    warm = stats["frame_seconds"][1:] or stats["frame_seconds"]
    return {"technique": technique, "pixels": size * size, "triangles": stats["triangles"],
            "median_ms": statistics.median(warm) * 1e3,
            "buffer_mb": stats["buffer_bytes"] / 2**20,
            "peak_rss_mb": rss}


def write_csv(rows, path):
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(tmp, path)  # nothing half-written under the real name


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    missing = set(COLUMNS) - set(rows[0])
    if missing:
        raise ValueError(f"{path}: missing columns {', '.join(sorted(missing))}")
    for r in rows:
        for k in COLUMNS[1:]:
            r[k] = float(r[k])
    return rows


def by_technique(rows):
    groups = {}
    for r in rows:
        groups.setdefault(r["technique"], []).append(r)
    return groups


def table(rows, axis):
    """The markdown table of one sweep: time per point, both slopes, memory."""
    key = "pixels" if axis == "pixels" else "triangles"
    groups = by_technique(rows)
    points = sorted({r[key] for r in rows})
    name = (lambda p: f"{math.isqrt(int(p))}² ms") if axis == "pixels" else \
        (lambda p: f"{int(p):,} tris ms")
    head = ["technique"] + [name(p) for p in points] + \
        ["slope", "slope of the last two", "peak RSS MB first", "peak RSS MB last",
         "buffers MB last"]
    lines = ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
    for t, group in groups.items():
        group.sort(key=lambda r: r[key])
        xs, ys = [r[key] for r in group], [r["median_ms"] for r in group]
        cells = [t] + [f"{y:.1f}" for y in ys] + [f"{fit_slope(xs, ys):.2f}",
                                                   f"{last_slope(xs, ys):.2f}",
                                                   f"{group[0]['peak_rss_mb']:.0f}",
                                                   f"{group[-1]['peak_rss_mb']:.0f}",
                                                   f"{group[-1]['buffer_mb']:.1f}"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def sweep(args):
    os.makedirs(args.out, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        if args.axis == "pixels":
            scene = os.path.join(ROOT, "data/scenes/default.json")
            jobs = [(scene, s) for s in args.sizes]
        else:
            jobs = []
            for g in args.grids:
                grid_scene(g, os.path.join(tmp, f"grid{g}.json"))
                jobs.append((os.path.join(tmp, f"grid{g}.json"), args.size))
        for t in args.techniques:
            for i, (scene, size) in enumerate(jobs):
                rows.append(render(args.bin, scene, t, size, args.repeat,
                                   os.path.join(tmp, f"{t}-{i}")))
    path = os.path.join(args.out, f"{args.axis}.csv")
    write_csv(rows, path)
    print(table(rows, args.axis))
    # Most of a process's resident memory is its shared libraries' pages.
    print(f"\nA process that renders nothing (`penumbra --help`) peaks at "
          f"{run_measured([args.bin, '--help']):.0f} MB.")
    print(f"wrote {path}", file=sys.stderr)


def plot(folder):
    panels = [(axis, os.path.join(folder, f"{axis}.csv")) for axis in ("pixels", "triangles")]
    panels = [(axis, read_csv(p)) for axis, p in panels if os.path.exists(p)]
    if not panels:
        raise ValueError(f"{folder}: neither pixels.csv nor triangles.csv")
    try:
        import matplotlib
    except ImportError as e:
        raise ValueError("matplotlib is missing: run the plot with /usr/bin/python3 "
                         "(scripts/setup.sh installs python3-matplotlib)") from e
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "penumbra"  # the same SVG every run
    matplotlib.rcParams["svg.fonttype"] = "none"  # text as text: a smaller file
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(panels), figsize=(7.5 * len(panels), 6), squeeze=False)
    for ax, (axis, rows) in zip(axes[0], panels):
        for i, (t, group) in enumerate(by_technique(rows).items()):
            group.sort(key=lambda r: r[axis])
            xs, ys = [r[axis] for r in group], [r["median_ms"] for r in group]
            ax.plot(xs, ys, marker="os^vD<>ph*"[i % 10],
                    label=f"{t} (slope {fit_slope(xs, ys):.2f})")
        xs = sorted({r[axis] for r in rows})
        y0 = min(r["median_ms"] for r in rows)
        ax.plot(xs, [y0 * x / xs[0] for x in xs], "k:", lw=1, label="slope 1 (linear)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("pixels" if axis == "pixels" else "triangles in the scene")
        ax.set_ylabel("warm frame, median (ms)")
        ax.set_title("default scene, 256² to 2048²" if axis == "pixels" else
                     "g x g bunnies over the default footprint")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    written = []
    for ext in ("png", "svg"):
        final = os.path.join(folder, f"scale.{ext}")
        tmp = f"{final}.tmp-{os.getpid()}"
        fig.savefig(tmp, format=ext, dpi=100, metadata={"Date": None} if ext == "svg" else {})
        os.replace(tmp, final)
        written.append(final)
    return written


def self_test():
    # Time = 3 x^1.5 exactly: both slopes are 1.5.
    xs = [1.0, 4.0, 16.0, 64.0]
    ys = [3.0 * x ** 1.5 for x in xs]
    assert abs(fit_slope(xs, ys) - 1.5) < 1e-12, fit_slope(xs, ys)
    assert abs(last_slope(xs, ys) - 1.5) < 1e-12
    # The two largest x set the last slope, in any order: log(64/8)/log(16/4) = 1.5.
    assert abs(last_slope([16.0, 1.0, 4.0], [64.0, 1.0, 8.0]) - 1.5) < 1e-12
    # Fitted over (1, 1), (4, 4), (16, 4): log-x -1, 0, 1 about the mean; slope 0.5.
    assert abs(fit_slope([1.0, 4.0, 16.0], [1.0, 4.0, 4.0]) - 0.5) < 1e-12
    try:
        fit_slope([2.0, 2.0], [1.0, 3.0])
        raise AssertionError("one x gave a slope")
    except ValueError:
        pass
    rows = [{"technique": "a", "pixels": 256 * 256, "triangles": 10, "median_ms": 1.0,
             "buffer_mb": 1.0, "peak_rss_mb": 50.0},
            {"technique": "a", "pixels": 512 * 512, "triangles": 10, "median_ms": 4.0,
             "buffer_mb": 4.0, "peak_rss_mb": 60.0}]
    assert table(rows, "pixels").splitlines()[2] == "| a | 1.0 | 4.0 | 1.00 | 1.00 | 50 | 60 | 4.0 |"
    print("scale.py self-test passed")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--self-test", action="store_true", help="check the slope fits and exit")
    sub = ap.add_subparsers(dest="command")
    for axis in ("pixels", "triangles"):
        p = sub.add_parser(axis)
        p.add_argument("--techniques", nargs="+", default=TECHNIQUES)
        p.add_argument("--bin", default=os.environ.get(
            "PENUMBRA", os.path.join(ROOT, "build/pipeline/penumbra")))
        p.add_argument("--out", default="out/scale")
        if axis == "pixels":
            p.add_argument("--sizes", nargs="+", type=int, default=[256, 512, 1024, 2048])
            p.add_argument("--repeat", type=int, default=4)
        else:
            p.add_argument("--grids", nargs="+", type=int, default=[1, 3, 10, 17])
            p.add_argument("--size", type=int, default=512)
            p.add_argument("--repeat", type=int, default=3)
        p.set_defaults(axis=axis)
    p = sub.add_parser("plot")
    p.add_argument("folder")
    args = ap.parse_args()
    if args.self_test:
        self_test()
        return 0
    try:
        if args.command == "plot":
            for path in plot(args.folder):
                print(f"wrote {path}")
        elif args.command:
            if len(set(args.sizes if args.axis == "pixels" else args.grids)) < 2:
                raise ValueError(f"{args.axis}: a slope needs two different points")
            sweep(args)
        else:
            ap.print_usage(sys.stderr)
            return 2
    except (OSError, ValueError, RuntimeError, csv.Error) as e:
        print(f"scale.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
