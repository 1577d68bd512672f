"""paraview.parallel_equal: the bubbles (and traces) written by the -np 1 and -np 2 runs are the
same, bitwise (also the run that reaches Max Bubbles, and the one split at an O-grid's walls): the same ids, and for every id the same vertices with the same arrays, whatever
order the ranks' pieces were gathered in. Arguments: the two bubble files."""
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

import test_data as td


def read(path):
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    d = r.GetOutput()
    arrays = {d.GetPointData().GetArrayName(i): vtk_to_numpy(d.GetPointData().GetArray(i))
              for i in range(d.GetPointData().GetNumberOfArrays())}
    arrays["points"] = vtk_to_numpy(d.GetPoints().GetData())
    # Group by bubble, keeping each bubble's own vertex order (a stable sort).
    order = np.argsort(arrays["bubble_id"], kind="stable")
    return {k: v[order] for k, v in arrays.items()}, d


for suffix in ("", "_traces", "_capped", "_walls"):
    a, da = read(sys.argv[1].replace(".vtp", suffix + ".vtp"))
    b, db = read(sys.argv[2].replace(".vtp", suffix + ".vtp"))
    td.check(sorted(a) == sorted(b), "%s: same arrays %s" % (suffix or "bubbles", sorted(a)))
    td.check(da.GetNumberOfPoints() == db.GetNumberOfPoints() and da.GetNumberOfPoints() > 0,
             "%s: same vertex count (%d, %d)" % (suffix or "bubbles", da.GetNumberOfPoints(),
                                                 db.GetNumberOfPoints()))
    for k in sorted(a):
        td.check(np.array_equal(a[k], b[k]), "%s: '%s' bitwise equal" % (suffix or "bubbles", k))
print("PASSED")
