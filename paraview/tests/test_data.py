"""Flow data for the plugin's pvbatch tests, written as VTK XML files so that ParaView's own
readers (which every rank of an MPI run executes) load them: an analytic field sampled on an
image, the same as tetrahedra, and a grid with a spherical hole."""
import math
import os

from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersCore import vtkThreshold
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter, vtkXMLUnstructuredGridWriter


def rotation(x, y, z, omega=1.0):
    """The 'rotation' analytic field of flow/analytic.h with its defaults (axis z through the
    origin): v = omega * (-y, x, 0). Linear, so tetrahedral interpolation is exact."""
    return (-omega * y, omega * x, 0.0)


def image(field, lo, hi, n, name="velocity"):
    """field sampled at the n[0] x n[1] x n[2] points of the box [lo, hi]."""
    img = vtkImageData()
    img.SetDimensions(*n)
    img.SetOrigin(*lo)
    img.SetSpacing(*[(hi[a] - lo[a]) / (n[a] - 1) for a in range(3)])
    v = vtkDoubleArray()
    v.SetName(name)
    v.SetNumberOfComponents(3)
    v.SetNumberOfTuples(img.GetNumberOfPoints())
    for i in range(img.GetNumberOfPoints()):
        v.SetTuple3(i, *field(*img.GetPoint(i)))
    img.GetPointData().AddArray(v)
    img.GetPointData().SetActiveVectors(name)
    speed = vtkDoubleArray()
    speed.SetName("speed_at_points")
    speed.SetNumberOfTuples(img.GetNumberOfPoints())
    for i in range(img.GetNumberOfPoints()):
        speed.SetValue(i, math.sqrt(sum(c * c for c in v.GetTuple3(i))))
    img.GetPointData().AddArray(speed)
    return img


def structured(img):
    """The image as a vtkStructuredGrid (explicit points, hexahedral cells)."""
    from vtkmodules.vtkFiltersGeneral import vtkImageDataToPointSet
    f = vtkImageDataToPointSet()
    f.SetInputData(img)
    f.Update()
    return f.GetOutput()


def rectilinear(img):
    """The image as a vtkRectilinearGrid (the same coordinates along each axis)."""
    from vtkmodules.vtkCommonDataModel import vtkRectilinearGrid
    r = vtkRectilinearGrid()
    dims = img.GetDimensions()
    r.SetDimensions(*dims)
    for axis, setter in enumerate((r.SetXCoordinates, r.SetYCoordinates, r.SetZCoordinates)):
        c = vtkDoubleArray()
        for i in range(dims[axis]):
            c.InsertNextValue(img.GetOrigin()[axis] + i * img.GetSpacing()[axis])
        setter(c)
    r.GetPointData().ShallowCopy(img.GetPointData())
    return r


def hexahedra(img):
    """The image's voxels as VTK_HEXAHEDRON cells of an unstructured grid."""
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid, vtkHexahedron
    g = vtkUnstructuredGrid()
    g.SetPoints(structured(img).GetPoints())
    nx, ny, nz = img.GetDimensions()
    pid = lambda i, j, k: i + nx * (j + ny * k)
    for k in range(nz - 1):
        for j in range(ny - 1):
            for i in range(nx - 1):
                h = vtkHexahedron()
                for c, (di, dj, dk) in enumerate(((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
                                                  (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1))):
                    h.GetPointIds().SetId(c, pid(i + di, j + dj, k + dk))
                g.InsertNextCell(h.GetCellType(), h.GetPointIds())
    g.GetPointData().ShallowCopy(img.GetPointData())
    return g


def tetrahedra(dataset):
    f = vtkDataSetTriangleFilter()
    f.SetInputData(dataset)
    f.TetrahedraOnlyOn()
    f.Update()
    return f.GetOutput()


def with_spherical_hole(img, centre, radius):
    """The image's cells whose 8 points are all outside the sphere, as an unstructured grid: a
    mesh cut around a solid, the way CFD meshes are."""
    d = vtkDoubleArray()
    d.SetName("distance")
    d.SetNumberOfTuples(img.GetNumberOfPoints())
    for i in range(img.GetNumberOfPoints()):
        p = img.GetPoint(i)
        d.SetValue(i, math.dist(p, centre) - radius)
    img.GetPointData().AddArray(d)
    t = vtkThreshold()
    t.SetInputData(img)
    t.SetInputArrayToProcess(0, 0, 0, 0, "distance")
    t.SetUpperThreshold(0.0)  # THRESHOLD_UPPER keeps values >= the upper threshold
    t.SetThresholdFunction(vtkThreshold.THRESHOLD_UPPER)
    t.AllScalarsOn()
    t.Update()
    return t.GetOutput()


def add_point_array(dataset, name, function):
    """A point array function(x, y, z) (a number, or a tuple for several components)."""
    first = function(*dataset.GetPoint(0))
    n = len(first) if isinstance(first, tuple) else 1
    a = vtkDoubleArray()
    a.SetName(name)
    a.SetNumberOfComponents(n)
    a.SetNumberOfTuples(dataset.GetNumberOfPoints())
    for i in range(dataset.GetNumberOfPoints()):
        v = function(*dataset.GetPoint(i))
        a.SetTuple(i, v if n > 1 else (v,))
    dataset.GetPointData().AddArray(a)
    return dataset


def post_o_grid(radius=0.5, radial=25, around=97, height=3, no_slip=True):
    """An O-grid vtkStructuredGrid around a cylindrical post of `radius` on the z axis (as in
    tests/flow/wall_obstacle_test.cpp): i radial from the post to 5 radii (geometric spacing), j
    around (the seam j = around - 1 repeats j = 0), k along the axis from z = 0 to 1. Vectors
    "velocity": potential flow past the cylinder in a unit stream along +x, set to zero on the
    post's ring (i = 0) when `no_slip`, so that the post's faces are at rest (a no-slip wall)."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkStructuredGrid
    k, j, i = np.meshgrid(np.arange(height), np.arange(around), np.arange(radial), indexing="ij")
    r = radius * 5.0 ** (i / (radial - 1))
    t = np.where(j == around - 1, 0.0, 2 * np.pi * j / (around - 1))
    z = k / (height - 1)
    q = radius ** 2 / r ** 2
    ur, ut = (1 - q) * np.cos(t), -(1 + q) * np.sin(t)
    v = np.stack([ur * np.cos(t) - ut * np.sin(t), ur * np.sin(t) + ut * np.cos(t),
                  np.zeros_like(r)], axis=-1)
    if no_slip:
        v[i == 0] = 0.0
    xyz = np.stack([r * np.cos(t), r * np.sin(t), z], axis=-1).reshape(-1, 3)
    g = vtkStructuredGrid()
    g.SetDimensions(radial, around, height)
    points = vtkPoints()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(xyz), deep=True))
    g.SetPoints(points)
    velocity = numpy_to_vtk(np.ascontiguousarray(v.reshape(-1, 3)), deep=True)
    velocity.SetName("velocity")
    g.GetPointData().AddArray(velocity)
    g.GetPointData().SetActiveVectors("velocity")
    return g


def write(dataset, path):
    from vtkmodules.vtkIOXML import vtkXMLRectilinearGridWriter, vtkXMLStructuredGridWriter
    w = {"vtkImageData": vtkXMLImageDataWriter, "vtkRectilinearGrid": vtkXMLRectilinearGridWriter,
         "vtkStructuredGrid": vtkXMLStructuredGridWriter}.get(dataset.GetClassName(),
                                                              vtkXMLUnstructuredGridWriter)()
    w.SetInputData(dataset)
    # Inline base64, not VTK's default appended data: with Debian 12's current libexpat1
    # (2.5.0-1+deb12u5) ParaView's readers fail on appended data (io/vtk_xml.h).
    w.SetDataModeToBinary()
    w.SetFileName(path)
    if not w.Write():
        raise RuntimeError("could not write " + path)
    return path


def plugin_path():
    path = os.environ.get("BUBBLES_PARAVIEW_PLUGIN", "")
    if not os.path.isfile(path):
        raise SystemExit("BUBBLES_PARAVIEW_PLUGIN does not name the plugin: '%s'" % path)
    return path


def check(condition, message):
    """An assertion that survives python -O and says what failed."""
    if not condition:
        raise SystemExit("FAILED: " + message)
    print("ok:", message)


def fetch(proxy, port=0, time=None, rank=None):
    """The output of `proxy` at `time`, gathered from every rank onto this one (or, for a pvserver
    client, from the server's ranks to the client), or only rank `rank`'s (servermanager.Fetch
    does the same but cannot choose the time)."""
    from paraview import servermanager
    from paraview.simple import OutputPort
    reducer = servermanager.filters.ReductionFilter(Input=OutputPort(proxy, port))
    if rank is None:
        reducer.PostGatherHelperName = "vtkAppendPolyData"
    else:
        reducer.PassThrough = rank
    if time is None:
        reducer.UpdatePipeline()
    else:
        reducer.UpdatePipeline(time)
    from paraview.simple import Delete
    source = reducer
    if servermanager.ActiveConnection.IsRemote():
        # A pvserver client: the reduced data still has to cross the connection.
        info = reducer.GetDataInformation(0)
        source = servermanager.filters.ClientServerMoveData(Input=reducer)
        source.OutputDataType = info.GetDataSetType()
        source.WholeExtent = info.GetExtent()[:]
        if time is None:
            source.UpdatePipeline()
        else:
            source.UpdatePipeline(time)
    data = source.GetClientSideObject().GetOutputDataObject(0).NewInstance()
    data.ShallowCopy(source.GetClientSideObject().GetOutputDataObject(0))
    if source is not reducer:
        Delete(source)
    Delete(reducer)
    return data


def points_of(polydata):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    return vtk_to_numpy(polydata.GetPoints().GetData())


def point_array(polydata, name):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    a = polydata.GetPointData().GetArray(name)
    if a is None:
        raise SystemExit("FAILED: no point array '%s'" % name)
    return vtk_to_numpy(a)


def last_error(proxy):
    """The filter's LastError information property (empty after a successful update)."""
    proxy.UpdatePropertyInformation()
    return proxy.GetProperty("LastError").GetData() or ""


def runs(proxy):
    """How many times the filter has run its simulation."""
    proxy.UpdatePropertyInformation()
    return proxy.GetProperty("NumberOfRuns").GetData()


def vtp_points(path):
    """The points of a .vtp file as an (n, 3) float64 array: through vtkXMLPolyDataReader, or,
    for appended raw data, on which VTK's reader fails with Debian 12's current libexpat1 (see
    io/vtk_xml.h), from the appended block directly (header_type UInt64)."""
    import re
    import numpy as np
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    raw = open(path, "rb").read()
    if b'<AppendedData encoding="raw"' not in raw:
        r = vtkXMLPolyDataReader()
        r.SetFileName(path)
        r.Update()
        if r.GetOutput().GetPoints() is None:
            raise SystemExit("FAILED: VTK cannot read the points of " + path)
        return points_of(r.GetOutput()).astype(float)
    head = raw[:raw.index(b"<AppendedData")].decode("latin-1")
    points = re.search(r"<Points>\s*<DataArray([^>]*)>", head).group(1)
    kind = re.search(r'type="(Float32|Float64)"', points).group(1)
    if 'format="appended"' not in points or 'header_type="UInt64"' not in head:
        raise SystemExit("FAILED: %s: points neither readable by VTK nor appended" % path)
    offset = int(re.search(r'offset="(\d+)"', points).group(1))
    start = raw.index(b"_", raw.index(b"<AppendedData")) + 1 + offset
    nbytes = int(np.frombuffer(raw, dtype="<u8", count=1, offset=start)[0])
    dtype = "<f4" if kind == "Float32" else "<f8"
    values = np.frombuffer(raw, dtype=dtype, count=nbytes // np.dtype(dtype).itemsize,
                           offset=start + 8)
    return values.astype(float).reshape(-1, 3)
