"""paraview.load_and_time: the plugin loads in pvbatch; the filter runs on image data, on
tetrahedra, hexahedra, a rectilinear and a structured grid and a multiblock of the image, advertises its steps as TIME_STEPS, caches the run (a time request or a surface
property does not re-simulate, a simulation property does) and every step is a different state."""
import os
import sys

import numpy as np
from paraview.simple import *

import test_data as td

LoadPlugin(td.plugin_path(), ns=globals())
td.check("StreamBubbles" in globals(), "LoadPlugin defines StreamBubbles")

work = os.getcwd()
img = td.image(td.rotation, (-2, -2, -1), (2, 2, 1), (21, 21, 11))
td.write(img, os.path.join(work, "rotation.vti"))
td.write(td.tetrahedra(img), os.path.join(work, "rotation_tets.vtu"))
td.write(td.hexahedra(img), os.path.join(work, "rotation_hexes.vtu"))
td.write(td.rectilinear(img), os.path.join(work, "rotation.vtr"))
td.write(td.structured(img), os.path.join(work, "rotation.vts"))
image_reader = XMLImageDataReader(FileName=[os.path.join(work, "rotation.vti")])
inputs = [
    ("image", image_reader),
    ("tetrahedra", XMLUnstructuredGridReader(FileName=[os.path.join(work, "rotation_tets.vtu")])),
    ("hexahedra", XMLUnstructuredGridReader(FileName=[os.path.join(work, "rotation_hexes.vtu")])),
    ("rectilinear", XMLRectilinearGridReader(FileName=[os.path.join(work, "rotation.vtr")])),
    ("structured", XMLStructuredGridReader(FileName=[os.path.join(work, "rotation.vts")])),
    ("multiblock", GroupDatasets(Input=[image_reader])),
]
for name, reader in inputs:
    seeds = PointSource(Center=[1, 0, 0], NumberOfPoints=1, Radius=0)
    sb = StreamBubbles(Input=reader, Seeds=seeds)
    sb.Vectors = ["POINTS", "velocity"]
    sb.SeedSize = 0.2
    sb.NumberOfSteps = 20
    sb.TimeStepSize = 0.05
    sb.UpdatePipelineInformation()
    times = list(sb.TimestepValues)
    td.check(len(times) == 21 and abs(times[-1] - 1.0) < 1e-12,
             "%s: 21 TIME_STEPS from 0 to 20 dt (got %d, last %g)" % (name, len(times), times[-1]))
    algo = sb.GetClientSideObject()
    sb.UpdatePipeline(0.0)
    out0 = algo.GetOutputDataObject(0)
    td.check(td.last_error(sb) == "", "%s: no error (got '%s')" % (name, td.last_error(sb)))
    td.check(out0.GetNumberOfPoints() == 386 and out0.GetNumberOfCells() == 768,
             "%s: one depth-2 bubble, 386 vertices and 768 triangles (got %d, %d)"
             % (name, out0.GetNumberOfPoints(), out0.GetNumberOfCells()))
    for array in ("bubble_id", "volume", "relative_volume", "speed", "velocity",
                  "speed_at_points"):
        td.check(out0.GetPointData().GetArray(array) is not None, "%s: array %s" % (name, array))
    start = td.points_of(out0).copy()
    centroids, stamped = [], []
    for t in times:
        sb.UpdatePipeline(t)
        out = algo.GetOutputDataObject(0)
        stamped.append(out.GetInformation().Get(out.DATA_TIME_STEP()))
        centroids.append(td.points_of(out).mean(axis=0))
    td.check(np.allclose(stamped, times, rtol=0, atol=1e-12),
             "%s: each output carries its DATA_TIME_STEP" % name)
    td.check(td.runs(sb) == 1,
             "%s: 21 time requests ran the simulation once (runs: %d)" % (name, td.runs(sb)))
    # A rigid rotation by omega t = 1 radian about z moves the centroid from (1, 0, 0) along the
    # unit circle; the faired surface's centroid is the cell's centre only to its symmetry.
    c = centroids[-1]
    angle = np.arctan2(c[1], c[0])
    td.check(abs(angle - 1.0) < 1e-3 and abs(np.hypot(c[0], c[1]) - 1.0) < 1e-3,
             "%s: after t = 1 the bubble has turned by 1 rad about z (angle %.6f, radius %.6f)"
             % (name, angle, np.hypot(c[0], c[1])))
    steps_apart = [np.linalg.norm(centroids[k + 1] - centroids[k]) for k in range(20)]
    td.check(min(steps_apart) > 0.04, "%s: every step is a new state (min move %.4f, expected "
             "0.05)" % (name, min(steps_apart)))
    # Volume of a rigid rotation is conserved.
    vol = td.point_array(out, "relative_volume")
    td.check(abs(vol[0] - 1) < 1e-6, "%s: rotation keeps V/V0 = 1 (got %.9f)" % (name, vol[0]))
    speed = td.point_array(out, "speed_at_points")
    r = np.hypot(td.points_of(out)[:, 0], td.points_of(out)[:, 1])
    td.check(np.max(np.abs(speed - r)) < 0.05,
             "%s: the Input's point array interpolated at the vertices (|v| = r, max error %.4f)"
             % (name, np.max(np.abs(speed - r))))
    traces = algo.GetOutputDataObject(1)
    td.check(traces.GetNumberOfLines() == 8 and traces.GetNumberOfPoints() == 8 * 21,
             "%s: output 1 has the 8 corner streamlines of 21 points (%d lines, %d points)"
             % (name, traces.GetNumberOfLines(), traces.GetNumberOfPoints()))
    sb.SurfaceDepth = 1
    sb.UpdatePipeline(times[-1])
    td.check(td.runs(sb) == 1 and algo.GetOutputDataObject(0).GetNumberOfPoints() == 98,
             "%s: a new surface depth rebuilds surfaces only (runs %d, %d vertices)"
             % (name, td.runs(sb), algo.GetOutputDataObject(0).GetNumberOfPoints()))
    sb.NumberOfSteps = 10
    sb.UpdatePipeline(0.5)
    td.check(td.runs(sb) == 2, "%s: a new step count re-runs (runs %d)"
             % (name, td.runs(sb)))
    Delete(sb)

# Seed cells: a hexahedron, a voxel (an image's cell) and a point with Seed Size, all the same
# cube, seed the same bubble, bit for bit.
cube = td.image(td.rotation, (0.9, -0.1, -0.1), (1.1, 0.1, 0.1), (2, 2, 2))
td.write(td.hexahedra(cube), os.path.join(work, "seed_hex.vtu"))
td.write(cube, os.path.join(work, "seed_voxel.vti"))
results = {}
for name, seeds in (("point", PointSource(Center=[1, 0, 0], NumberOfPoints=1, Radius=0)),
                    ("hexahedron", XMLUnstructuredGridReader(
                        FileName=[os.path.join(work, "seed_hex.vtu")])),
                    ("voxel", XMLImageDataReader(FileName=[os.path.join(work, "seed_voxel.vti")]))):
    sb = StreamBubbles(Input=image_reader, Seeds=seeds, SeedSize=0.2, NumberOfSteps=10,
                       TimeStepSize=0.05)
    sb.Vectors = ["POINTS", "velocity"]
    sb.UpdatePipeline(0.5)
    results[name] = td.points_of(sb.GetClientSideObject().GetOutputDataObject(0)).copy()
    Delete(sb)
td.check(results["point"].shape == (386, 3) and
         np.array_equal(results["point"], results["hexahedron"]) and
         np.array_equal(results["point"], results["voxel"]),
         "a hexahedron, a voxel and a point seed of the same cube give the same bubble, bitwise")
print("PASSED")
