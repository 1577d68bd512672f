"""paraview.point_arrays: the Input's point arrays on the bubbles (Interpolate Flow Arrays,
docs/paraview.md). On a vtkImageData and on a vtkStructuredGrid with stretched (non-uniform,
axis-aligned) cells, arrays affine in space are interpolated exactly by the cells' trilinear
weights, so at every bubble vertex, at every step, the scalar "p" = 2x + 3y - z, the
3-component "g" = (x - y, 2z, x + y + z) and the selected vectors themselves equal their affine
values at the vertex to 1e-9 relative; every vertex is in a cell (vtkValidPointMask 1); the
names are the Input's (an Input array named as a bubble array, "speed", as "input_speed", the
bubble's own "speed" kept); with the property off only the bubble arrays are left. (Vertices in no
cell: paraview.walls, mask 0 and the array 0.)"""
import os

import numpy as np
from paraview.simple import *

import test_data as td

LoadPlugin(td.plugin_path(), ns=globals())
work = os.getcwd()


def p_exact(x, y, z):
    return 2 * x + 3 * y - z


def g_exact(x, y, z):
    return (x - y, 2 * z, x + y + z)


def stretched(img):
    """The image as a vtkStructuredGrid whose x and y spacings grow geometrically (cells are
    axis-aligned boxes of different sizes, so trilinear weights are still exact for affine
    data), with the point arrays sampled again at the moved points."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkStructuredGrid
    nx, ny, nz = img.GetDimensions()
    lo, hi = img.GetBounds()[0::2], img.GetBounds()[1::2]
    warp = lambda u: u ** 1.4  # u in [0, 1]
    g = vtkStructuredGrid()
    g.SetDimensions(nx, ny, nz)
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                pts.InsertNextPoint(lo[0] + (hi[0] - lo[0]) * warp(i / (nx - 1)),
                                    lo[1] + (hi[1] - lo[1]) * warp(j / (ny - 1)),
                                    lo[2] + (hi[2] - lo[2]) * k / (nz - 1))
    g.SetPoints(pts)
    td.add_point_array(g, "velocity", td.rotation)
    g.GetPointData().SetActiveVectors("velocity")
    return g


img = td.image(td.rotation, (-2, -2, -1), (2, 2, 1), (21, 21, 11))
img.GetPointData().RemoveArray("speed_at_points")
grids = {"image": img, "structured": stretched(img)}
for name, grid in grids.items():
    td.add_point_array(grid, "p", p_exact)
    td.add_point_array(grid, "g", g_exact)
    td.add_point_array(grid, "speed", p_exact)  # the name of a bubble array
    path = td.write(grid, os.path.join(work, "affine_%s.%s" % (name, "vti" if name == "image"
                                                                 else "vts")))
    reader = (XMLImageDataReader if name == "image" else XMLStructuredGridReader)(FileName=[path])
    seeds = Line(Point1=[0.8, -0.4, -0.2], Point2=[1.2, 0.4, 0.2], Resolution=2)
    sb = StreamBubbles(Input=reader, Seeds=seeds, SeedSize=0.25, NumberOfSteps=20,
                       TimeStepSize=0.05)
    sb.Vectors = ["POINTS", "velocity"]
    algo = sb.GetClientSideObject()
    worst, vertices = 0.0, 0
    for t in (0.0, 0.5, 1.0):
        sb.UpdatePipeline(t)
        td.check(td.last_error(sb) == "", "%s: no error (got '%s')" % (name, td.last_error(sb)))
        out = algo.GetOutputDataObject(0)
        x = td.points_of(out).astype(float)
        vertices += len(x)
        names = {out.GetPointData().GetArrayName(a)
                 for a in range(out.GetPointData().GetNumberOfArrays())}
        td.check({"p", "g", "velocity", "input_speed", "speed", "vtkValidPointMask",
                  "bubble_id"} <= names,
                 "%s: the Input's arrays by their names, and the mask (%s)"
                 % (name, sorted(names)))
        td.check(out.GetPointData().GetArray("g").GetNumberOfComponents() == 3 and
                 out.GetPointData().GetArray("velocity").GetNumberOfComponents() == 3,
                 "%s: 3-component arrays keep their 3 components" % name)
        ids, speed = td.point_array(out, "bubble_id"), td.point_array(out, "speed")
        td.check(all(np.ptp(speed[ids == b]) == 0 for b in set(ids)),
                 "%s: 'speed' is still the bubble's, one value per bubble" % name)
        td.check(np.all(td.point_array(out, "vtkValidPointMask") == 1),
                 "%s, t = %g: every vertex is in a cell" % (name, t))
        expected = {"p": p_exact(x[:, 0], x[:, 1], x[:, 2]),
                    "input_speed": p_exact(x[:, 0], x[:, 1], x[:, 2]),
                    "g": np.stack(g_exact(x[:, 0], x[:, 1], x[:, 2]), axis=1),
                    "velocity": np.stack([-x[:, 1], x[:, 0], 0 * x[:, 2]], axis=1)}
        for array, want in expected.items():
            got = td.point_array(out, array).astype(float).reshape(want.shape)
            scale = np.maximum(np.abs(want), 1.0)  # relative, and absolute near zero
            worst = max(worst, float(np.max(np.abs(got - want) / scale)))
    td.check(vertices == 3 * 3 * 386 and worst < 1e-9,
             "%s: at all %d vertices of 3 bubbles at 3 times, p, g and the vectors equal the "
             "affine values to 1e-9 relative (worst %.2e)" % (name, vertices, worst))
    sb.InterpolateFlowArrays = 0
    sb.UpdatePipeline(1.0)
    out = algo.GetOutputDataObject(0)
    td.check(out.GetPointData().GetArray("p") is None and
             out.GetPointData().GetArray("vtkValidPointMask") is None and
             out.GetPointData().GetArray("relative_volume") is not None and td.runs(sb) == 1,
             "%s: Interpolate Flow Arrays off leaves the bubble arrays only, without a re-run"
             % name)
    Delete(sb)
print("PASSED")
