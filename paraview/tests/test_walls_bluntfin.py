"""paraview.walls_bluntfin: the bundled NASA blunt fin (data/real, PLOT3D, read by ParaView's own
PLOT3D reader: a multiblock of one vtkStructuredGrid, Velocity computed by the reader) has the
fin (j-) and the plate (k-) as no-slip walls, found by the speed rule: 4,759 wall triangles, the
count of the library's own reader and grid (tests/io/walls_real_test.cpp). Six boxes ahead of
the fin's nose (that test's seeds) split there with walls, and every vertex of every bubble at
every 10th step is in a cell; without walls none splits and vertices enter the fin."""
import os
import sys

import numpy as np
from paraview.simple import *
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkHexahedron, vtkUnstructuredGrid

import test_data as td

LoadPlugin(td.plugin_path(), ns=globals())
data = sys.argv[1]
reader = PLOT3DReader(FileName=os.path.join(data, "bluntfinxyz.bin"),
                      QFileName=[os.path.join(data, "bluntfinq.bin")])
reader.Functions = [200]  # Velocity

# Boxes of half size (0.2, 0.128, 0.12) at x = -1.25, -0.75, y = 0.18 and z = 0.25, 0.55, 0.85.
g, points = vtkUnstructuredGrid(), vtkPoints()
points.SetDataTypeToDouble()
unit = ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1))
half = np.array([0.2, 0.128, 0.12])
for x in (-1.25, -0.75):
    for z in (0.25, 0.55, 0.85):
        hex_ = vtkHexahedron()
        for c, u in enumerate(unit):
            p = np.array([x, 0.18, z]) + half * (2 * np.array(u) - 1)
            hex_.GetPointIds().SetId(c, points.InsertNextPoint(*p))
        g.InsertNextCell(hex_.GetCellType(), hex_.GetPointIds())
g.SetPoints(points)
seeds = XMLUnstructuredGridReader(FileName=[td.write(g, os.path.join(os.getcwd(), "nose.vtu"))])

results = {}
for walls in (1, 0):
    sb = StreamBubbles(Input=reader, Seeds=seeds, NumberOfSteps=400, TimeStepSize=0.02,
                       SurfaceDepth=1, WallObstacles=walls)
    sb.Vectors = ["POINTS", "Velocity"]
    algo = sb.GetClientSideObject()
    invalid, vertices = 0, 0
    for k in range(0, 401, 10):
        sb.UpdatePipeline(k * 0.02)
        out = algo.GetOutputDataObject(0)
        if out.GetNumberOfPoints():
            mask = td.point_array(out, "vtkValidPointMask")
            invalid += int(np.count_nonzero(mask == 0))
            vertices += len(mask)
    td.check(td.last_error(sb) == "", "walls %d: no error (got '%s')" % (walls, td.last_error(sb)))
    sb.UpdatePropertyInformation()
    triangles = sb.GetProperty("NumberOfWallTriangles").GetData()
    counts = [out.GetFieldData().GetArray("event_counts").GetValue(i) for i in range(6)]
    results[walls] = (triangles, counts, invalid, vertices)
    print("walls %d: %d wall triangles, events %s, %d of %d vertices in no cell"
          % (walls, triangles, counts, invalid, vertices))
    Delete(sb)

triangles, counts, invalid, vertices = results[1]
td.check(triangles == 4759, "the fin and the plate: 4,759 wall triangles, as the library's own "
         "grid has (got %d)" % triangles)
td.check(counts[1] >= 1, "with walls the bubbles split at the nose (%d splits)" % counts[1])
td.check(invalid == 0 and vertices > 5000,
         "with walls every vertex is in a cell (%d of %d in none)" % (invalid, vertices))
triangles, counts, invalid, vertices = results[0]
td.check(triangles == 0 and counts[1] == 0 and invalid > 0 and counts[4] == 0,
         "without walls no bubble splits and %d vertices are in no cell (behind the fin or the "
         "plate: the grid's other sides are open and no bubble left through them, %d leave "
         "events)"
         % (invalid, counts[4]))
print("PASSED")
