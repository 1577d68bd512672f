#!/usr/bin/env python3
"""Hands bubbles to meshio (Debian's python3-meshio): one faired bubble with its per-vertex
class and per-corner texture coordinates, and the live bubbles of a simulation as one mesh with
a per-vertex bubble id, written as VTK XML (.vtu) and read back.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/bubble_to_meshio.py --out out/meshio
"""
import argparse
import pathlib

import meshio
import numpy as np

import bubbles


def one_bubble(out):
    cell = bubbles.random_cell("concave", 5)
    s = bubbles.surface(cell, depth=3)
    mesh = meshio.Mesh(
        points=s.vertices,
        cells=[("triangle", s.triangles)],
        point_data={"vertex_class": s.vertex_class.astype(np.int32)},
        cell_data={"tex_coords": [s.tex_coords.reshape(-1, 6)]},
    )
    path = out / "bubble.vtu"
    mesh.write(path)
    back = meshio.read(path)
    assert np.array_equal(back.points, s.vertices), "meshio changed the positions"
    assert np.array_equal(back.cells_dict["triangle"], s.triangles)
    return path


def population(out):
    sim = bubbles.Simulation(bubbles.analytic_field("rankine"), dt=0.02)
    for i, cell in enumerate(bubbles.seed_rake((0.5, 0, 0), (1.5, 0, 0), [0.2, 0.25, 0.3])):
        sim.add_seed(cell, f"b{i}")
    sim.run(50)
    # The default batch is adaptive: bubble i has the vertices vo[i]:vo[i + 1] and the triangles
    # to[i]:to[i + 1], numbered within the bubble.
    batch = sim.surfaces(depth=2)
    vo, to, k = batch.vertex_offsets, batch.triangle_offsets, len(batch)
    triangles = np.concatenate([batch.triangles[to[b]:to[b + 1]] + vo[b] for b in range(k)])
    bubble_id = np.repeat(batch.ids, np.diff(vo)).astype(np.int32)
    mesh = meshio.Mesh(points=batch.vertices, cells=[("triangle", triangles)],
                       point_data={"bubble_id": bubble_id})
    path = out / "population.vtu"
    mesh.write(path)
    back = meshio.read(path)
    assert back.points.shape == (vo[-1], 3) and set(back.point_data["bubble_id"]) == set(batch.ids)
    return path, k


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/meshio")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print("wrote", one_bubble(out))
    path, k = population(out)
    print(f"wrote {path} ({k} bubbles)")


if __name__ == "__main__":
    main()
