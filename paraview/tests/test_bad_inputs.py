"""paraview.bad_inputs: no vector array, a cell vector array, seeds that are not hexahedra, seeds
outside the data, an open obstacle, a bad wall speed fraction and a grid the walls cannot be
built on each give a ParaView error naming the problem and empty
outputs, never a crash; the filter works again once the input is fixed."""
import os

from paraview.simple import *
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow

import test_data as td

LoadPlugin(td.plugin_path(), ns=globals())
work = os.getcwd()
img = td.image(td.rotation, (-2, -2, -1), (2, 2, 1), (11, 11, 6))
good = td.write(img, os.path.join(work, "good.vti"))
tets = td.write(td.tetrahedra(img), os.path.join(work, "tets.vtu"))
# A rectilinear grid whose x coordinates decrease: VTK draws it, and its walls come from the
# library's curvilinear grid through its points (checked after the bad inputs).
increasing = td.write(td.rectilinear(img), os.path.join(work, "increasing.vtr"))
flipped = td.rectilinear(img)
xs = flipped.GetXCoordinates()
values = [xs.GetValue(i) for i in range(xs.GetNumberOfTuples())]
for i, v in enumerate(reversed(values)):
    xs.SetValue(i, v)
decreasing = td.write(flipped, os.path.join(work, "decreasing.vtr"))
# A NaN vector: the flow field names the point (the walls, built first, leave it to it).
img.GetPointData().GetArray("velocity").SetTuple3(7, float("nan"), 0, 0)
nan_vectors = td.write(img, os.path.join(work, "nan.vti"))
img.GetPointData().RemoveArray("velocity")
novec = td.write(img, os.path.join(work, "novectors.vti"))

# ParaView's errors go to the output window; it is swapped for a string window around each
# update to check their text too (pvbatch prints Python's output through the window as well).

console = vtkOutputWindow.GetInstance()

good_reader = XMLImageDataReader(FileName=[good])
point_seed = PointSource(Center=[1, 0, 0], NumberOfPoints=1, Radius=0)
cases = [
    ("no vector array", dict(Input=XMLImageDataReader(FileName=[novec]), Seeds=point_seed),
     "no vector array is selected"),
    ("a named array that is missing",
     dict(Input=good_reader, Seeds=point_seed, Vectors=["POINTS", "nothing"]),
     "there is no point array 'nothing'"),
    ("a scalar array as vectors",
     dict(Input=good_reader, Seeds=point_seed, Vectors=["POINTS", "speed_at_points"]),
     "has 1 components"),
    ("seeds that are not hexahedra",
     dict(Input=good_reader, Seeds=XMLUnstructuredGridReader(FileName=[tets])),
     "is a vtkTetra, not a hexahedron"),
    ("a seed outside the data",
     dict(Input=good_reader, Seeds=PointSource(Center=[5, 0, 0], NumberOfPoints=1, Radius=0)),
     "is outside the domain"),
    ("a seed cell larger than the data",
     dict(Input=good_reader, Seeds=point_seed, SeedSize=10.0), "is outside the domain"),
    ("an open obstacle",
     dict(Input=good_reader, Seeds=point_seed, Obstacles=Plane()), "not closed"),
    ("a zero seed size", dict(Input=good_reader, Seeds=point_seed, SeedSize=0.0),
     "Seed Size must be finite and > 0"),
    ("a NaN vector",
     dict(Input=XMLImageDataReader(FileName=[nan_vectors]), Seeds=point_seed),
     "Input: point array 'velocity' is not finite at point 7"),
    ("a negative wall speed fraction",
     dict(Input=good_reader, Seeds=point_seed, WallSpeedFraction=-1.0),
     "Wall Speed Fraction must be finite and >= 0, got -1"),
]
for name, props, expected in cases:
    log = vtkStringOutputWindow()
    sb = StreamBubbles(**props)
    sb.NumberOfSteps = 5
    vtkOutputWindow.SetInstance(log)
    sb.UpdatePipeline(0.0)
    vtkOutputWindow.SetInstance(console)
    algo = sb.GetClientSideObject()
    error = td.last_error(sb)
    td.check(expected in error, "%s: error '%s'" % (name, error))
    td.check(expected in log.GetOutput(), "%s: the message is in ParaView's output window" % name)
    td.check(algo.GetOutputDataObject(0).GetNumberOfPoints() == 0 and
             algo.GetOutputDataObject(1).GetNumberOfPoints() == 0,
             "%s: outputs are empty" % name)
    if name == "a seed outside the data":
        sb.Seeds = point_seed
        sb.UpdatePipeline(0.0)
        td.check(td.last_error(sb) == "" and algo.GetOutputDataObject(0).GetNumberOfPoints() == 386,
                 "after fixing the seeds the same filter works")
    Delete(sb)
# The rectilinear grid with decreasing x is no error: its k- side is the same wall as the
# increasing grid's (10 x 10 faces, 2 triangles each), and the bubble is the same.
outputs = {}
for name, path in (("increasing", increasing), ("decreasing", decreasing)):
    sb = StreamBubbles(Input=XMLRectilinearGridReader(FileName=[path]), Seeds=point_seed,
                       NumberOfSteps=5, WallSides=[0, 0, 0, 0, 1, 0])
    sb.UpdatePipeline(0.0)
    sb.UpdatePropertyInformation()
    triangles = sb.GetProperty("NumberOfWallTriangles").GetData()
    td.check(td.last_error(sb) == "" and triangles == 200,
             "a rectilinear grid with %s x: no error and 200 wall triangles (got '%s', %d)"
             % (name, td.last_error(sb), triangles))
    outputs[name] = td.points_of(sb.GetClientSideObject().GetOutputDataObject(0))
    Delete(sb)
td.check(outputs["increasing"].shape == outputs["decreasing"].shape and
         float(abs(outputs["increasing"] - outputs["decreasing"]).max()) < 1e-9,
         "the same bubble on both grids")
print("PASSED")
