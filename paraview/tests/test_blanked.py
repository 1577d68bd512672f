"""paraview.blanked: blanked (hidden) points, as the library honours PLOT3D IBLANK
(docs/paraview.md, "Blanked points"). A Cartesian vtkStructuredGrid with potential flow past a
cylinder of radius 0.5 whose points inside the cylinder are blanked with BlankPoint (their
vectors NaN), the experiment of tests/flow/hole_walls_test.cpp through ParaView's reader: the
faces between cells with a hidden point and cells without are the wall (2 triangles each,
counted here independently); a bubble across the stagnation line splits at the hole and no
vertex is in a blanked cell at any step; Wall Blanked off gives no wall. With Wall Obstacles off
the field itself reports the hole as blanked: corners that reach it erode (with Holes Are Walls
off too, so that a hole read as "no cell" would make the bubble leave instead). The same grid as
PLOT3D with IBLANK through ParaView's PLOT3D reader, and as a vtkImageData with a point ghost
array, give the same wall; a multiblock with a live patch over the hole has no wall there and
takes the patch's data."""
import os

import numpy as np
from paraview import servermanager
from paraview.simple import *
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkStructuredGrid

import test_data as td

LoadPlugin(td.plugin_path(), ns=globals())
work = os.getcwd()
radius, h = 0.5, 0.1
nx, ny, nz = 51, 41, 3  # x in [-2.5, 2.5], y in [-2, 2], z in [0, 1]
lo, spacing = np.array([-2.5, -2.0, 0.0]), np.array([h, h, 0.5])
steps, dt = 200, 0.02

k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
x, y, z = lo[0] + i * spacing[0], lo[1] + j * spacing[1], lo[2] + k * spacing[2]
r2 = x * x + y * y
hole = r2 < radius ** 2  # (nz, ny, nx), the points to blank
with np.errstate(divide="ignore", invalid="ignore"):
    a2 = radius ** 2
    v = np.stack([1 - a2 * (x * x - y * y) / r2 ** 2, -2 * a2 * x * y / r2 ** 2, np.zeros_like(x)],
                 axis=-1)
v[hole] = np.nan


def holed_grid(vectors, name):
    """The Cartesian grid with `vectors` (nz, ny, nx, 3), its hole blanked, through a .vts file."""
    grid = vtkStructuredGrid()
    grid.SetDimensions(nx, ny, nz)
    points = vtkPoints()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(np.stack([x, y, z], -1).reshape(-1, 3)),
                                deep=True))
    grid.SetPoints(points)
    velocity = numpy_to_vtk(np.ascontiguousarray(vectors.reshape(-1, 3)), deep=True)
    velocity.SetName("velocity")
    grid.GetPointData().AddArray(velocity)
    grid.GetPointData().SetActiveVectors("velocity")
    for p in np.flatnonzero(hole.reshape(-1)):
        grid.BlankPoint(int(p))
    return XMLStructuredGridReader(FileName=[td.write(grid, os.path.join(work, name))])


reader = holed_grid(v, "holed.vts")
read = servermanager.Fetch(reader)
td.check(read.HasAnyBlankPoints() and
         read.GetPointData().GetArray("vtkGhostType") is not None,
         "the point ghost array survives the .vts writer and reader")

# Cells with a hidden point, and the faces between them and the others, counted in numpy.
cell_blanked = np.zeros((nz - 1, ny - 1, nx - 1), bool)
for dk in (0, 1):
    for dj in (0, 1):
        for di in (0, 1):
            cell_blanked |= hole[dk:nz - 1 + dk, dj:ny - 1 + dj, di:nx - 1 + di]
hole_faces = sum(int(np.count_nonzero(np.diff(cell_blanked, axis=a))) for a in range(3))
td.check(hole_faces > 40, "the hole has %d faces" % hole_faces)


def in_hole(p):
    """Whether each point is inside the blanked cells' region: its cell has a hidden point
    however it is moved by 1e-9 along each axis (a point on a face between a live and a blanked
    cell is on the wall, not in the hole)."""
    inside = np.ones(len(p), bool)
    for d in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T:
        c = np.floor((p + 1e-9 * d - lo) / spacing).astype(int)
        c = np.clip(c, 0, np.array([nx - 2, ny - 2, nz - 2]))
        inside &= cell_blanked[c[:, 2], c[:, 1], c[:, 0]]
    return inside


def run(n_steps=steps, source=reader, **properties):
    seeds = PointSource(Center=[-1.3, 0, 0.5], NumberOfPoints=1, Radius=0)
    sb = StreamBubbles(Input=source, Seeds=seeds, SeedSize=0.6, NumberOfSteps=n_steps,
                       TimeStepSize=dt, SurfaceDepth=1, **properties)
    sb.Vectors = ["POINTS", "velocity"]
    sb.UpdatePipeline(0.0)
    td.check(td.last_error(sb) == "", "%s: no error (got '%s')" % (properties, td.last_error(sb)))
    return sb


def wall_triangles(sb):
    sb.UpdatePropertyInformation()
    return sb.GetProperty("NumberOfWallTriangles").GetData()


def sweep(sb, n_steps=steps):
    """Over every step: the vertices in the hole, the vertices flagged in no cell (or a blanked
    one), and the event counts."""
    algo = sb.GetClientSideObject()
    entered, masked, vertices = 0, 0, 0
    for s in range(n_steps + 1):
        sb.UpdatePipeline(s * dt)
        out = algo.GetOutputDataObject(0)
        if out.GetNumberOfPoints() == 0:
            continue
        p = td.points_of(out)
        entered += int(np.count_nonzero(in_hole(p)))
        masked += int(np.count_nonzero(td.point_array(out, "vtkValidPointMask") == 0))
        vertices += len(p)
    counts = [algo.GetOutputDataObject(0).GetFieldData().GetArray("event_counts").GetValue(c)
              for c in range(6)]
    return entered, masked, vertices, counts


on = run()
td.check(wall_triangles(on) == 2 * hole_faces,
         "the hole's faces are the wall: %d triangles = 2 x %d faces between cells with a hidden "
         "point and cells without" % (wall_triangles(on), hole_faces))
entered, masked, vertices, counts = sweep(on)
td.check(counts[1] >= 1, "the bubble splits at the hole (%d splits, %d erosions; the library's "
         "own run of this experiment: 56 and 47)" % (counts[1], counts[0]))
td.check(vertices > 10000 and entered == 0,
         "no vertex is in a blanked cell at any step (%d of %d vertices)" % (entered, vertices))
td.check(masked == 0, "every vertex is in a live cell: vtkValidPointMask 1 (%d with 0)" % masked)

# The same data as PLOT3D with IBLANK, through ParaView's own reader, which hides every cell with
# an IBLANK 0 corner (HIDDENCELL) and no point: the points whose every cell is hidden are the
# blanked ones, so the wall is the same. Whole-grid binary files without record markers.
iblank = np.where(hole, 0, 1).astype("<i4")
with open(os.path.join(work, "holed.xyz"), "wb") as f:
    np.array([nx, ny, nz], "<i4").tofile(f)
    for c in (x, y, z):
        c.astype("<f4").tofile(f)
    iblank.tofile(f)
with open(os.path.join(work, "holed.q"), "wb") as f:
    np.array([nx, ny, nz], "<i4").tofile(f)
    np.array([0.5, 0, 1e6, 0], "<f4").tofile(f)  # Mach, alpha, Reynolds number, time
    momentum = np.where(hole[..., None], 0.0, v)  # finite in the hole, as a solver writes it
    for q in (np.ones_like(x), momentum[..., 0], momentum[..., 1], momentum[..., 2],
              np.full_like(x, 2.5)):
        q.astype("<f4").tofile(f)
plot3d = PLOT3DReader(FileName=os.path.join(work, "holed.xyz"),
                      QFileName=[os.path.join(work, "holed.q")], AutoDetectFormat=0,
                      BinaryFile=1, MultiGrid=0, HasByteCount=0, IBlanking=1, ByteOrder=1)
plot3d.Functions = [200]  # Velocity
seeds = PointSource(Center=[-1.3, 0, 0.5], NumberOfPoints=1, Radius=0)
p3 = StreamBubbles(Input=plot3d, Seeds=seeds, SeedSize=0.6, NumberOfSteps=steps, TimeStepSize=dt,
                   SurfaceDepth=1)
p3.Vectors = ["POINTS", "Velocity"]
p3.UpdatePipeline(0.0)
td.check(td.last_error(p3) == "", "PLOT3D: no error (got '%s')" % td.last_error(p3))
td.check(wall_triangles(p3) == 2 * hole_faces,
         "PLOT3D with IBLANK: %d wall triangles, 2 x the %d hole faces"
         % (wall_triangles(p3), hole_faces))
entered, _, vertices, counts = sweep(p3)
td.check(counts[1] >= 1 and entered == 0 and vertices > 10000,
         "PLOT3D: the bubble splits (%d splits, %d erosions) and no vertex of %d is in the hole"
         % (counts[1], counts[0], vertices))

# The same grid as a vtkImageData whose point ghost array marks the hole HIDDENPOINT (2), as
# vtkUniformGrid::BlankPoint does: located by the image's own FindCell, walls by the library's
# uniform grid with the same iblank.
from vtkmodules.vtkCommonDataModel import vtkImageData
image = vtkImageData()
image.SetDimensions(nx, ny, nz)
image.SetOrigin(*lo)
image.SetSpacing(*spacing)
image_velocity = numpy_to_vtk(np.ascontiguousarray(v.reshape(-1, 3)), deep=True)
image_velocity.SetName("velocity")
image.GetPointData().AddArray(image_velocity)
ghosts = numpy_to_vtk(np.where(hole, 2, 0).astype(np.uint8).reshape(-1), deep=True)
ghosts.SetName("vtkGhostType")
image.GetPointData().AddArray(ghosts)
image_reader = XMLImageDataReader(FileName=[td.write(image, os.path.join(work, "holed.vti"))])
im = run(steps, image_reader)
td.check(wall_triangles(im) == 2 * hole_faces,
         "image data: %d wall triangles, 2 x the %d hole faces" % (wall_triangles(im), hole_faces))
entered, masked, vertices, counts = sweep(im)
td.check(counts[1] >= 1 and entered == 0 and masked == 0 and vertices > 10000,
         "image data: the bubble splits (%d splits, %d erosions) and no vertex of %d is in the "
         "hole (%d with mask 0)" % (counts[1], counts[0], vertices, masked))

off = run(WallBlanked=0)
td.check(wall_triangles(off) == 0, "Wall Blanked off: no wall triangles (%d)" % wall_triangles(off))

# The field alone: no wall obstacle and no holes-as-walls rule, so only the field's own
# Validity::blanked stops the corners. A uniform stream (1, 0, 0) through the same blanked
# points (NaN there) carries the front corners into the hole within 50 steps, long before any
# corner reaches the outflow at x = 2.5: read as "no cell", the hole would make the bubble leave.
field_steps = 50
uniform = np.zeros_like(v)
uniform[..., 0] = 1.0
uniform[hole] = np.nan
uniform_reader = holed_grid(uniform, "holed_uniform.vts")
bare = run(field_steps, uniform_reader, WallObstacles=0, HolesAreWalls=0)
td.check(wall_triangles(bare) == 0, "Wall Obstacles off: no wall triangles")
_, _, _, counts = sweep(bare, field_steps)
td.check(counts[0] >= 1 and counts[4] == 0,
         "uniform stream, without walls: the corners that reach the hole erode (blanked), none "
         "leaves "
         "(%d erosions, %d leave events, %d splits)" % (counts[0], counts[4], counts[1]))

# An overset hole (tests/flow/hole_walls_test.cpp, AHoleAnotherBlockCoversIsNotAWall): a
# multiblock of the blanked grid and a live patch over the hole, both in the uniform stream.
# The patch's data covers the hole, so it is no wall, and the flow takes the patch's data there
# whichever block comes first: the bubble passes without eroding. A patch over the half x > 0
# leaves the other half's faces walls, where the bubble erodes.
def patch(x0, x1, name):
    box = td.image(lambda x, y, z: (1.0, 0.0, 0.0), (x0, -1, 0), (x1, 1, 1),
                   (int(round((x1 - x0) / 0.2)) + 1, 11, 3))
    path = td.write(td.structured(box), os.path.join(work, name))
    return XMLStructuredGridReader(FileName=[path])


full, half = patch(-1.0, 1.0, "patch.vts"), patch(0.0, 1.0, "half_patch.vts")
for name, blocks in (("blanked grid, patch", [uniform_reader, full]),
                     ("patch, blanked grid", [full, uniform_reader]),
                     ("blanked grid, half patch", [uniform_reader, half])):
    sb = run(field_steps, GroupDatasets(Input=blocks), HolesAreWalls=0)
    _, _, _, counts = sweep(sb, field_steps)
    if name.endswith("half patch"):
        td.check(0 < wall_triangles(sb) < 2 * hole_faces and counts[0] >= 1,
                 "%s: the uncovered half's faces are walls (%d triangles), the bubble erodes "
                 "there (%d erosions)" % (name, wall_triangles(sb), counts[0]))
    else:
        td.check(wall_triangles(sb) == 0 and counts[0] == 0 and counts[4] == 0,
                 "%s: the covered hole is no wall (%d triangles) and the bubble passes it "
                 "(%d erosions, %d leave events)"
                 % (name, wall_triangles(sb), counts[0], counts[4]))

# Seeds inside the covered hole, located from scratch: valid, since the patch holds them valid
# (flow/multiblock_field.h); a blanked corner would make the seed check fail. (In these runs
# VTK's locator already finds the patch's cells there; the field also passes over a blanked hit
# for a live cell of another leaf, VtkVectorField::live_cell.)
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid, VTK_VERTEX
inside = vtkUnstructuredGrid()
seed_points = vtkPoints()
for sx in np.linspace(-0.3, 0.3, 10):
    for sy in np.linspace(-0.3, 0.3, 10):
        inside.InsertNextCell(VTK_VERTEX, 1, [seed_points.InsertNextPoint(sx, sy, 0.5)])
inside.SetPoints(seed_points)
hole_seeds = XMLUnstructuredGridReader(FileName=[td.write(inside, os.path.join(work, "in.vtu"))])
for name, blocks in (("blanked grid, patch", [uniform_reader, full]),
                     ("patch, blanked grid", [full, uniform_reader])):
    sb = StreamBubbles(Input=GroupDatasets(Input=blocks), Seeds=hole_seeds, SeedType=2,
                       SeedSize=0.05, NumberOfSteps=5, TimeStepSize=dt, SurfaceDepth=0)
    sb.Vectors = ["POINTS", "velocity"]
    sb.UpdatePipeline(5 * dt)
    out = sb.GetClientSideObject().GetOutputDataObject(0)
    counts = [out.GetFieldData().GetArray("event_counts").GetValue(c) for c in range(6)] \
        if out.GetFieldData().GetArray("event_counts") else None
    td.check(td.last_error(sb) == "" and counts[0] == 0 and counts[5] == 100,
             "%s: 100 seeds in the covered hole are valid and none erodes (error '%s', %s)"
             % (name, td.last_error(sb), counts))
print("PASSED")
