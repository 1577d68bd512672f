#!/usr/bin/python3
"""The smoothness of a run's written surfaces, read back with VTK's own reader.

For every step file `bubbles_*.vtp` of a run directory (`bubbles run SCENE --out DIR`), every
bubble (its points share one `bubble_id`) gets the largest angle between the normals of two
triangles that share an edge, the measure of docs/fairing.md. Prints one line per run: the number
of bubble surfaces, the largest angle, how many surfaces exceed 60 and 90 degrees, and the
triangle counts seen (adaptive surfaces, docs/adaptive-subdivision.md, differ per bubble).
Needs numpy and VTK (/usr/bin/python3 with python3-paraview or python3-vtk9).

Usage: run_smoothness.py RUN_DIR [RUN_DIR ...]
"""
import glob
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def largest_angles(path):
    """Largest neighbour angle (degrees) and triangle count of each bubble of one .vtp file."""
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    points = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    ids = vtk_to_numpy(poly.GetPointData().GetArray("bubble_id"))
    cells = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    out = {}
    owner = ids[cells[:, 0]]
    for b in np.unique(owner):
        tris = cells[owner == b]
        p = points
        n = np.cross(p[tris[:, 1]] - p[tris[:, 0]], p[tris[:, 2]] - p[tris[:, 0]])
        length = np.linalg.norm(n, axis=1)
        n = n / np.where(length > 0, length, 1)[:, None]
        # Each undirected edge's two triangles.
        edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
        owner_tri = np.tile(np.arange(len(tris)), 3)
        key = np.sort(edges, axis=1)
        order = np.lexsort((key[:, 1], key[:, 0]))
        pairs = owner_tri[order].reshape(-1, 2)
        cos = np.clip(np.einsum("ij,ij->i", n[pairs[:, 0]], n[pairs[:, 1]]), -1, 1)
        out[int(b)] = (float(np.degrees(np.arccos(cos)).max()), len(tris))
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    for run in argv[1:]:
        files = sorted(glob.glob(os.path.join(run, "bubbles_*.vtp")))
        if not files:
            print(f"{run}: no bubbles_*.vtp files")
            return 1
        angles, counts = [], set()
        for f in files:
            for angle, triangles in largest_angles(f).values():
                angles.append(angle)
                counts.add(triangles)
        a = np.array(angles)
        print(f"{run}: {len(files)} steps, {len(a)} surfaces, largest {a.max():.1f} deg, "
              f"median {np.median(a):.1f} deg, above 60: {(a > 60).sum()}, above 90: {(a > 90).sum()}, "
              f"triangles per bubble {min(counts)}..{max(counts)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
