"""paraview.matches_cli: the filter on tetrahedra (vtkDataSetTriangleFilter of an image with an
analytic field sampled at its points) gives the bubbles `bubbles run` gives with the analytic
field itself, within interpolation error: to float rounding for a linear field (rotation, which
tetrahedra interpolate exactly), and within a bound of the grid's interpolation error for a
nonlinear one (ABC flow); and with the same point arrays, of the same VTK types, as the CLI's
.vtp read by VTK's reader. Arguments: the bubbles CLI."""
import json
import math
import os
import subprocess
import sys

import numpy as np
from paraview.simple import *

import test_data as td

cli = sys.argv[1]
LoadPlugin(td.plugin_path(), ns=globals())
work = os.getcwd()


def abc(x, y, z, A=math.sqrt(3), B=math.sqrt(2), C=1.0):
    return (A * math.sin(z) + C * math.cos(y), B * math.sin(x) + A * math.cos(z),
            C * math.sin(y) + B * math.cos(x))


def compare_arrays(name, output, vtp_path, tolerance, flow):
    """One path: the filter's bubble arrays are those of the CLI's .vtp as VTK's own reader
    reads it (names, VTK types, components, the active normals), the ids, parents and erosions
    equal, the real values within the interpolation error (volumes, speeds and normals follow
    the positions)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(vtp_path)
    reader.Update()
    cli_data = reader.GetOutput().GetPointData()
    ours = output.GetPointData()
    cli_names = [cli_data.GetArrayName(k) for k in range(cli_data.GetNumberOfArrays())]
    # The filter's extra arrays are the Input's, interpolated (Interpolate Flow Arrays, on by
    # default), and their validity mask; every other array is one of the CLI's.
    pd = flow.GetPointData()
    extra = {"vtkValidPointMask"} | {pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays())}
    our_names = [ours.GetArrayName(k) for k in range(ours.GetNumberOfArrays())]
    td.check(sorted(n for n in our_names if n not in extra) == sorted(cli_names),
             "%s: the filter's bubble arrays %s are the .vtp's %s"
             % (name, [n for n in our_names if n not in extra], cli_names))
    td.check(len(cli_names) == 8 and "parent_id" in cli_names and "erosions" in cli_names,
             "%s: the .vtp has the 8 bubble arrays, parent_id and erosions among them" % name)
    for n in cli_names:
        a, b = ours.GetArray(n), cli_data.GetArray(n)
        td.check(a.GetDataType() == b.GetDataType() and
                 a.GetNumberOfComponents() == b.GetNumberOfComponents(),
                 "%s: %s is %s x%d in both (the filter's %s x%d)"
                 % (name, n, b.GetDataTypeAsString(), b.GetNumberOfComponents(),
                    a.GetDataTypeAsString(), a.GetNumberOfComponents()))
        x, y = vtk_to_numpy(a), vtk_to_numpy(b)
        if n in ("bubble_id", "parent_id", "erosions"):
            td.check(np.array_equal(x, y), "%s: %s equal (%s)" % (name, n, np.unique(y)))
        else:
            scale = max(1e-12, float(np.max(np.abs(y))))
            err = float(np.max(np.abs(x - y))) / scale
            # Float32 normals: 1e-5 at least.
            limit = max(tolerance, 1e-5)
            td.check(err < limit, "%s: %s within %.0e relative of the .vtp's (%.1e)"
                     % (name, n, limit, err))
    normals = ours.GetNormals()
    td.check(normals is not None and normals.GetName() == "Normals",
             "%s: the filter's active normals are Normals, as in the .vtp" % name)


cases = [  # name, analytic field, its sampler, grid, seed centre, seed size, dt, steps, tolerance
    ("rotation", td.rotation, ((-2, -2, -1), (2, 2, 1), (21, 21, 11)), (1, 0, 0), 0.2, 0.05, 20,
     1e-6),
    # ABC: second derivatives up to A + C ~ 2.7; linear interpolation errs by up to about
    # h^2 / 8 * 2.7 ~ 1.4e-3 in velocity at h = 0.065, integrated over t = 0.25: well under 5e-3.
    # (|v| is about 2.5: in t = 0.25 the bubble stays inside the grid.)
    ("abc", abc, ((0, 0, 0), (2, 2, 2), (32, 32, 32)), (1, 1, 1), 0.3, 0.025, 10, 5e-3),
]
for name, field, (lo, hi, n), centre, size, dt, steps, tolerance in cases:
    tets = td.tetrahedra(td.image(field, lo, hi, n))
    path = td.write(tets, os.path.join(work, name + ".vtu"))
    scene = {
        "field": {"type": "analytic", "name": name},
        "seeds": [{"type": "box", "name": "s", "centre": list(centre), "size": size}],
        "integration": {"method": "rk4", "dt": dt, "steps": steps},
        "output": {"formats": ["vtp"], "every": steps},
    }
    scene_path = os.path.join(work, name + ".json")
    with open(scene_path, "w") as f:
        json.dump(scene, f)
    out_dir = os.path.join(work, name + "_cli")
    subprocess.run([cli, "run", scene_path, "--out", out_dir], check=True,
                   stdout=subprocess.DEVNULL)
    vtp_path = os.path.join(out_dir, "bubbles_%05d.vtp" % steps)
    expected = td.vtp_points(vtp_path)

    reader = XMLUnstructuredGridReader(FileName=[path])
    seeds = PointSource(Center=list(centre), NumberOfPoints=1, Radius=0)
    sb = StreamBubbles(Input=reader, Seeds=seeds, SeedSize=size, TimeStepSize=dt,
                       NumberOfSteps=steps)
    sb.Vectors = ["POINTS", "velocity"]
    sb.UpdatePipeline(steps * dt)
    got = td.points_of(sb.GetClientSideObject().GetOutputDataObject(0))
    td.check(td.last_error(sb) == "", "%s: no error ('%s')" % (name, td.last_error(sb)))
    td.check(got.shape == expected.shape, "%s: same vertex count as bubbles run (%s vs %s)"
             % (name, got.shape, expected.shape))
    moved = np.linalg.norm(got.mean(axis=0) - np.array(centre))
    err = np.max(np.linalg.norm(got - expected, axis=1))
    td.check(err < tolerance and moved > 0.3,
             "%s on %d tetrahedra: bubble moved %.3f, max vertex distance to bubbles run %.2e "
             "(< %.0e)" % (name, tets.GetNumberOfCells(), moved, err, tolerance))
    compare_arrays(name, sb.GetClientSideObject().GetOutputDataObject(0), vtp_path, tolerance,
                   tets)
    Delete(sb)
print("PASSED")
