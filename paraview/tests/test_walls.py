"""paraview.walls: the walls of structured Input data (docs/paraview.md, "Walls"). On an O-grid
vtkStructuredGrid around a cylindrical post whose ring of points is at rest (no-slip), the post's
faces are walls by the speed rule (WallOptions, built by the library as in `bubbles run`); a bubble
straddling the stagnation line splits at the post instead of crossing it, and no vertex of any
bubble is inside the post at any step. With Wall Obstacles off, the same bubble does not split
and its surface crosses the post, where the vertices are in no cell (vtkValidPointMask = 0). Wall
Sides makes the same wall from the side alone."""
import math
import os

import numpy as np
from paraview.simple import *
from vtkmodules.vtkCommonDataModel import vtkImageData

import test_data as td

LoadPlugin(td.plugin_path(), ns=globals())
work = os.getcwd()
radius, around = 0.5, 97
grid = td.post_o_grid(radius=radius, around=around)
td.add_point_array(grid, "pressure", lambda x, y, z: 2 * x + 3 * y - z)
reader = XMLStructuredGridReader(FileName=[td.write(grid, os.path.join(work, "post.vts"))])
# The wall is the polygon of the grid's chords at the ring: a vertex outside it is at least the
# chords' inner radius from the axis.
inner = radius * math.cos(math.pi / (around - 1))
steps, dt = 200, 0.02


def run(walls, **extra):
    seeds = PointSource(Center=[-1.3, 0, 0.5], NumberOfPoints=1, Radius=0)
    sb = StreamBubbles(Input=reader, Seeds=seeds, SeedSize=0.6, NumberOfSteps=steps,
                       TimeStepSize=dt, SurfaceDepth=1, WallObstacles=walls, **extra)
    sb.Vectors = ["POINTS", "velocity"]
    sb.UpdatePipeline(0.0)
    td.check(td.last_error(sb) == "", "walls %d: no error (got '%s')" % (walls, td.last_error(sb)))
    return sb


def wall_triangles(sb):
    sb.UpdatePropertyInformation()
    return sb.GetProperty("NumberOfWallTriangles").GetData()


def sweep(sb):
    """Over every other step: the closest vertex to the axis, the vertices there in no cell, the
    bubbles at the end, and the event counts."""
    algo = sb.GetClientSideObject()
    closest, invalid, invalid_ok, worst = np.inf, 0, True, 0.0
    for k in range(0, steps + 1, 2):
        sb.UpdatePipeline(k * dt)
        out = algo.GetOutputDataObject(0)
        if out.GetNumberOfPoints() == 0:
            continue
        p = td.points_of(out)
        r = np.hypot(p[:, 0], p[:, 1])
        closest = min(closest, r.min())
        mask = td.point_array(out, "vtkValidPointMask")
        pressure = td.point_array(out, "pressure")
        in_post = r < inner - 1e-9
        invalid += int(np.count_nonzero(mask == 0))
        # In the post (no cell): mask 0 and the array 0, as vtkProbeFilter gives; in the fluid
        # (the grid's cells reach the chords, beyond r = inner): mask 1.
        invalid_ok = invalid_ok and np.all(mask[in_post] == 0) and np.all(pressure[in_post] == 0)
        invalid_ok = invalid_ok and np.all(mask[r > radius + 1e-9] == 1)
        # In a cell, the affine pressure is exact on these curved hexahedra too.
        want = 2 * p[:, 0] + 3 * p[:, 1] - p[:, 2]
        err = np.abs(pressure - want)[mask == 1] / np.maximum(np.abs(want[mask == 1]), 1.0)
        worst = max(worst, float(err.max(initial=0.0)))
    counts = [algo.GetOutputDataObject(0).GetFieldData().GetArray("event_counts").GetValue(i)
              for i in range(6)]
    td.check(worst < 1e-9, "walls %d: the affine pressure at the vertices in a cell to 1e-9 "
             "relative (worst %.2e)" % (sb.WallObstacles, worst))
    return closest, invalid, invalid_ok, counts


on = run(1)
td.check(wall_triangles(on) == 2 * (around - 1) * 2,
         "the post's ring is a wall by the speed rule: 2 triangles x 96 faces around x 2 along "
         "the axis (got %d)" % wall_triangles(on))
closest, invalid, _, counts = sweep(on)
td.check(counts[1] >= 1, "with walls the bubble splits at the post (%d split events, %d erode)"
         % (counts[1], counts[0]))
td.check(closest >= inner - 1e-9, "with walls no vertex is inside the post at any step "
         "(closest %.6f to the axis, the wall's inner radius %.6f)" % (closest, inner))
td.check(invalid == 0, "with walls every vertex is in a cell (%d in none)" % invalid)
td.check(td.runs(on) == 1, "one run for %d time requests" % (steps // 2 + 1))

off = run(0)
td.check(wall_triangles(off) == 0, "Wall Obstacles off: no wall (%d)" % wall_triangles(off))
closest_off, invalid_off, invalid_ok, counts_off = sweep(off)
td.check(counts_off[1] == 0, "without walls the bubble does not split (%d)" % counts_off[1])
td.check(closest_off < inner - 0.05, "without walls the surface crosses the post (closest %.4f "
         "to the axis, radius %.3f)" % (closest_off, radius))
td.check(invalid_off > 0 and invalid_ok,
         "the vertices in the post are in no cell: vtkValidPointMask 0 and pressure 0 there, "
         "1 in the fluid (%d vertices)" % invalid_off)

# The rules separately: the speed rule off finds no wall; the side i- alone is the same wall.
for fraction, sides, expected in ((0.0, [0] * 6, 0), (0.0, [1, 0, 0, 0, 0, 0], 384),
                                  (1e-3, [0, 0, 0, 0, 1, 0], 384 + 2 * 24 * 96)):
    seeds = PointSource(Center=[-1.3, 0, 0.5], NumberOfPoints=1, Radius=0)
    sb = StreamBubbles(Input=reader, Seeds=seeds, SeedSize=0.6, NumberOfSteps=1, TimeStepSize=dt,
                       WallSpeedFraction=fraction, WallSides=sides)
    sb.Vectors = ["POINTS", "velocity"]
    sb.UpdatePipeline(0.0)
    td.check(td.last_error(sb) == "" and wall_triangles(sb) == expected,
             "Wall Speed Fraction %g, Wall Sides %s: %d wall triangles (got %d)"
             % (fraction, sides, expected, wall_triangles(sb)))
    Delete(sb)

# A plate on the boundary of an image, a rectilinear grid, a turned image and a multiblock of the image's two
# halves (sub-extents, so each block's origin is offset by its extent; a flow::MultiBlockField,
# the halves' walls welded along x = 0): uniform
# flow (1, 0, -1) into the k- side, made a wall by Wall Sides. Corners that cross it are beyond
# the data's bounds, where the grid field (not the bounds) says they are in the wall: they erode
# and no vertex goes below the plate; without walls the bubble leaves through it.
img = td.image(lambda x, y, z: (1.0, 0.0, -1.0), (-1, -1, 0), (1, 1, 1), (21, 21, 11))
image_reader = XMLImageDataReader(FileName=[td.write(img, os.path.join(work, "plate.vti"))])
rect_reader = XMLRectilinearGridReader(
    FileName=[td.write(td.rectilinear(img), os.path.join(work, "plate.vtr"))])
# The same box as an image turned by 90 degrees about z (i along +y, j along -x): its points are
# a curvilinear grid for the walls.
turned = vtkImageData()
turned.SetDimensions(21, 21, 11)
turned.SetSpacing(0.1, 0.1, 0.1)
turned.SetOrigin(1, -1, 0)
turned.SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1)
td.add_point_array(turned, "velocity", lambda x, y, z: (1.0, 0.0, -1.0))
turned_reader = XMLImageDataReader(
    FileName=[td.write(turned, os.path.join(work, "plate_turned.vti"))])
for name, source, walls in (("image", image_reader, 1), ("rectilinear", rect_reader, 1),
                            ("turned image", turned_reader, 1),
                            ("multiblock of two halves", GroupDatasets(Input=[
                                ExtractSubset(Input=image_reader, VOI=[0, 10, 0, 20, 0, 10]),
                                ExtractSubset(Input=image_reader, VOI=[10, 20, 0, 20, 0, 10])]),
                             1),
                            ("image without walls", image_reader, 0)):
    seeds = PointSource(Center=[-0.5, 0, 0.3], NumberOfPoints=1, Radius=0)
    sb = StreamBubbles(Input=source, Seeds=seeds, SeedSize=0.2, NumberOfSteps=50,
                       TimeStepSize=0.01, WallObstacles=walls, WallSides=[0, 0, 0, 0, 1, 0])
    sb.Vectors = ["POINTS", "velocity"]
    algo = sb.GetClientSideObject()
    lowest = np.inf
    for k in range(0, 51, 5):
        sb.UpdatePipeline(k * 0.01)
        out = algo.GetOutputDataObject(0)
        if out.GetNumberOfPoints():
            lowest = min(lowest, td.points_of(out)[:, 2].min())
    td.check(td.last_error(sb) == "", "plate, %s: no error (got '%s')" % (name, td.last_error(sb)))
    counts = [algo.GetOutputDataObject(0).GetFieldData().GetArray("event_counts").GetValue(i)
              for i in range(6)]
    if walls:
        td.check(wall_triangles(sb) == 2 * 20 * 20 and counts[0] >= 1 and counts[4] == 0 and
                 lowest >= -1e-12,
                 "plate, %s: the k- side is a wall of 800 triangles (%d); the bubble erodes on it "
                 "(%d erode, %d leave events) and no vertex goes below it (lowest z %.3g)"
                 % (name, wall_triangles(sb), counts[0], counts[4], lowest))
    else:
        td.check(counts[4] >= 1 and counts[0] == 0,
                 "plate, %s: the bubble leaves through the plate (%d leave, %d erode events)"
                 % (name, counts[4], counts[0]))
    Delete(sb)
print("PASSED")
