"""Mesh files, field files and scenes through the bindings, against the C++ results."""
import json
import os
import subprocess

import numpy as np
import pytest

import bubbles
from conftest import same_bits


def test_surface_round_trip_through_ply_and_off(tmp_path):
    cell = bubbles.random_cell("concave", 5)
    s = bubbles.surface(cell)
    for name in ("b.ply", "b.off"):
        path = str(tmp_path / name)
        bubbles.write_surface(path, s.vertices, tex_coords=False)
        m = bubbles.read_mesh(path)
        assert m["vertices"].shape == (386, 3) and np.array_equal(m["triangles"], s.triangles)
        # float32 or float64 positions, depending on the writer: within float rounding.
        assert np.abs(m["vertices"] - s.vertices).max() <= 1e-6 * np.abs(s.vertices).max()
        assert bubbles.verify(m["vertices"], m["triangles"], cell).contained
    bubbles.write_mesh(str(tmp_path / "m.off"), s.vertices, s.triangles)
    assert bubbles.read_mesh(str(tmp_path / "m.off"))["triangles"].shape == (768, 3)
    bubbles.write_surface(str(tmp_path / "c.ply"), s.vertices, scalar=s.vertices[:, 0],
                          scalar_min=-1, scalar_max=1, tex_coords=False)
    assert bubbles.read_mesh(str(tmp_path / "c.ply"))["colours"].shape[1] == 3


@pytest.mark.parametrize("name", ["b.ply", "b.off"])
def test_float64_files_hold_the_exact_surface(tmp_path, name):
    cell = bubbles.random_cell("concave-two", 3)
    s = bubbles.surface(cell)
    path = str(tmp_path / name)
    bubbles.write_surface(path, s.vertices)  # defaults: float64, texture coordinates (PLY)
    m = bubbles.read_mesh(path)
    assert same_bits(m["vertices"], s.vertices) and np.array_equal(m["triangles"], s.triangles)
    bubbles.write_surface(path, s.vertices, precision="float32")
    m = bubbles.read_mesh(path)
    # Each coordinate is the float nearest the double (OFF keeps 9 digits, which round-trip it).
    assert np.array_equal(m["vertices"].astype(np.float32), s.vertices.astype(np.float32))
    assert not same_bits(m["vertices"], s.vertices)
    with pytest.raises(bubbles.InvalidInput, match="precision"):
        bubbles.write_surface(path, s.vertices, precision="float16")


def test_mesh_errors(tmp_path):
    missing = str(tmp_path / "none.ply")
    with pytest.raises(bubbles.IoError) as e:
        bubbles.read_mesh(missing)
    assert isinstance(e.value, OSError) and missing in str(e.value)
    with pytest.raises(bubbles.InvalidInput, match="match no bubble depth"):
        bubbles.write_surface(str(tmp_path / "x.ply"), np.zeros((10, 3)))
    with pytest.raises(bubbles.Error):
        bubbles.write_surface(str(tmp_path / "no-such-dir" / "x.ply"), bubbles.surface(
            bubbles.unit_cube()).vertices)


def test_vtk_field_file(reference, tmp_path):
    # A 3 x 2 x 2 STRUCTURED_POINTS file of v = (x, 2y, -z).
    lines = ["# vtk DataFile Version 3.0", "linear", "ASCII", "DATASET STRUCTURED_POINTS",
             "DIMENSIONS 3 2 2", "ORIGIN 0 0 0", "SPACING 1 1 1", "POINT_DATA 12",
             "VECTORS v double"]
    for k in range(2):
        for j in range(2):
            for i in range(3):
                lines.append(f"{i} {2 * j} {-k}")
    path = tmp_path / "f.vtk"
    path.write_text("\n".join(lines) + "\n")
    field = bubbles.read_vtk_field(str(path))
    assert isinstance(field, bubbles.GridField) and field.dims == [3, 2, 2]
    v, ok = field.sample(np.array([[1.5, 0.5, 0.25]]))
    assert not ok.any() and np.allclose(v, [[1.5, 1.0, -0.25]], atol=1e-14)
    for q in ([1.5, 0.5, 0.25], [0.1, 0.9, 0.7], [2.5, 0.0, 2.0]):
        ref = reference("vtk", str(path), *(float(x).hex() for x in q))
        v, ok = field.sample(np.array([q]))
        assert same_bits(v, ref["velocity"]) and ok[0] == ref["validity"][0]
    path.write_text("# vtk DataFile Version 3.0\nbad\nASCII\nDATASET NOTHING\n")
    with pytest.raises(bubbles.IoError, match="f.vtk"):
        bubbles.read_vtk_field(str(path))


def test_scene_runs_as_in_cpp(reference, source_dir):
    scene_file = str(source_dir / "data/scenes/fig07-split.json")
    scene = bubbles.load_scene(scene_file)
    assert scene.steps == 200 and scene.surface_options["depth"] == 2
    objects = bubbles.build_scene(scene)
    assert [o.name for o in objects.obstacles] == ["post"] and objects.seeds[0][0] == "split"
    sim = bubbles.make_simulation(objects)
    sim.run(100)
    ref = reference("scene", scene_file, 100)
    assert same_bits(sim.corners, ref["corners"]) and len(sim.events) == ref["events"][0]
    assert "split" in {e["kind"] for e in sim.events}
    again = bubbles.run_scene(scene_file, steps=100)
    assert same_bits(again.corners, sim.corners)
    batch = again.surfaces(**scene.surface_options)
    assert len(batch) == len(again.alive) and batch.adaptive == scene.surface_options["adaptive"]


def test_scene_errors_carry_the_cpp_message(reference, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"field": {"type": "analytic", "name": "uniform"},
                                "seeds": [{"type": "box", "centre": [0, 0, 0], "size": [1, -1, 1]}]}))
    with pytest.raises(bubbles.InvalidInput) as e:
        bubbles.load_scene(str(path))
    assert str(e.value) == reference.error("scene", str(path), 1)
    assert str(e.value).startswith(f"scene '{path}'")
    path.write_text("{ not json")
    with pytest.raises(bubbles.IoError) as e:
        bubbles.load_scene(str(path))
    assert str(e.value) == reference.error("scene", str(path), 1)


@pytest.mark.parametrize("name", ["image-appended-raw-zlib.vti", "struct-ascii.vts", "two.vtm"])
def test_vtk_xml_field_files_sample_as_in_cpp(reference, source_dir, name):
    path = str(source_dir / "tests/io/fixtures/vtk_xml" / name)
    field = bubbles.read_vtk_field(path)
    lo, hi = field.bounds
    rng = np.random.default_rng(5)
    for q in rng.uniform(lo, hi, size=(4, 3)):
        ref = reference("vtk", path, *(float(x).hex() for x in q))
        v, ok = field.sample(np.array([q]))
        assert same_bits(v, ref["velocity"]) and ok[0] == ref["validity"][0]


def test_plot3d_field_samples_as_in_cpp(reference, source_dir):
    grid, q = (str(source_dir / "data/real" / n) for n in ("combxyz.bin", "combq.bin"))
    field = bubbles.read_plot3d_field(grid, q)
    assert isinstance(field, bubbles.GridField) and len(field.dims) == 3
    lo, hi = field.bounds
    points = lo + (hi - lo) * np.array([[0.5, 0.5, 0.5], [0.3, 0.6, 0.4], [0.9, 0.1, 0.2]])
    velocity, validity = field.sample(points)
    assert (validity == 0).any()
    for p, v, ok in zip(points, velocity, validity):
        ref = reference("plot3d", grid, q, *(float(x).hex() for x in p))
        assert same_bits(v, ref["velocity"]) and ok == ref["validity"][0]
    cell = bubbles.seed_grid_cell(field, 3, 4, 5)
    assert bubbles.check_cell(cell).ok
    with pytest.raises(bubbles.IoError, match="nothing.bin"):
        bubbles.read_plot3d_field(str(source_dir / "nothing.bin"), q)


def _read_binary_ply_vertices(path):
    """The vertex properties of a binary little-endian PLY as a numpy structured array."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    assert header[1] == "format binary_little_endian 1.0", header[1]
    types = {"double": "<f8", "float": "<f4", "int": "<i4", "uint": "<u4", "uchar": "u1",
             "int64": "<i8", "uint8": "u1", "int32": "<i4", "float32": "<f4", "float64": "<f8"}
    fields, count, in_vertex = [], 0, False
    for line in header:
        words = line.split()
        if words[:2] == ["element", "vertex"]:
            count, in_vertex = int(words[2]), True
        elif words[:1] == ["element"]:
            in_vertex = False
        elif in_vertex and words[0] == "property":
            fields.append((words[2], types[words[1]]))
    return np.frombuffer(data, dtype=np.dtype(fields), count=count, offset=end)


def _fin_scene(tmp_path, source_dir):
    """A small blunt-fin scene (PLOT3D) coloured by Pressure, with Density written too."""
    real = source_dir / "data" / "real"
    scene = {
        "field": {"type": "plot3d", "grid": str(real / "bluntfinxyz.bin"),
                  "solution": str(real / "bluntfinq.bin")},
        "seeds": [{"type": "box", "name": "nose", "centre": [-1.0, 0.3, 0.3],
                   "size": [0.2, 0.2, 0.2]}],
        "integration": {"method": "rk4", "dt": 0.02, "steps": 12},
        "surface": {"depth": 1},
        "colour": {"array": "Pressure", "map": "coolwarm"},
        "output": {"formats": ["ply", "vtp"], "every": 4, "point_arrays": ["Density"],
                   "traces": {"streamlines": True}},
    }
    path = tmp_path / "fin.json"
    path.write_text(json.dumps(scene))
    return path


def test_run_scene_with_output_writes_the_files_bubbles_run_writes(tmp_path, source_dir):
    scene = _fin_scene(tmp_path, source_dir)
    sim = bubbles.run_scene(str(scene), output=tmp_path / "py")
    assert sim.step_index == 12
    exe = os.environ.get("BUBBLES_EXE")
    assert exe, "BUBBLES_EXE is not set: run the suite through ctest"
    subprocess.run([exe, "run", str(scene), "--out", str(tmp_path / "cli"), "--quiet"],
                   check=True, capture_output=True)
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == names
    assert "bubbles_00012.ply" in names and "bubbles.pvd" in names
    assert any(n.startswith("streamlines") for n in names), names
    for name in names:
        if name.startswith(".bubbles-lock"):
            continue
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    # A second run into the same directory replaces exactly the first run's files.
    (tmp_path / "py" / "mine.txt").write_text("a user's file")
    bubbles.run_scene(str(scene), steps=4, output=tmp_path / "py")
    assert (tmp_path / "py" / "mine.txt").read_text() == "a user's file"
    assert not (tmp_path / "py" / "bubbles_00012.ply").exists()


def test_scene_point_arrays_are_sampled_as_the_files_carry_them(tmp_path, source_dir):
    scene = _fin_scene(tmp_path, source_dir)
    objects = bubbles.build_scene(bubbles.load_scene(str(scene)))
    assert set(objects.point_arrays) >= {"Density", "StagnationEnergy", "Pressure"}
    bubbles.run_scene(str(scene), output=tmp_path / "out")
    # The file's own Pressure property (a float per vertex) against the sampling at its vertices.
    ply = _read_binary_ply_vertices(tmp_path / "out" / "bubbles_00012.ply")
    vertices = np.stack([ply["x"], ply["y"], ply["z"]], axis=1).astype(np.float64)
    pressure = objects.sample_point_array("Pressure", vertices)
    # One bubble at depth 1: 98 vertices uniform, more where adaptive subdivision refined it.
    assert pressure.shape == (vertices.shape[0],) and vertices.shape[0] >= 98
    assert np.all(np.isfinite(pressure))
    assert np.array_equal(pressure.astype(ply["Pressure"].dtype), ply["Pressure"])
    assert np.array_equal(objects.sample_point_array("Density", vertices).astype(
        ply["Density"].dtype), ply["Density"])
    far = objects.sample_point_array("Pressure", np.array([[100.0, 100.0, 100.0]]))
    assert np.isnan(far[0])
    with pytest.raises(bubbles.InvalidInput, match="no point array 'Vorticity'.*Pressure"):
        objects.sample_point_array("Vorticity", vertices)
    analytic = bubbles.build_scene(bubbles.load_scene(str(source_dir / "data" / "scenes" /
                                                          "fig13-vortical.json")))
    assert analytic.point_arrays == []
