"""paraview.obstacle_hole: a uniform stream on an unstructured grid with a spherical hole, the
sphere given as the Obstacles input (as in the paper's Fig. 4-9 scenes): a bubble
wider than the sphere running head-on into it splits (paper section 3.1.2) and its children erode (3.1.1), the events the library reports;
every bubble stays out of the sphere."""
import os

import numpy as np
from paraview.simple import *

import test_data as td

LoadPlugin(td.plugin_path(), ns=globals())
work = os.getcwd()
# The grid's hole (cells with a point within 0.2 of the centre, at spacing 0.05) lies inside
# the obstacle sphere, as a mesh cut around a solid does: no point is in the hole but outside it.
radius, hole = 0.3, 0.2
img = td.image(lambda x, y, z: (1.0, 0.0, 0.0), (-2, -1, -1), (2, 1, 1), (81, 41, 41))
grid = td.with_spherical_hole(img, (0, 0, 0), hole)
td.check(0.9 * img.GetNumberOfCells() < grid.GetNumberOfCells() < img.GetNumberOfCells(),
         "the grid has a hole (%d of %d cells kept)" % (grid.GetNumberOfCells(),
                                                        img.GetNumberOfCells()))
path = td.write(grid, os.path.join(work, "hole.vtu"))

reader = XMLUnstructuredGridReader(FileName=[path])
sphere = Sphere(Radius=radius, ThetaResolution=48, PhiResolution=24)
seeds = PointSource(Center=[-1, 0, 0], NumberOfPoints=1, Radius=0)
sb = StreamBubbles(Input=reader, Seeds=seeds, Obstacles=sphere, SeedSize=0.8, NumberOfSteps=200,
                   TimeStepSize=0.01)
sb.Vectors = ["POINTS", "velocity"]
sb.UpdatePipeline(2.0)
algo = sb.GetClientSideObject()
td.check(td.last_error(sb) == "", "no error (got '%s')" % td.last_error(sb))
out = algo.GetOutputDataObject(0)
counts = [out.GetFieldData().GetArray("event_counts").GetValue(i) for i in range(6)]
erode, split = counts[0], counts[1]
td.check(split >= 1, "the bubble split at the sphere (%d split events)" % split)
td.check(erode >= 1, "bubbles eroded against the sphere (%d erode events)" % erode)
ids = td.point_array(out, "bubble_id")
parents = td.point_array(out, "parent_id")
td.check(len(set(ids)) >= 2 and min(parents) >= 0,
         "at t = 2 the live bubbles are children (%d bubbles, parents %s)"
         % (len(set(ids)), sorted(set(parents))))
p = td.points_of(out)
td.check(p[:, 0].min() > 0.5, "the children have passed the sphere (min x %.3f)" % p[:, 0].min())
# On the way, some bubble is shown eroded, and none enters the sphere (beyond the faceting of
# its 48 x 24 polygon mesh, under 1%).
eroded, closest = 0, np.inf
for t in np.arange(0.0, 2.0, 0.1):
    sb.UpdatePipeline(t)
    o = algo.GetOutputDataObject(0)
    if o.GetNumberOfPoints():
        eroded = max(eroded, td.point_array(o, "erosions").max())
        closest = min(closest, np.linalg.norm(td.points_of(o), axis=1).min())
td.check(eroded >= 1, "the erosions array shows eroded bubbles (max %d)" % eroded)
td.check(closest > 0.99 * radius, "no bubble vertex in the sphere at any step (closest %.4f, "
         "radius %.3f)" % (closest, radius))
td.check(td.runs(sb) == 1, "one run for %d time requests" % 21)
print("PASSED")
