"""Adaptive surfaces (SurfaceOptions::adaptive, docs/adaptive-subdivision.md; the default) through
the module: bubbles.surface(), Simulation.surfaces(), adaptive=False for uniform depth,
Scene.surface_options and
write_surface of an adaptive Surface; against `bubbles surface --adaptive` bit for bit."""
import json
import os
import subprocess
from collections import Counter

import numpy as np
import pytest

import bubbles
from conftest import same_bits

# Cells that bend at depth 2 (refined by the defaults) and one that does not (the unit cube).
BENDING = [("thin", 3), ("sheared", 4), ("twisted", 2), ("needle", 5), ("slab", 7)]


def directed_edges(triangles):
    t = np.asarray(triangles, dtype=np.int64)
    return np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])


def assert_closed_and_conforming(vertices, triangles):
    """Every directed edge occurs once and its reverse once (closed, oriented, two-manifold and no
    T-junction: a hanging vertex would leave an edge without its reverse), every vertex is used,
    and V - E + F = 2."""
    edges = [tuple(e) for e in directed_edges(triangles)]
    count = Counter(edges)
    assert max(count.values()) == 1, "a directed edge occurs twice"
    missing = [e for e in count if (e[1], e[0]) not in count]
    assert not missing, "edges without their reverse (T-junction or hole): %s" % missing[:5]
    used = np.unique(np.asarray(triangles))
    assert np.array_equal(used, np.arange(len(vertices))), "unused or missing vertices"
    assert len(vertices) - len(edges) // 2 + len(triangles) == 2


def test_keywords_default_to_the_cpp_adaptive_options():
    cell = bubbles.random_cell("thin", 3)
    uniform = bubbles.surface(cell, adaptive=False)
    assert not uniform.adaptive and uniform.uniform_vertex_count == bubbles.vertex_count(2)
    explicit = bubbles.surface(cell, adaptive=False, max_triangles=0, adaptive_threshold_deg=20.0,
                               adaptive_rounds=3, adaptive_radial_iterations=400)
    assert same_bits(explicit.vertices, uniform.vertices)
    # Adaptive subdivision is the default, as in the library.
    default = bubbles.surface(cell)
    assert default.adaptive and len(default.triangles) > bubbles.triangle_count(2)
    a = bubbles.surface(cell, adaptive=True)
    assert same_bits(a.vertices, default.vertices)
    assert np.array_equal(a.triangles, default.triangles)
    b = bubbles.surface(cell, adaptive=True, max_triangles=0, adaptive_threshold_deg=20.0,
                        adaptive_rounds=3, adaptive_radial_iterations=400)
    assert same_bits(a.vertices, b.vertices) and np.array_equal(a.triangles, b.triangles)
    # Each keyword reaches the library.
    for kw in (dict(max_triangles=1000), dict(adaptive_threshold_deg=40.0),
               dict(adaptive_radial_iterations=20)):
        other = bubbles.surface(cell, adaptive=True, **kw)
        assert not (same_bits(other.vertices, a.vertices) and
                    np.array_equal(other.triangles, a.triangles)), kw


@pytest.mark.parametrize("kind,seed", BENDING)
def test_adaptive_surface_is_closed_conforming_valid_and_within_budget(kind, seed):
    cell = bubbles.random_cell(kind, seed)
    s = bubbles.surface(cell, adaptive=True)
    n0, m0 = bubbles.vertex_count(2), bubbles.triangle_count(2)
    assert s.adaptive and s.ok and "adaptive" in repr(s)
    assert s.vertices.shape[0] > n0 and s.vertices.shape[1] == 3
    assert m0 < len(s.triangles) <= 2 * m0, len(s.triangles)  # budget 0: twice the uniform count
    assert s.triangles.dtype == np.int32 and s.tex_coords.shape == (len(s.triangles), 3, 2)
    assert_closed_and_conforming(s.vertices, s.triangles)
    cls = s.vertex_class
    assert cls.shape == (len(s.vertices),)
    assert np.array_equal(cls[:n0], bubbles.topology(2).vertex_class) and np.all(cls[n0:] == 255)
    # Exactly contained in the cell's bounding volume and free of self-intersection (CGAL).
    assert bubbles.verify(s.vertices, s.triangles, cell).valid
    # The views: read-only, and the triangles keep their Surface alive.
    tris = s.triangles
    assert not tris.flags.writeable and not s.vertices.flags.writeable
    copy = np.array(tris)
    del s
    assert np.array_equal(tris, copy)


def test_explicit_budget_is_kept_and_a_flat_cell_stays_uniform():
    cell = bubbles.random_cell("sheared", 4)
    s = bubbles.surface(cell, adaptive=True, max_triangles=900)
    assert bubbles.triangle_count(2) < len(s.triangles) <= 900
    assert_closed_and_conforming(s.vertices, s.triangles)
    cube = bubbles.surface(bubbles.unit_cube(), adaptive=True)  # 18.4 deg: nothing above 20
    assert not cube.adaptive and cube.vertices.shape == (bubbles.vertex_count(2), 3)
    assert np.array_equal(cube.triangles, bubbles.topology(2).triangles)


@pytest.mark.parametrize("kwargs,match", [
    (dict(max_triangles=100), "max_triangles 100"),
    (dict(max_triangles=-1), "max_triangles -1"),
    (dict(max_triangles=10 ** 8), "max_triangles 100000000"),
    (dict(adaptive_threshold_deg=180.0), "angle_threshold_deg"),
    (dict(adaptive_threshold_deg=-1.0), "angle_threshold_deg"),
    (dict(adaptive_threshold_deg=float("nan")), "angle_threshold_deg"),
    (dict(adaptive_rounds=0), "rounds 0"),
    (dict(adaptive_rounds=9), "rounds 9"),
    (dict(adaptive_radial_iterations=-1), "radial_iterations -1"),
])
@pytest.mark.parametrize("enabled", [True, False])
def test_bad_adaptive_keywords_raise(kwargs, match, enabled):
    cell = bubbles.random_cell("thin", 3)
    with pytest.raises(bubbles.InvalidInput, match="adaptive keywords.*" + match):
        bubbles.surface(cell, adaptive=enabled, **kwargs)
    field = bubbles.analytic_field("rotation")
    sim = bubbles.Simulation(field, dt=0.05)
    sim.add_seed(bubbles.seed_box([1.0, 0.0, 0.0], [0.2, 0.2, 0.2]))
    with pytest.raises(ValueError, match=match):
        sim.surfaces(adaptive=enabled, **kwargs)


def test_depth_zero_stays_uniform():
    # The control mesh is not refined (geometry/surface.h): adaptive on or off, the same bubble.
    cell = bubbles.random_cell("thin", 3)
    on = bubbles.surface(cell, depth=0, adaptive=True)
    off = bubbles.surface(cell, depth=0, adaptive=False)
    assert not on.adaptive and on.vertices.shape == (bubbles.vertex_count(0), 3)
    assert same_bits(on.vertices, off.vertices)


def _cli():
    exe = os.environ.get("BUBBLES_EXE")
    assert exe, "BUBBLES_EXE is not set: run the suite through ctest"
    return exe


@pytest.mark.parametrize("kind,seed", [("thin", 3), ("twisted", 2)])
def test_adaptive_surface_equals_bubbles_surface_adaptive(tmp_path, kind, seed):
    cell = bubbles.random_cell(kind, seed)
    corners = " ".join(repr(float(x)) for x in cell.ravel())  # shortest round-trip decimals
    out = tmp_path / "cli.ply"
    subprocess.run([_cli(), "surface", "--cell", corners, "--adaptive", "--max-triangles", "1200",
                    "--adaptive-rounds", "4", "--out", str(out)], check=True, capture_output=True)
    cli = bubbles.read_mesh(str(out))
    s = bubbles.surface(cell, adaptive=True, max_triangles=1200, adaptive_rounds=4)
    assert s.adaptive and len(s.triangles) <= 1200
    assert same_bits(cli["vertices"], s.vertices)
    assert np.array_equal(cli["triangles"], s.triangles)
    # write_surface of the Surface writes the same mesh (the CLI adds colours).
    mine = tmp_path / "py.ply"
    bubbles.write_surface(str(mine), s)
    back = bubbles.read_mesh(str(mine))
    assert same_bits(back["vertices"], cli["vertices"])
    assert np.array_equal(back["triangles"], cli["triangles"])
    assert same_bits(back["normals"], cli["normals"])


def test_simulation_surfaces_adaptive_form():
    field = bubbles.analytic_field("rankine", core_radius=1.0)
    sim = bubbles.Simulation(field, dt=0.05)
    for i, kind in enumerate(["thin", "sheared", "convex"]):
        cell = bubbles.random_cell(kind, 10 + i) * 0.3 + np.array([1.0 + 0.5 * i, 0.0, 0.0])
        sim.add_seed(cell)
    sim.run(5)
    uniform = sim.surfaces(adaptive=False)
    assert not uniform.adaptive and uniform.vertex_offsets is None
    assert uniform.vertices.shape == (3, bubbles.vertex_count(2), 3)
    v, t = uniform.bubble(1)
    assert same_bits(v, uniform.vertices[1]) and np.array_equal(t, uniform.triangles)
    batch = sim.surfaces()  # the default: adaptive
    assert batch.adaptive and len(batch) == 3
    vo, to = batch.vertex_offsets, batch.triangle_offsets
    assert vo.shape == (4,) and to.shape == (4,) and vo[0] == 0 and to[0] == 0
    assert vo[-1] == len(batch.vertices) and to[-1] == len(batch.triangles)
    assert batch.tex_coords.shape == (len(batch.triangles), 3, 2)
    counts = np.diff(to)
    assert counts.max() > bubbles.triangle_count(2)  # at least one bubble was refined
    for i, bubble_id in enumerate(batch.ids):
        s = bubbles.surface(sim.corners[bubble_id], adaptive=True)
        v, t = batch.bubble(i)
        assert same_bits(v, s.vertices) and np.array_equal(t, s.triangles)
        assert same_bits(batch.tex_coords[to[i]:to[i + 1]], s.tex_coords)
        assert_closed_and_conforming(v, t)
    with pytest.raises(IndexError):
        batch.bubble(3)


def test_scene_surface_options_carry_adaptive(tmp_path, source_dir):
    scene = json.loads((source_dir / "data" / "scenes" / "grid-rankine.json").read_text())
    assert bubbles.load_scene(str(source_dir / "data" / "scenes" / "grid-rankine.json")) \
        .surface_options["adaptive"] is True  # the default
    scene["surface"]["adaptive"] = False
    path = tmp_path / "uniform.json"
    path.write_text(json.dumps(scene))
    assert bubbles.load_scene(str(path)).surface_options["adaptive"] is False
    scene["surface"]["adaptive"] = {"max_triangles": 1000, "rounds": 2,
                                    "angle_threshold_deg": 25, "radial_iterations": 50}
    path = tmp_path / "adaptive.json"
    path.write_text(json.dumps(scene))
    options = bubbles.load_scene(str(path)).surface_options
    assert options["adaptive"] is True and options["max_triangles"] == 1000
    assert options["adaptive_rounds"] == 2 and options["adaptive_threshold_deg"] == 25
    assert options["adaptive_radial_iterations"] == 50
    objects = bubbles.build_scene(bubbles.load_scene(str(path)))
    batch = bubbles.make_simulation(objects).surfaces(**objects.surface_options)
    assert batch.adaptive and np.diff(batch.triangle_offsets).max() <= 1000
