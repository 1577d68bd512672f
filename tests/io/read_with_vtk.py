#!/usr/bin/python3
"""Reads the .vtp / .pvd / .ply outputs of bubbles::io with VTK's own readers (python3-vtk9, or
ParaView's VTK 9.2 from python3-paraview) and checks them against expectations.json written next to them by write_vtk_fixtures.

Usage:
  read_with_vtk.py --writer PATH/write_vtk_fixtures   # writes fixtures to a temp dir, checks
  read_with_vtk.py --writer W --bubbles PATH/bubbles --scenes DIR   # and every file of two runs
  read_with_vtk.py DIR                                # checks an existing fixture folder

Plain VTK has no vtkPVDReader (that is ParaView's) and VTK 9.1's python has no
vtkXMLCollectionReader, so a .pvd is parsed with xml.etree and every file it lists is read
with vtkXMLPolyDataReader. PLY files are read with vtkPLYReader (a standard PLY reader like
MeshLab's, which must skip the extra bubble_id / scalar properties). Exit code 0 when every
check passes, 1 otherwise (each failure is printed).
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOPLY import vtkPLYReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

VTK_FLOAT, VTK_DOUBLE, VTK_INT = 10, 11, 6
VTK_LONG, VTK_ID_TYPE, VTK_LONG_LONG = 8, 12, 16
FAILURES = []
# Every VTK error or warning goes to this string window; a read that produced any fails.
LOG = vtkStringOutputWindow()
vtkOutputWindow.SetInstance(LOG)


def check(ok, message):
    if not ok:
        FAILURES.append(message)
    return ok


def vtk_messages():
    """Errors and warnings VTK printed since the last call (captured, not shown)."""
    text = LOG.GetOutput()
    new = text[vtk_messages.seen:]
    vtk_messages.seen = len(text)
    return new.strip()


vtk_messages.seen = 0


def same(a, b, rel):
    if a is None or b is None:  # JSON null stands for NaN
        a = math.nan if a is None else a
        b = math.nan if b is None else b
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= rel * max(1.0, abs(b))


def type_matches(array, expected):
    if expected == "Float32":
        return array.GetDataType() == VTK_FLOAT
    if expected == "Float64":
        return array.GetDataType() == VTK_DOUBLE
    if expected == "Int32":
        return array.GetDataType() == VTK_INT
    if expected == "Int64":  # vtkTypeInt64Array: long, long long or vtkIdType on 64-bit Linux
        return array.GetDataType() in (VTK_LONG, VTK_ID_TYPE, VTK_LONG_LONG) and array.GetDataTypeSize() == 8
    return False


def check_arrays(where, attributes, expected_arrays, tuples):
    names = sorted(attributes.GetArrayName(i) for i in range(attributes.GetNumberOfArrays()))
    check(names == sorted(a["name"] for a in expected_arrays),
          f"{where}: arrays {names}, expected {[a['name'] for a in expected_arrays]}")
    for exp in expected_arrays:
        arr = attributes.GetArray(exp["name"])
        if not check(arr is not None, f"{where}: no array '{exp['name']}'"):
            continue
        label = f"{where}: array '{exp['name']}'"
        check(type_matches(arr, exp["type"]),
              f"{label} has VTK type {arr.GetDataTypeAsString()}, expected {exp['type']}")
        check(arr.GetNumberOfComponents() == exp["components"],
              f"{label} has {arr.GetNumberOfComponents()} components, expected {exp['components']}")
        check(arr.GetNumberOfTuples() == tuples,
              f"{label} has {arr.GetNumberOfTuples()} tuples, expected {tuples}")
        values = exp["values"]
        n = arr.GetNumberOfTuples() * arr.GetNumberOfComponents()
        if not check(n == len(values), f"{label} has {n} values, expected {len(values)}"):
            continue
        integral = exp["type"].startswith("Int")
        bad = 0
        for i, want in enumerate(values):
            got = arr.GetValue(i)
            ok = (got == want) if integral else same(got, want, 1e-7 if exp["type"] == "Float32" else 0)
            if not ok:
                bad += 1
                if bad <= 3:
                    check(False, f"{label} value {i} is {got}, expected {want}")
        if bad > 3:
            check(False, f"{label}: {bad} values differ")


def check_cells(where, cell_array, expected):
    check(cell_array.GetNumberOfCells() == expected["count"],
          f"{where}: {cell_array.GetNumberOfCells()} cells, expected {expected['count']}")
    conn = cell_array.GetConnectivityArray()
    offsets = cell_array.GetOffsetsArray()  # in memory VTK keeps a leading 0
    got_conn = [conn.GetValue(i) for i in range(conn.GetNumberOfValues())]
    got_offsets = [offsets.GetValue(i) for i in range(1, offsets.GetNumberOfValues())]
    check(got_conn == expected["connectivity"], f"{where}: connectivity differs")
    check(got_offsets == expected["offsets"], f"{where}: offsets differ")


def read_vtp(path):
    reader = vtkXMLPolyDataReader()
    check(reader.CanReadFile(path) == 1, f"{path}: vtkXMLPolyDataReader cannot read it")
    reader.SetFileName(path)
    reader.Update()
    messages = vtk_messages()
    check(not messages, f"{path}: VTK said: {messages}")
    return reader.GetOutput()


def check_vtp(folder, exp):
    path = os.path.join(folder, exp["file"])
    out = read_vtp(path)
    where = exp["file"]
    check(out.GetNumberOfPoints() == exp["n_points"],
          f"{where}: {out.GetNumberOfPoints()} points, expected {exp['n_points']}")
    check(out.GetNumberOfCells() == exp["n_cells"],
          f"{where}: {out.GetNumberOfCells()} cells, expected {exp['n_cells']}")
    check(out.GetNumberOfVerts() == 0, f"{where}: has verts")
    check(out.GetNumberOfLines() == exp["lines"]["count"], f"{where}: line count")
    check(out.GetNumberOfPolys() == exp["polys"]["count"], f"{where}: poly count")
    check(out.GetNumberOfStrips() == exp["strips"]["count"], f"{where}: strip count")
    if out.GetNumberOfPoints() > 0:
        pts = out.GetPoints().GetData()
        check(type_matches(pts, exp["points_type"]),
              f"{where}: points are {pts.GetDataTypeAsString()}, expected {exp['points_type']}")
        got = [pts.GetValue(i) for i in range(pts.GetNumberOfValues())]
        check(len(got) == len(exp["points"]) and all(a == b for a, b in zip(got, exp["points"])),
              f"{where}: point coordinates differ")
    check_cells(f"{where} lines", out.GetLines(), exp["lines"])
    check_cells(f"{where} polys", out.GetPolys(), exp["polys"])
    check_cells(f"{where} strips", out.GetStrips(), exp["strips"])
    check_arrays(f"{where} point data", out.GetPointData(), exp["point_arrays"],
                 out.GetNumberOfPoints())
    check_arrays(f"{where} cell data", out.GetCellData(), exp["cell_arrays"],
                 out.GetNumberOfCells())
    for attr, getter in (("active_scalars", out.GetPointData().GetScalars),
                         ("active_normals", out.GetPointData().GetNormals)):
        active = getter()
        name = active.GetName() if active is not None else ""
        check(name == exp[attr], f"{where}: {attr} is '{name}', expected '{exp[attr]}'")


def check_pvd(folder, exp, vtp_by_file):
    path = os.path.join(folder, exp["file"])
    root = ET.parse(path).getroot()
    check(root.tag == "VTKFile" and root.get("type") == "Collection",
          f"{exp['file']}: not a VTKFile of type Collection")
    datasets = root.findall("./Collection/DataSet")
    listed = [(float(d.get("timestep")), d.get("file")) for d in datasets]
    want = [(float(s["time"]), s["file"]) for s in exp["steps"]]
    check(listed == want, f"{exp['file']}: lists {listed}, expected {want}")
    for _, name in listed:
        check(os.path.isfile(os.path.join(folder, name)), f"{exp['file']}: {name} missing")
        if name in vtp_by_file:
            check_vtp(folder, vtp_by_file[name])
        else:  # a listed file with no stored expectation must still read cleanly
            out = read_vtp(os.path.join(folder, name))
            check(out.GetNumberOfPoints() > 0, f"{name}: no points")


def check_ply(folder, exp):
    path = os.path.join(folder, exp["file"])
    # By default vtkPLYReader turns the per-corner texture coordinates into point TCoords by
    # duplicating the points on chart seams (its DuplicatePointsForFaceTexture): it must see
    # them. Without that, it must read exactly the file's vertices.
    seams = vtkPLYReader()
    seams.SetFileName(path)
    seams.Update()
    check(seams.GetOutput().GetPointData().GetTCoords() is not None,
          f"{exp['file']}: VTK found no texture coordinates")
    check(seams.GetOutput().GetNumberOfPoints() > exp["n_points"],
          f"{exp['file']}: VTK did not split the chart seams")
    vtk_messages()
    reader = vtkPLYReader()
    check(reader.CanReadFile(path) == 1, f"{path}: vtkPLYReader cannot read it")
    reader.SetFileName(path)
    reader.SetDuplicatePointsForFaceTexture(False)
    reader.Update()
    out = reader.GetOutput()
    messages = vtk_messages()
    check(not messages, f"{path}: VTK said: {messages}")
    check(out.GetNumberOfPoints() == exp["n_points"],
          f"{exp['file']}: {out.GetNumberOfPoints()} points, expected {exp['n_points']}")
    check(out.GetNumberOfPolys() == exp["n_polys"],
          f"{exp['file']}: {out.GetNumberOfPolys()} polys, expected {exp['n_polys']}")
    check(out.GetPointData().GetNormals() is not None, f"{exp['file']}: no normals")
    check(out.GetPointData().GetArray("RGB") is not None, f"{exp['file']}: no colours")
    # The header names the bubble properties (vtkPLYReader skips them, as MeshLab may).
    with open(path, "rb") as f:
        header = f.read(4096).split(b"end_header")[0].decode("ascii")
    # Positions are float64; texture coordinates are per face corner (MeshLab's wedge
    # coordinates), which vtkPLYReader skips, so they are checked in the header.
    check("property double x\nproperty double y\nproperty double z\n" in header,
          f"{exp['file']}: positions are not double")
    check("property list uchar float texcoord\n" in header, f"{exp['file']}: no texcoord list")
    check("property int bubble_id\n" in header, f"{exp['file']}: no bubble_id property")
    for name in exp["scalars"]:
        check(f"property float {name}\n" in header, f"{exp['file']}: no float {name} property")


def check_folder(folder):
    with open(os.path.join(folder, "expectations.json")) as f:
        expect = json.load(f)
    vtp_by_file = {v["file"]: v for v in expect["vtp"]}
    for exp in expect["vtp"]:
        check_vtp(folder, exp)
    for exp in expect["pvd"]:
        check_pvd(folder, exp, vtp_by_file)
    for exp in expect["ply"]:
        check_ply(folder, exp)
    # Atomic writes leave no temporary files, also not from the interrupted series.
    leftovers = [n for n in os.listdir(folder) if "bubbles-tmp-" in n]
    check(not leftovers, f"temporary files left: {leftovers}")
    # The interrupted series lists exactly the cut_*.vtp files that exist.
    cut = sorted(n for n in os.listdir(folder) if n.startswith("cut_"))
    pvd = next(p for p in expect["pvd"] if p["file"] == "interrupted.pvd")
    check(cut == sorted(s["file"] for s in pvd["steps"]) and len(cut) == 2,
          f"interrupted run left {cut}")
    checked = len(expect["vtp"]) + len(expect["pvd"]) + len(expect["ply"])
    return checked


def check_run_outputs(bubbles, scenes):
    """Every file `bubbles run` writes for scenes with every kind of output, read by VTK."""
    checked = 0
    for scene, extra in (("fig03-textured", ["--steps", "40"]), ("fig10-traces", ["--steps", "80"])):
        folder = tempfile.mkdtemp(prefix="bubbles_vtk_run_")
        try:
            subprocess.run([bubbles, "run", os.path.join(scenes, scene + ".json"), "--out", folder,
                            "--quiet", *extra], check=True)
            kinds = set()
            for name in sorted(os.listdir(folder)):
                path = os.path.join(folder, name)
                if name.endswith(".vtp"):
                    reader = vtkXMLPolyDataReader()
                elif name.endswith(".ply"):
                    reader = vtkPLYReader()
                elif name.endswith(".pvd"):
                    root = ET.parse(path).getroot()
                    listed = [d.get("file") for d in root.iter("DataSet")]
                    on_disk = sorted(n for n in os.listdir(folder) if n.startswith("bubbles_") and n.endswith(".vtp"))
                    check(sorted(listed) == on_disk, f"{scene}: {name} lists {len(listed)} of {len(on_disk)} files")
                    kinds.add("pvd")
                    checked += 1
                    continue
                else:
                    continue
                reader.SetFileName(path)
                reader.Update()
                messages = vtk_messages()
                out = reader.GetOutput()
                check(not messages, f"{scene}: {name}: VTK said: {messages[:300]}")
                check(out.GetNumberOfPoints() > 0, f"{scene}: {name}: VTK read no points")
                kinds.add(name.split("_")[0] + os.path.splitext(name)[1])
                checked += 1
            print(f"{scene}: VTK read {sorted(kinds)}")
        finally:
            shutil.rmtree(folder, ignore_errors=True)
    return checked


def check_lineage(bubbles, scenes):
    """The .vtp's parent_id and erosions, as VTK reads them, are each bubble's lineage and erode
    count in events.jsonl: the split scene of Fig. 7 (a split, then erosions of the halves)."""
    folder = tempfile.mkdtemp(prefix="bubbles_vtk_lineage_")
    checked = 0
    try:
        subprocess.run([bubbles, "run", os.path.join(scenes, "fig07-split.json"), "--out", folder,
                        "--quiet"], check=True)
        parent, erodes = {}, []
        with open(os.path.join(folder, "events.jsonl")) as f:
            for line in f:
                e = json.loads(line)
                if e["kind"] == "seed":
                    parent[e["bubble"]] = -1
                elif e["kind"] in ("split", "break"):
                    for c in e["children"]:
                        parent[c] = e["bubble"]
                elif e["kind"] == "erode":
                    erodes.append((e["step"], e["bubble"]))
        with_parent = with_erosions = 0
        for name in sorted(n for n in os.listdir(folder) if n.endswith(".vtp")):
            step = int(name[len("bubbles_"):-len(".vtp")])
            out = read_vtp(os.path.join(folder, name))
            pd = out.GetPointData()
            arrays = {k: pd.GetArray(k) for k in ("bubble_id", "parent_id", "erosions")}
            check(all(arrays.values()), f"fig07: {name}: bubble_id, parent_id and erosions read")
            if not all(arrays.values()):
                continue
            check(type_matches(arrays["parent_id"], "Int64") and
                  type_matches(arrays["erosions"], "Int32"),
                  f"fig07: {name}: parent_id Int64, erosions Int32")
            for v in range(out.GetNumberOfPoints()):
                b = int(arrays["bubble_id"].GetValue(v))
                p, n = int(arrays["parent_id"].GetValue(v)), int(arrays["erosions"].GetValue(v))
                want = sum(1 for s, e in erodes if e == b and s <= step)
                if p != parent.get(b) or n != want:
                    check(False, f"fig07: {name}: vertex {v} of bubble {b}: parent_id {p}, "
                                 f"erosions {n}; events.jsonl says {parent.get(b)} and {want}")
                    break
                with_parent += p >= 0
                with_erosions += n > 0
            checked += 1
        message = (f"fig07: {checked} .vtp files agree with events.jsonl ({with_parent} vertices "
                   f"of split children, {with_erosions} of eroded bubbles)")
        check(with_parent > 0 and with_erosions > 0, message)
        print(message)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return checked


def check_point_array_run(bubbles, scenes):
    """A blunt-fin run coloured by the dataset's Pressure (colour.array) and writing its Density
    (output.point_arrays): VTK reads both as per-point arrays of every .vtp, Pressure the active
    scalars, finite and positive at every vertex, and the PLYs name them as vertex properties."""
    folder = tempfile.mkdtemp(prefix="bubbles_vtk_arrays_")
    try:
        with open(os.path.join(scenes, "real-bluntfin.json")) as f:
            scene = json.load(f)
        for key in ("grid", "solution"):
            scene["field"][key] = os.path.normpath(os.path.join(scenes, scene["field"][key]))
        scene["colour"] = {"array": "Pressure", "map": "coolwarm"}
        scene["output"] = {"formats": ["ply", "vtp"], "every": 10, "point_arrays": ["Density"]}
        scene_path = os.path.join(folder, "arrays.json")
        with open(scene_path, "w") as f:
            json.dump(scene, f)
        out = os.path.join(folder, "out")
        subprocess.run([bubbles, "run", scene_path, "--out", out, "--quiet", "--steps", "20"],
                       check=True)
        checked = 0
        for name in sorted(os.listdir(out)):
            path = os.path.join(out, name)
            if name.endswith(".vtp"):
                data = read_vtp(path)
                pd = data.GetPointData()
                n = data.GetNumberOfPoints()
                active = pd.GetScalars()
                check(active is not None and active.GetName() == "Pressure",
                      f"{name}: the active scalars are not Pressure")
                for array in ("Pressure", "Density"):
                    a = pd.GetArray(array)
                    if not check(a is not None, f"{name}: VTK found no point array {array}"):
                        continue
                    check(a.GetNumberOfTuples() == n and a.GetNumberOfComponents() == 1,
                          f"{name}: {array} has {a.GetNumberOfTuples()} tuples for {n} points")
                    values = [a.GetValue(i) for i in range(a.GetNumberOfTuples())]
                    check(all(math.isfinite(v) and v > 0 for v in values),
                          f"{name}: {array} is not finite and positive at every vertex")
                    check(max(values) > min(values), f"{name}: {array} is constant")
                checked += 1
            elif name.endswith(".ply"):
                with open(path, "rb") as f:
                    header = f.read(4096).split(b"end_header")[0].decode("ascii")
                for array in ("Pressure", "Density", "colour_value"):
                    check(f"property float {array}\n" in header, f"{name}: no float {array} property")
                reader = vtkPLYReader()
                reader.SetFileName(path)
                reader.Update()
                messages = vtk_messages()
                check(not messages, f"{name}: VTK said: {messages[:300]}")
                check(reader.GetOutput().GetNumberOfPoints() > 0, f"{name}: VTK read no points")
                checked += 1
        check(checked >= 6, f"point-array run: {checked} files checked, expected 3 steps of 2")
        print(f"point-array run: VTK read Pressure and Density in {checked} files")
        return checked
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def main(argv):
    if len(argv) == 7 and argv[1] == "--writer" and argv[3] == "--bubbles" and argv[5] == "--scenes":
        folder = tempfile.mkdtemp(prefix="bubbles_vtk_readers_")
        try:
            subprocess.run([argv[2], folder], check=True)
            checked = (check_folder(folder) + check_run_outputs(argv[4], argv[6]) +
                       check_point_array_run(argv[4], argv[6]) + check_lineage(argv[4], argv[6]))
        finally:
            shutil.rmtree(folder, ignore_errors=True)
    elif len(argv) == 3 and argv[1] == "--writer":
        folder = tempfile.mkdtemp(prefix="bubbles_vtk_readers_")
        try:
            subprocess.run([argv[2], folder], check=True)
            checked = check_folder(folder)
        finally:
            shutil.rmtree(folder, ignore_errors=True)
    elif len(argv) == 2:
        checked = check_folder(argv[1])
    else:
        print(__doc__, file=sys.stderr)
        return 2
    for f in FAILURES:
        print("FAIL:", f)
    print(f"read_with_vtk: {checked} files checked, {len(FAILURES)} failures")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
