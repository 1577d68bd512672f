#!/usr/bin/env python3
"""Worked research example (docs/python.md): a sweep over fairing operators and their
parameters across cell kinds, measuring containment (exact verification), the largest
neighbour angle (max dihedral between edge-adjacent triangles) and the volume ratio
(bubble volume / bounding volume). Writes a CSV, a Markdown table and a matplotlib figure.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/fairing_sweep.py --out out/sweep
"""
import argparse
import concurrent.futures
import csv
import os
import pathlib

import numpy as np

import bubbles

# (label, surface() keywords): the operator and the parameter that is varied. finishing_pairs=0
# is the paper's schedule alone; the library's default adds 5 Taubin lambda|mu pairs at the
# finest level (docs/fairing.md).
CONFIGS = [
    ("none (control mesh)", dict(fairing="none", finishing_pairs=0)),
    ("umbrella lambda=0.25", dict(fairing="umbrella", lambda_=0.25, finishing_pairs=0)),
    ("umbrella lambda=0.5", dict(fairing="umbrella", lambda_=0.5, finishing_pairs=0)),
    ("umbrella lambda=0.75", dict(fairing="umbrella", lambda_=0.75, finishing_pairs=0)),
    ("curvature-weighted 1/level", dict(iterations_per_level=1, finishing_pairs=0)),
    ("curvature-weighted 2/level (paper)", dict(iterations_per_level=2, finishing_pairs=0)),
    ("curvature-weighted 2/level + 6 final", dict(final_iterations=6, finishing_pairs=0)),
    ("curvature-weighted 4/level", dict(iterations_per_level=4, finishing_pairs=0)),
    ("c-w 2/level + 5 finishing pairs (default)", dict()),
    ("c-w 2/level + 10 finishing pairs", dict(finishing_pairs=10)),
]


def measure(kind, seed, options, depth):
    """One bubble: (contained and not self-intersecting, max neighbour angle, volume ratio)."""
    cell = bubbles.random_cell(kind, seed)
    s = bubbles.surface(cell, depth=depth, **options)
    report = bubbles.verify(s.vertices, s.triangles, cell)
    m = bubbles.surface_metrics(s.vertices, s.triangles, cell)
    return report.valid, m.smooth.max_dihedral_deg, m.volume_ratio


def sweep(kinds, cells, depth, workers):
    """Rows of (kind, config, valid fraction, mean and worst max angle, mean volume ratio)."""
    rows = []
    # The bindings release the GIL in surface() and verify(), so threads run in parallel.
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        for kind in kinds:
            for label, options in CONFIGS:
                results = list(pool.map(lambda seed: measure(kind, seed, options, depth),
                                        range(1, cells + 1)))
                valid, angle, ratio = (np.array(x, dtype=float) for x in zip(*results))
                rows.append(dict(kind=kind, fairing=label, cells=cells, valid=valid.mean(),
                                 max_angle_mean=angle.mean(), max_angle_worst=angle.max(),
                                 volume_ratio=ratio.mean()))
    return rows


def write_table(rows, out):
    with open(out / "fairing-sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["| cell kind | fairing | valid | max neighbour angle, mean (worst) | volume ratio |",
             "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['kind']} | {r['fairing']} | {100 * r['valid']:.0f}% | "
                     f"{r['max_angle_mean']:.1f} deg ({r['max_angle_worst']:.1f}) | "
                     f"{r['volume_ratio']:.3f} |")
    (out / "fairing-sweep.md").write_text("\n".join(lines) + "\n")
    return lines


def write_figure(rows, kinds, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [label for label, _ in CONFIGS]
    fig, axes = plt.subplots(1, 2, figsize=(13, 3 + 0.35 * len(labels) * max(1, len(kinds) / 4)),
                             sharey=True)
    y = np.arange(len(labels))
    height = 0.8 / len(kinds)
    for k, kind in enumerate(kinds):
        mine = {r["fairing"]: r for r in rows if r["kind"] == kind}
        offset = (k - (len(kinds) - 1) / 2) * height
        axes[0].barh(y + offset, [mine[lb]["max_angle_mean"] for lb in labels], height, label=kind)
        axes[1].barh(y + offset, [mine[lb]["volume_ratio"] for lb in labels], height, label=kind)
    axes[0].set_yticks(y, labels)
    axes[0].invert_yaxis()
    axes[0].set_xlabel("max neighbour angle (deg), mean over cells: lower is smoother")
    axes[1].set_xlabel("volume ratio (bubble / bounding volume), mean over cells")
    axes[1].set_xlim(min(0.5, min(r["volume_ratio"] for r in rows) - 0.05), 1.0)
    valid = min(r["valid"] for r in rows)
    fig.suptitle(f"Fairing sweep, depth-2 bubbles, {rows[0]['cells']} random cells per kind "
                 f"(every bubble verified exactly; lowest valid fraction {100 * valid:.0f}%)")
    handles, names = axes[0].get_legend_handles_labels()
    fig.legend(handles, names, title="cell kind", ncol=min(len(kinds), 9), loc="lower center")
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.savefig(out / "fairing-sweep.png", dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/fairing-sweep", help="output folder")
    parser.add_argument("--cells", type=int, default=12, help="random cells per kind")
    parser.add_argument("--depth", type=int, default=2)
    parser.add_argument("--kinds", default=",".join(bubbles.CELL_KINDS),
                        help="comma-separated cell kinds (default: all of bubbles.CELL_KINDS)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    kinds = args.kinds.split(",")
    rows = sweep(kinds, args.cells, args.depth, args.workers)
    print("\n".join(write_table(rows, out)))
    write_figure(rows, kinds, out)
    print(f"wrote {out / 'fairing-sweep.csv'}, {out / 'fairing-sweep.md'}, "
          f"{out / 'fairing-sweep.png'}")


if __name__ == "__main__":
    main()
