"""paraview.matches_cli: the filter on tetrahedra (vtkDataSetTriangleFilter of an image with an
analytic field sampled at its points) gives the bubbles `bubbles run` gives with the analytic
field itself, within interpolation error: to float rounding for a linear field (rotation, which
tetrahedra interpolate exactly), and within a bound of the grid's interpolation error for a
nonlinear one (ABC flow). Arguments: the bubbles CLI."""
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
    expected = td.vtp_points(os.path.join(out_dir, "bubbles_%05d.vtp" % steps))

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
    Delete(sb)
print("PASSED")
