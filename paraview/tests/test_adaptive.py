"""paraview.adaptive: the filter with Adaptive Subdivision on (docs/adaptive-subdivision.md).
A thin, sheared hexahedral seed cell in the rotation field (sampled on an image, which
interpolates the linear field exactly up to rounding): each bubble's output has its own
triangles, more than the uniform 768 and within the budget, closed and conforming (every directed
edge once, its reverse once); the surface properties do not re-run the simulation; the same scene
through `bubbles run` with surface.adaptive gives the same triangles and points at step 0, corners
within rounding after 20 steps, and each bubble is bitwise `bubbles surface --adaptive` of its
own corners; a bad adaptive value is an error naming it, and a
fixed one works again; at depth 0 the bubble is the control mesh. Arguments: the bubbles CLI."""
import json
import os
import subprocess
import sys
from collections import Counter

import numpy as np
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkHexahedron, vtkUnstructuredGrid
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

import test_data as td

cli = sys.argv[1]
LoadPlugin(td.plugin_path(), ns=globals())
work = os.getcwd()
UNIFORM = 768  # triangles of a depth-2 bubble

# A thin (0.3 x 0.3 x 0.04), sheared, slightly warped cell at x = 1: its rims bend, so adaptive
# subdivision refines it; no symmetry, so no ties among the neighbour angles.
unit = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
corners = [(0.9 + 0.3 * x + 0.08 * z + 0.01 * y * z, -0.15 + 0.3 * y + 0.03 * x * z,
            -0.02 + 0.04 * z + 0.006 * x * y) for x, y, z in unit]

grid = vtkUnstructuredGrid()
points = vtkPoints()
points.SetDataTypeToDouble()
for p in corners:
    points.InsertNextPoint(*p)
grid.SetPoints(points)
hexahedron = vtkHexahedron()
for c in range(8):
    hexahedron.GetPointIds().SetId(c, c)
grid.InsertNextCell(hexahedron.GetCellType(), hexahedron.GetPointIds())
seed_path = td.write(grid, os.path.join(work, "thin_seed.vtu"))
flow_path = td.write(td.image(td.rotation, (-2, -2, -1), (2, 2, 1), (21, 21, 11)),
                     os.path.join(work, "rotation.vti"))

dt, steps = 0.05, 20


def meshes(poly):
    """Points and, per bubble id (in order of first appearance), its triangles."""
    p = vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float64)
    cells = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    ids = vtk_to_numpy(poly.GetPointData().GetArray("bubble_id"))
    owner = ids[cells[:, 0]]
    out = {}
    for b in dict.fromkeys(owner.tolist()):
        out[b] = cells[owner == b]
    return p, out


def conforming(tris):
    edges = Counter(map(tuple, np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])))
    return max(edges.values()) == 1 and all((b, a) in edges for a, b in edges)


flow = XMLImageDataReader(FileName=[flow_path])
seeds = XMLUnstructuredGridReader(FileName=[seed_path])
sb = StreamBubbles(Input=flow, Seeds=seeds, TimeStepSize=dt, NumberOfSteps=steps)
sb.Vectors = ["POINTS", "velocity"]
td.check(sb.AdaptiveSubdivision == 1 and sb.AdaptiveMaxTriangles == 0 and
         sb.AdaptiveThreshold == 20 and sb.AdaptiveRounds == 3 and
         sb.AdaptiveRadialIterations == 400, "adaptive properties default to the library's")


def output(time):
    sb.UpdatePipeline(time)
    td.check(td.last_error(sb) == "", "no error ('%s')" % td.last_error(sb))
    poly = sb.GetClientSideObject().GetOutputDataObject(0).NewInstance()
    poly.ShallowCopy(sb.GetClientSideObject().GetOutputDataObject(0))
    return poly


sb.AdaptiveSubdivision = 0
uniform_points, uniform = meshes(output(0.0))
td.check(list(map(len, uniform.values())) == [UNIFORM], "uniform: one bubble of 768 triangles")

sb.AdaptiveSubdivision = 1  # the default again
runs = {}
for step in (0, steps):
    poly = output(step * dt)
    p, bubbles_ = meshes(poly)
    counts = [len(t) for t in bubbles_.values()]
    td.check(len(counts) == 1 and UNIFORM < counts[0] <= 2 * UNIFORM,
             "adaptive at step %d: %s triangles per bubble (uniform %d, budget %d)"
             % (step, counts, UNIFORM, 2 * UNIFORM))
    tris = next(iter(bubbles_.values()))
    td.check(conforming(tris) and len(np.unique(tris)) == len(p),
             "adaptive at step %d: closed and conforming, every one of %d points used"
             % (step, len(p)))
    td.check(all(poly.GetPointData().GetArray(n).GetNumberOfTuples() == len(p)
                 for n in ("bubble_id", "relative_volume", "speed")),
             "adaptive at step %d: the bubble arrays have a tuple per point" % step)
    runs[step] = (p, tris)
td.check(td.runs(sb) == 1,
         "turning Adaptive Subdivision on did not re-run the simulation")

# The same scene through the CLI, with the corner streamlines.
scene = {
    "field": {"type": "analytic", "name": "rotation"},
    "seeds": [{"type": "cell", "name": "thin", "corners": [list(c) for c in corners]}],
    "integration": {"method": "rk4", "dt": dt, "steps": steps},
    "surface": {"depth": 2, "adaptive": True},
    "output": {"formats": ["vtp"], "every": steps, "traces": {"streamlines": True}},
}
scene_path = os.path.join(work, "adaptive.json")
with open(scene_path, "w") as f:
    json.dump(scene, f)
out_dir = os.path.join(work, "adaptive_cli")
subprocess.run([cli, "run", scene_path, "--out", out_dir], check=True, stdout=subprocess.DEVNULL)


def read_vtp(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def line_ends(poly):
    """The last point of each polyline, in order: the 8 corners at the last step."""
    p = vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float64)
    lines = poly.GetLines()
    offsets = vtk_to_numpy(lines.GetOffsetsArray())
    connectivity = vtk_to_numpy(lines.GetConnectivityArray())
    return np.array([p[connectivity[offsets[i + 1] - 1]] for i in range(len(offsets) - 1)]), \
        np.array([p[connectivity[offsets[i]]] for i in range(len(offsets) - 1)])


def library_surface(cell, name):
    """`bubbles surface --adaptive` of the cell (written as OFF: 17 significant digits, exact)."""
    path = os.path.join(work, name + ".off")
    subprocess.run([cli, "surface", "--cell", " ".join(repr(float(x)) for x in np.ravel(cell)),
                    "--adaptive", "--out", path], check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        f.readline()
        nv, nt, _ = map(int, f.readline().split())
        rows = [f.readline().split() for _ in range(nv + nt)]
    return (np.array([[float(x) for x in r[:3]] for r in rows[:nv]]),
            np.array([[int(x) for x in r[1:4]] for r in rows[nv:]]))


# Step 0: the same seed cell, so bitwise the same adaptive surface.
cli_points, cli_bubbles = meshes(read_vtp(os.path.join(out_dir, "bubbles_%05d.vtp" % 0)))
p, tris = runs[0]
td.check(np.array_equal(next(iter(cli_bubbles.values())), tris) and
         np.array_equal(cli_points, p),
         "step 0: the same %d triangles and points, bitwise, as bubbles run with surface.adaptive"
         % len(tris))

# Step 20: the corners agree to interpolation rounding (the image interpolates the linear field
# exactly up to rounding), but the surface is not continuous in the corners' last bits (the
# radial smoothing and the refinement's choice of edges follow them; docs/paraview.md), so each
# bubble is checked against the library's adaptive surface of its own corners: bitwise, for the
# filter and for the CLI.
sb.Streamlines = 1
sb.UpdatePipeline(steps * dt)
traces = sb.GetClientSideObject().GetOutputDataObject(1)
filter_corners, filter_starts = line_ends(traces)
td.check(filter_corners.shape == (8, 3) and np.array_equal(filter_starts, np.array(corners)),
         "the filter's 8 streamlines start at the seed's corners, in corner order")
cli_lines = [f for f in os.listdir(out_dir) if f.startswith("streamlines")]
cli_corners, cli_starts = line_ends(read_vtp(os.path.join(out_dir, sorted(cli_lines)[0])))
td.check(np.array_equal(cli_starts, np.array(corners)), "the CLI's streamlines start there too")
# One path: the filter's traces are the CLI's streamline pieces (io::traces_poly_data) with the
# bubble's id and the trace kind added, with the types VTK's reader gives the CLI's file.
cli_trace = read_vtp(os.path.join(out_dir, sorted(cli_lines)[0]))
ours, theirs = traces.GetPointData(), cli_trace.GetPointData()
our_names = {ours.GetArrayName(k) for k in range(ours.GetNumberOfArrays())}
their_names = {theirs.GetArrayName(k) for k in range(theirs.GetNumberOfArrays())}
td.check(our_names == their_names | {"bubble_id", "trace"} and "corner" in their_names,
         "the filter's trace arrays %s are the CLI file's %s, bubble_id and trace"
         % (sorted(our_names), sorted(their_names)))
td.check(traces.GetNumberOfPoints() == cli_trace.GetNumberOfPoints(),
         "the filter's streamlines have the CLI's %d points" % cli_trace.GetNumberOfPoints())
for n in sorted(their_names):
    a, b = ours.GetArray(n), theirs.GetArray(n)
    x, y = vtk_to_numpy(a), vtk_to_numpy(b)
    same_type = a.GetDataType() == b.GetDataType()
    if n in ("corner", "time"):
        agree, how = np.array_equal(x, y), "equal"
    else:
        agree = np.max(np.abs(x - y)) <= 1e-6 * max(1.0, np.max(np.abs(y)))
        how = "within 1e-6"
    td.check(same_type and agree, "trace array %s: %s in both, %s" % (n, b.GetDataTypeAsString(), how))
td.check(np.all(vtk_to_numpy(ours.GetArray("trace")) == 0) and
         np.all(vtk_to_numpy(ours.GetArray("bubble_id")) == 0),
         "the streamlines are trace 0 of bubble 0")
err = np.max(np.linalg.norm(filter_corners - cli_corners, axis=1))
moved = np.linalg.norm(filter_corners.mean(axis=0) - np.mean(corners, axis=0))
td.check(err < 1e-6 and moved > 0.5,
         "step %d: corners moved %.3f, max distance to bubbles run's %.2e" % (steps, moved, err))
p, tris = runs[steps]
lib_points, lib_tris = library_surface(filter_corners, "filter_step20")
td.check(np.array_equal(lib_tris, tris) and np.array_equal(lib_points, p),
         "step %d: the filter's bubble is bitwise `bubbles surface --adaptive` of its corners "
         "(%d triangles)" % (steps, len(tris)))
cli_points, cli_bubbles = meshes(read_vtp(os.path.join(out_dir, "bubbles_%05d.vtp" % steps)))
cli_tris = next(iter(cli_bubbles.values()))
lib_points, lib_tris = library_surface(cli_corners, "cli_step20")
td.check(np.array_equal(lib_tris, cli_tris) and np.array_equal(lib_points, cli_points),
         "step %d: bubbles run's bubble is bitwise `bubbles surface --adaptive` of its corners "
         "(%d triangles)" % (steps, len(cli_tris)))
td.check(UNIFORM < len(cli_tris) <= 2 * UNIFORM,
         "step %d: bubbles run's bubble has %d triangles (the filter's %d); its first %d points "
         "are within %.1e of the filter's" % (steps, len(cli_tris), len(tris), 386,
                                              np.max(np.linalg.norm(p[:386] - cli_points[:386],
                                                                    axis=1))))

# A bad value is the library's error, named; a good one works again.
sb.AdaptiveRounds = 0
sb.UpdatePipeline(0.0)
td.check("rounds 0" in td.last_error(sb), "AdaptiveRounds 0: '%s'" % td.last_error(sb))
sb.AdaptiveRounds = 3
sb.AdaptiveMaxTriangles = 900
p, bubbles_ = meshes(output(0.0))
counts = [len(t) for t in bubbles_.values()]
td.check(UNIFORM < counts[0] <= 900, "Adaptive Max Triangles 900: %s triangles" % counts)
# At depth 0 the surface is the control mesh, which adaptive subdivision does not refine.
sb.SurfaceDepth = 0
p, bubbles_ = meshes(output(0.0))
td.check([len(t) for t in bubbles_.values()] == [48], "depth 0: the 48-triangle control mesh")
print("PASSED")
