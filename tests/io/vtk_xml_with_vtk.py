#!/usr/bin/python3
"""io.vtk_xml_readers: VTK's own XML writers write fresh .vti/.vtr/.vts files in every mode
(ascii; binary inline; appended raw and base64; no compression, zlib and lz4; header UInt32 and
UInt64; little- and big-endian), files of several pieces and a .vtm of two blocks; the project's
reader (the dump_vtk_xml program, io::read_vtk_dataset) must read the same values.

Checked per file: every point position and every vector and scalar value against the dataset
VTK wrote and against what VTK's own reader reads from the same file (exactly; positions of
image data to 1e-12 relative, since origin + index * spacing may round differently), and the
vectors against the analytic field they sample: exactly for Float64 (binary and ascii alike: VTK
writes ascii doubles round-trip), to float rounding for Float32.

VTK's own reader fails here on every appended file (raw and base64) beyond a few hundred bytes
(observed with Debian 12's libexpat 2.5.0-1+deb12u5, whose CVE-2023-52425 backport defers the
parsing of large tokens, while VTK's reader expects expat to stop at <AppendedData>): for those
files the comparison is with the written dataset only, and their count is printed.
Exit 77 (ctest SKIP) when /usr/bin/python3 has no VTK.

Usage: vtk_xml_with_vtk.py --reader PATH/dump_vtk_xml
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import warnings

try:
    import numpy as np
    from vtkmodules.vtkCommonCore import vtkObject, vtkPoints
    from vtkmodules.vtkCommonDataModel import (vtkImageData, vtkMultiBlockDataSet,
                                               vtkRectilinearGrid, vtkStructuredGrid)
    from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
    from vtkmodules.vtkIOXML import (vtkXMLImageDataReader, vtkXMLImageDataWriter,
                                     vtkXMLMultiBlockDataReader, vtkXMLMultiBlockDataWriter,
                                     vtkXMLRectilinearGridReader, vtkXMLRectilinearGridWriter,
                                     vtkXMLStructuredGridReader, vtkXMLStructuredGridWriter)
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
except ImportError as e:  # only VTK's python being absent skips the test
    print(f"SKIP: VTK for /usr/bin/python3 not found ({e})")
    sys.exit(77)


def velocity(p):
    """The analytic field the vectors sample, point by point through libm (numpy's vectorised
    sin and cos may round the last bit differently from one call to the next, by alignment)."""
    return np.array([[math.sin(x) + y * z, x * x - z, 0.5 * x * y + math.cos(z)]
                     for x, y, z in np.asarray(p, dtype=np.float64)], dtype=np.float64)


INT_TYPES = [np.int8, np.uint8, np.int16, np.uint16, np.int32, np.uint32, np.int64, np.uint64]


def add_arrays(ds):
    """Point data: a decoy 3-component Float32 array first, the active Float64 `velocity`, a
    Float32 copy, a Float64 scalar and one integer scalar of every width and signedness."""
    n = ds.GetNumberOfPoints()
    p = np.array([ds.GetPoint(i) for i in range(n)])
    v = velocity(p)
    pd = ds.GetPointData()
    decoy = numpy_to_vtk(np.full((n, 3), 7.0, dtype=np.float32), deep=1)
    decoy.SetName("decoy")
    pd.AddArray(decoy)
    vel = numpy_to_vtk(v, deep=1)
    vel.SetName("velocity")
    pd.AddArray(vel)
    pd.SetVectors(vel)
    v32 = numpy_to_vtk(v.astype(np.float32), deep=1)
    v32.SetName("velocity32")
    pd.AddArray(v32)
    s = numpy_to_vtk(p[:, 0] + 2 * p[:, 1] - 3 * p[:, 2], deep=1)
    s.SetName("s")
    pd.AddArray(s)
    for t in INT_TYPES:
        info = np.iinfo(t)
        vals = (np.arange(n) * 37 % 200 - (100 if info.min < 0 else 0)).astype(t)
        vals[0] = info.max if t not in (np.int64, np.uint64) else 2**53  # exact in a double
        a = numpy_to_vtk(vals, deep=1)
        a.SetName("i_" + np.dtype(t).name)
        pd.AddArray(a)
    return ds


def image():
    img = vtkImageData()
    img.SetExtent(2, 6, -1, 2, 0, 2)  # not starting at 0: the origin is at index 0
    img.SetOrigin(0.5, -1.0, 2.0)
    img.SetSpacing(0.25, 0.5, 0.75)
    return add_arrays(img)


def rectilinear():
    r = vtkRectilinearGrid()
    r.SetDimensions(4, 3, 5)
    r.SetXCoordinates(numpy_to_vtk(np.array([0.0, 0.1, 0.35, 1.0]), deep=1))
    r.SetYCoordinates(numpy_to_vtk(np.array([-1.0, 0.0, 2.5]), deep=1))
    r.SetZCoordinates(numpy_to_vtk(np.array([0.0, 0.3, 0.7, 1.2, 1.9]), deep=1))
    return add_arrays(r)


def structured():
    g = vtkStructuredGrid()
    ni, nj, nk = 4, 3, 3
    g.SetDimensions(ni, nj, nk)
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    for k in range(nk):
        for j in range(nj):
            for i in range(ni):
                r, t = 1.0 + 0.5 * i, 0.4 * j
                pts.InsertNextPoint(r * math.cos(t), r * math.sin(t), 0.3 * k + 0.01 * i * j)
    g.SetPoints(pts)
    return add_arrays(g)


GRIDS = {
    "vti": (image, vtkXMLImageDataWriter, vtkXMLImageDataReader),
    "vtr": (rectilinear, vtkXMLRectilinearGridWriter, vtkXMLRectilinearGridReader),
    "vts": (structured, vtkXMLStructuredGridWriter, vtkXMLStructuredGridReader),
}


def configure(w, mode, compressor, header, big):
    if mode == "ascii":
        w.SetDataModeToAscii()
    elif mode == "binary":
        w.SetDataModeToBinary()
    else:
        w.SetDataModeToAppended()
        w.SetEncodeAppendedData(mode == "appended-base64")
    {"none": w.SetCompressorTypeToNone, "zlib": w.SetCompressorTypeToZLib,
     "lz4": w.SetCompressorTypeToLZ4}[compressor]()
    (w.SetHeaderTypeToUInt64 if header == 64 else w.SetHeaderTypeToUInt32)()
    (w.SetByteOrderToBigEndian if big else w.SetByteOrderToLittleEndian)()


def cases():
    """(name, extension, mode, compressor, header bits, big-endian)."""
    out = []
    for ext in GRIDS:
        out.append((f"{ext}-ascii", ext, "ascii", "none", 32, False))
        for mode in ("binary", "appended-raw", "appended-base64"):
            for comp in ("none", "zlib", "lz4"):
                for header in (32, 64):
                    for big in (False, True):
                        name = f"{ext}-{mode}-{comp}-u{header}-{'be' if big else 'le'}"
                        out.append((name, ext, mode, comp, header, big))
    return out


def run_reader(reader, path, vectors=None):
    cmd = [reader, path] + ([vectors] if vectors else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"{os.path.basename(path)}: our reader failed: {r.stderr.strip()}")
    return json.loads(r.stdout)


def as_array(values):
    return np.array([math.nan if v is None else v for v in values], dtype=np.float64)


def compare_block(name, ours, ds, analytic=True):
    """ours: one block of dump_vtk_xml's output; ds: the dataset VTK wrote, or VTK's reading."""
    n = ds.GetNumberOfPoints()
    with warnings.catch_warnings():  # this VTK marks the 0-argument form deprecated
        warnings.simplefilter("ignore", DeprecationWarning)
        dims = list(ds.GetDimensions())
    assert ours["dims"] == dims, f"{name}: dims {ours['dims']} != VTK's {dims}"
    p_vtk = np.array([ds.GetPoint(i) for i in range(n)])
    p_ours = np.array(ours["points"], dtype=np.float64)
    if ours["kind"] == "uniform":
        err = np.max(np.abs(p_ours - p_vtk) / np.maximum(1.0, np.abs(p_vtk)))
        assert err <= 1e-12, f"{name}: points differ from VTK's by {err:.3g} (relative)"
    else:
        assert np.array_equal(p_ours, p_vtk), f"{name}: points differ from VTK's"
    pd = ds.GetPointData()
    checked = 0
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        if a is None or a.GetNumberOfComponents() != 1:
            continue
        ref = vtk_to_numpy(a).astype(np.float64)
        mine = as_array(ours["scalars"].get(a.GetName(), []))
        assert mine.shape == ref.shape and np.array_equal(mine, ref), \
            f"{name}: scalar '{a.GetName()}' differs from VTK's"
        checked += 1
    active = pd.GetVectors()
    if active is not None:
        assert ours["vectors_name"] == active.GetName(), \
            f"{name}: vectors '{ours['vectors_name']}', VTK's active vectors '{active.GetName()}'"
        ref = vtk_to_numpy(active).astype(np.float64)
        mine = np.array(ours["vectors"], dtype=np.float64)
        assert np.array_equal(mine, ref), f"{name}: vectors differ from VTK's"
        if analytic:
            exact = velocity(p_vtk)
            assert np.array_equal(mine, exact), f"{name}: Float64 vectors are not the field exactly"
        checked += 1
    return checked


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reader", required=True)
    args = ap.parse_args()
    vtkObject.GlobalWarningDisplayOff()  # VTK's reader's own failures are counted, not printed
    failures = []
    checked_files = 0
    vtk_reader_failed = []

    def vtk_read(reader_cls, path):
        """VTK's reading of `path`, or None when VTK's reader fails on it."""
        r = reader_cls()
        r.SetFileName(path)
        r.Update()
        out = r.GetOutput()
        if out is None or out.GetNumberOfPoints() == 0:
            vtk_reader_failed.append(os.path.basename(path))
            return None
        return out

    with tempfile.TemporaryDirectory(prefix="bubbles-vtk-xml-") as tmp:
        for name, ext, mode, comp, header, big in cases():
            make, writer_cls, reader_cls = GRIDS[ext]
            path = os.path.join(tmp, f"{name}.{ext}")
            written = make()
            w = writer_cls()
            w.SetInputData(written)
            w.SetFileName(path)
            configure(w, mode, comp, header, big)
            assert w.Write() == 1, f"VTK could not write {path}"
            try:
                ours = run_reader(args.reader, path)
                assert len(ours) == 1, f"{name}: {len(ours)} blocks"
                compare_block(name, ours[0], written)
                read_back = vtk_read(reader_cls, path)
                if read_back is not None:
                    compare_block(name + " (VTK's reading)", ours[0], read_back)
                # The Float32 copy, chosen by name, is the field to float rounding.
                ours32 = run_reader(args.reader, path, "velocity32")[0]
                v32 = np.array(ours32["vectors"])
                ref32 = velocity(np.array(ours[0]["points"])).astype(np.float32).astype(np.float64)
                err = np.max(np.abs(v32 - ref32) / np.maximum(1.0, np.abs(ref32)))
                assert err <= 1e-6, f"{name}: Float32 vectors off by {err:.3g}"
                checked_files += 1
            except AssertionError as e:
                failures.append(str(e))

        # Pieces: a streaming source written as 3 pieces of different extents, assembled.
        for mode in ("ascii", "appended-raw"):
            path = os.path.join(tmp, f"pieces-{mode}.vti")
            src = vtkRTAnalyticSource()
            src.SetWholeExtent(0, 5, 0, 4, 0, 3)
            whole = vtkImageData()
            src.Update()
            whole.DeepCopy(src.GetOutput())
            w = vtkXMLImageDataWriter()
            w.SetInputConnection(src.GetOutputPort())
            w.SetNumberOfPieces(3)
            w.SetFileName(path)
            configure(w, mode, "zlib", 32, False)
            w.Write()
            with open(path, "rb") as f:
                extents = {line.strip() for line in f if b"<Piece" in line}
            try:
                assert len(extents) == 3, f"{path}: expected 3 distinct pieces, got {extents}"
                ours = run_reader(args.reader, path)[0]
                compare_block(f"pieces-{mode}", ours, whole, analytic=False)
                read_back = vtk_read(vtkXMLImageDataReader, path)
                if read_back is not None:
                    compare_block(f"pieces-{mode} (VTK's reading)", ours, read_back, analytic=False)
                checked_files += 1
            except AssertionError as e:
                failures.append(str(e))

        # A .vtm of two blocks (an image and a structured grid), inline binary (which VTK's reader
        # reads back) and appended raw, lz4.
        for mode in ("binary", "appended-raw"):
            mb = vtkMultiBlockDataSet()
            mb.SetNumberOfBlocks(2)
            blocks = [image(), structured()]
            mb.SetBlock(0, blocks[0])
            mb.SetBlock(1, blocks[1])
            path = os.path.join(tmp, f"two-{mode}.vtm")
            w = vtkXMLMultiBlockDataWriter()
            w.SetInputData(mb)
            w.SetFileName(path)
            configure(w, mode, "lz4", 64, False)
            w.Write()
            try:
                ours = run_reader(args.reader, path)
                assert len(ours) == 2, f"{path}: {len(ours)} blocks, expected 2"
                r = vtkXMLMultiBlockDataReader()
                r.SetFileName(path)
                r.Update()
                for b in range(2):
                    compare_block(f"two-{mode}.vtm block {b}", ours[b], blocks[b])
                    read_back = r.GetOutput().GetBlock(b)
                    if read_back is not None and read_back.GetNumberOfPoints() > 0:
                        compare_block(f"two-{mode}.vtm block {b} (VTK's reading)", ours[b],
                                      read_back)
                    else:
                        vtk_reader_failed.append(f"two-{mode}.vtm block {b}")
                checked_files += 1
            except AssertionError as e:
                failures.append(str(e))

    for f in failures:
        print("FAIL:", f)
    print(f"{checked_files} files read the same as VTK wrote them, {len(failures)} failures; "
          f"VTK's own reader failed on {len(vtk_reader_failed)} of them "
          f"({', '.join(sorted(vtk_reader_failed)[:3])}{', ...' if len(vtk_reader_failed) > 3 else ''})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
