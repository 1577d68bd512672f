"""The largest angle between neighbouring triangle normals on every bubble of every step of the
bundled scenes (data/scenes/*.json), with the scenes' own surface options: the figure the
smoothness target "no angle above 60 degrees on any surface of any bundled scene at any step"
(docs/fairing.md) is measured by. Bubbles whose cell is not star-shaped (status must_break: the
unfaired control surface is drawn) are counted apart, since no fairing applies to them.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/scene_smoothness.py [--every N]
        [--adaptive | --uniform] [--out docs/scene-smoothness.csv] [scene.json ...]

Adaptive subdivision is the library's default (docs/adaptive-subdivision.md): each refined bubble
then has its own triangles. --uniform builds every scene's surfaces at uniform depth;
--adaptive turns adaptive subdivision on even where a scene turns it off (the scene's own
budget and threshold when its surface.adaptive sets them, the library's defaults otherwise).

Prints one line per scene and writes a CSV row per scene: steps looked at, bubble surfaces, the
largest angle and where (step, bubble id), surfaces above 60 and above 90 degrees, and the
must_break surfaces.
"""
import argparse
import csv
import pathlib
import sys
import time

import numpy as np

import bubbles


def edge_pairs(triangles):
    """For a closed triangle mesh: the two triangles beside each edge, as an (e, 2) array."""
    t = np.asarray(triangles)
    edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    owner = np.tile(np.arange(len(t)), 3)
    key = np.sort(edges, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, owner = key[order], owner[order]
    assert np.all(key[0::2] == key[1::2]), "not a closed two-manifold mesh"
    return np.stack([owner[0::2], owner[1::2]], axis=1)


def largest_angles(vertices, triangles, pairs):
    """The largest neighbour angle (degrees) of each surface in `vertices` ((k, n, 3))."""
    v = np.asarray(vertices)
    t = np.asarray(triangles)
    a, b, c = v[:, t[:, 0]], v[:, t[:, 1]], v[:, t[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.maximum(np.linalg.norm(n, axis=2, keepdims=True), 1e-300)
    cos = np.einsum("kij,kij->ki", n[:, pairs[:, 0]], n[:, pairs[:, 1]])
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))).max(axis=1)


def bubble_angles(batch, ok):
    """The largest neighbour angle of each ok surface of an adaptive batch (each bubble has its
    own triangles), and the triangle counts."""
    angles, counts = [], []
    vo, to = batch.vertex_offsets, batch.triangle_offsets
    for i in np.flatnonzero(ok):
        v = batch.vertices[vo[i]:vo[i + 1]]
        t = batch.triangles[to[i]:to[i + 1]]
        angles.append(largest_angles(v[None], t, edge_pairs(t))[0])
        counts.append(len(t))
    return np.array(angles), counts


def measure(path, every, adaptive=None):
    """adaptive: None keeps the scene's setting; True or False overrides it."""
    scene = bubbles.load_scene(str(path))
    objects = bubbles.build_scene(scene)
    sim = bubbles.make_simulation(objects)
    options = dict(objects.surface_options)
    if adaptive is not None:
        options["adaptive"] = adaptive
    result = dict(scene=path.stem, adaptive=bool(options["adaptive"]), steps=0, surfaces=0,
                  worst=0.0, worst_step=-1, worst_id=-1, above_60=0, above_90=0, must_break=0,
                  max_triangles=0)
    pairs = None
    for step in range(objects.steps + 1):
        if step > 0:
            sim.step()
        if step % every and step != objects.steps:
            continue
        if len(sim.alive) == 0:
            break
        batch = sim.surfaces(**options)
        ok = batch.status == 0
        result["must_break"] += int(np.count_nonzero(~ok))
        result["steps"] += 1
        if not np.any(ok):
            continue
        if batch.adaptive:
            angles, counts = bubble_angles(batch, ok)
            result["max_triangles"] = max(result["max_triangles"], max(counts))
        else:
            if pairs is None:
                pairs = edge_pairs(batch.triangles)
            angles = largest_angles(batch.vertices[ok], batch.triangles, pairs)
            result["max_triangles"] = len(batch.triangles)
        result["surfaces"] += len(angles)
        result["above_60"] += int(np.count_nonzero(angles > 60))
        result["above_90"] += int(np.count_nonzero(angles > 90))
        k = int(np.argmax(angles))
        if angles[k] > result["worst"]:
            result.update(worst=float(angles[k]), worst_step=step, worst_id=int(batch.ids[ok][k]))
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenes", nargs="*", type=pathlib.Path)
    parser.add_argument("--every", type=int, default=1, help="look at every n-th step (default 1)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--adaptive", action="store_true",
                      help="build the surfaces with adaptive subdivision on")
    mode.add_argument("--uniform", action="store_true",
                      help="build the surfaces at uniform depth (adaptive subdivision off)")
    parser.add_argument("--out", type=pathlib.Path, help="CSV file to write")
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parents[2]
    scenes = args.scenes or sorted((root / "data" / "scenes").glob("*.json"))
    rows = []
    for path in scenes:
        start = time.perf_counter()
        r = measure(path, max(1, args.every),
                    True if args.adaptive else False if args.uniform else None)
        r["seconds"] = round(time.perf_counter() - start, 1)
        rows.append(r)
        print("%-22s %s%4d steps %6d surfaces  largest %6.1f deg (step %d, bubble %d)  >60: %d  "
              ">90: %d  must_break: %d  triangles <= %d  (%.1f s)" % (
                  r["scene"], "adaptive " if r["adaptive"] else "", r["steps"], r["surfaces"],
                  r["worst"], r["worst_step"], r["worst_id"], r["above_60"], r["above_90"],
                  r["must_break"], r["max_triangles"], r["seconds"]),
              flush=True)
    if args.out:
        with open(args.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
