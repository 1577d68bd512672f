"""Bubble surfaces, topology, verification, metrics and the Loop reference against the C++
results, bit for bit; zero-copy views and their lifetimes; errors; threads."""
import gc
import threading

import numpy as np
import pytest

import bubbles
from conftest import same_bits

CASES = [("convex", 1, 2, "curvature-weighted", 2, 0), ("concave", 5, 2, "curvature-weighted", 2, 3),
         ("twisted", 2, 3, "umbrella", 1, 0), ("thin", 9, 1, "none", 2, 0),
         ("concave", 11, 0, "curvature-weighted", 2, 0)]


@pytest.mark.parametrize("kind,seed,depth,fairing,iterations,final", CASES)
def test_surface_is_bit_identical_to_cpp(reference, kind, seed, depth, fairing, iterations, final):
    cell = bubbles.random_cell(kind, seed)
    s = bubbles.surface(cell, depth=depth, fairing=fairing, iterations_per_level=iterations,
                        final_iterations=final)
    ref = reference("surface", kind, seed, depth, fairing, iterations, final)
    # The default is adaptive: a refined surface has more vertices, the uniform ones first.
    assert s.uniform_vertex_count == bubbles.vertex_count(depth) and s.vertices.dtype == np.float64
    assert s.vertices.shape[0] == bubbles.vertex_count(depth) or s.adaptive
    assert same_bits(s.vertices, ref["vertices"])
    assert same_bits(s.kernel_point, ref["kernel_point"])
    assert s.status == ("ok" if ref["status"][0] == 0 else "must_break")


def test_surface_defaults_are_the_cpp_defaults(reference):
    cell = bubbles.random_cell("concave", 5)
    explicit = bubbles.surface(cell, depth=2, fairing="curvature-weighted", iterations_per_level=2,
                               final_iterations=0, finishing_pairs=2, finishing_lambda=0.5,
                               finishing_mu=-0.53, normalised_frame=True, radial_iterations=100,
                               radial_threshold_deg=10.0, radial_volume_weight=0.02, lambda_=0.5,
                               hibernate_face_centres=True, hard_rule="reflex-hex-edges",
                               containment_margin=1e-6)
    assert same_bits(bubbles.surface(cell).vertices, explicit.vertices)
    assert same_bits(explicit.vertices,
                     reference("surface", "concave", 5, 2, "curvature-weighted", 2, 0)["vertices"])
    # The options matter: another margin, finishing or operator gives another surface.
    paper = bubbles.surface(cell, finishing_pairs=0)
    assert not same_bits(paper.vertices, explicit.vertices)
    assert same_bits(paper.vertices, reference("surface", "concave", 5, 2, "curvature-weighted", 2, 0,
                                               0)["vertices"])
    assert not same_bits(bubbles.surface(cell, finishing_mu=-0.6).vertices, explicit.vertices)
    assert not same_bits(bubbles.surface(cell, normalised_frame=False).vertices, explicit.vertices)
    assert not same_bits(bubbles.surface(cell, radial_iterations=0).vertices, explicit.vertices)
    # Refinishing runs where the surface still bends above its threshold; 0 runs it anyway.
    refinished = bubbles.surface(cell, refinish_threshold_deg=0)
    assert refinished.stats["refinish_rounds"] == 1
    assert bubbles.surface(cell, refinish_rounds=0).stats["refinish_rounds"] == 0
    assert not same_bits(refinished.vertices,
                         bubbles.surface(cell, refinish_rounds=0).vertices)
    assert bubbles.verify(refinished.vertices, refinished.triangles, cell).valid
    # Under a volume floor of 0.99 every surface is pushed out again.
    pushed = bubbles.surface(cell, radial_volume_floor=0.99)
    assert pushed.stats["volume_floor"] == 1
    assert bubbles.surface(cell, radial_volume_floor=0).stats["volume_floor"] == 0
    assert not same_bits(pushed.vertices, explicit.vertices)
    assert bubbles.verify(pushed.vertices, pushed.triangles, cell).valid
    assert not same_bits(bubbles.surface(cell, radial_volume_floor=0.99,
                                         radial_volume_weight_floor=0.05).vertices,
                         pushed.vertices)
    assert not same_bits(bubbles.surface(cell, containment_margin=0.05).vertices, explicit.vertices)
    assert not same_bits(bubbles.surface(cell, lambda_=0.2, fairing="umbrella").vertices,
                         bubbles.surface(cell, fairing="umbrella").vertices)


def test_surface_arrays_and_topology():
    s = bubbles.surface(bubbles.random_cell("convex", 3), depth=2)
    t = bubbles.topology(2)
    assert s.triangles.shape == (bubbles.triangle_count(2), 3) == (768, 3)
    assert s.triangles.dtype == np.int32 and np.array_equal(s.triangles, t.triangles)
    assert s.triangles.min() == 0 and s.triangles.max() == 385
    cls = s.vertex_class
    assert cls.shape == (386,) and cls.dtype == np.uint8
    assert np.count_nonzero(cls == int(bubbles.VertexClass.corner)) == 8
    assert np.count_nonzero(cls == int(bubbles.VertexClass.face_centre)) == 6
    # A hex edge is 2 control edges, each split into 4 at depth 2: 7 vertices between its corners.
    assert np.count_nonzero(cls == int(bubbles.VertexClass.edge)) == 12 * 7
    assert s.tex_coords.shape == (768, 3, 2) and 0 <= s.tex_coords.min() and s.tex_coords.max() <= 1
    assert [lvl.n_vertices for lvl in t.levels] == [26, 98, 386]
    assert len(t.levels[0].triangles) == 48
    lvl = t.levels[1]
    assert lvl.ring_offsets[-1] == len(lvl.ring) and lvl.face_offsets[-1] == len(lvl.vertex_faces)
    assert np.array_equal(t.vertex_parents[:26], -np.ones((26, 2)))
    assert t.vertex_birth_level.max() == 2
    with pytest.raises(bubbles.InvalidInput, match="depth"):
        bubbles.topology(bubbles.MAX_DEPTH + 1)


def test_views_are_zero_copy_read_only_and_keep_their_owner_alive():
    cell = bubbles.random_cell("concave", 4)
    s = bubbles.surface(cell)
    a, b = s.vertices, s.vertices
    assert np.shares_memory(a, b) and not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    expected = a.copy()
    del s, b
    gc.collect()
    assert np.array_equal(a, expected)  # the view keeps the Surface (and its positions) alive
    t1, t2 = bubbles.topology(2).triangles, bubbles.surface(cell).triangles
    assert np.shares_memory(t1, t2) and not t1.flags.writeable


def test_observer_sees_every_pass():
    calls = []
    bubbles.surface(bubbles.random_cell("convex", 2), depth=2, iterations_per_level=2,
                    final_iterations=3,
                    observer=lambda level, p, positions: calls.append((level, p, positions.shape)))
    levels = [c[0] for c in calls]
    # Level 1 gets iterations_per_level passes; the finest at least those and the final ones
    # (and whatever finishing passes the library adds after them), in pass order.
    assert levels.count(1) == 2 and levels.count(2) >= 2 + 3 and levels == sorted(levels)
    finest = [p for lvl, p, _ in calls if lvl == 2]
    assert finest == list(range(len(finest)))
    assert all(shape == (bubbles.topology(2).levels[lvl].n_vertices, 3) for lvl, _, shape in calls)


def test_observer_errors_propagate():
    def fail(level, p, positions):
        raise KeyError("from the observer")
    with pytest.raises(KeyError, match="from the observer"):
        bubbles.surface(bubbles.unit_cube(), observer=fail)


def test_surface_errors_carry_the_cpp_message(reference):
    cell = bubbles.random_cell("convex", 1)
    with pytest.raises(bubbles.InvalidInput) as e:
        bubbles.surface(cell, depth=9)
    assert str(e.value) == reference.error("surface", "convex", 1, 9, "curvature-weighted", 2, 0)
    with pytest.raises(bubbles.InvalidInput) as e:
        bubbles.surface(cell, fairing="smooth")
    assert str(e.value) == reference.error("surface", "convex", 1, 2, "smooth", 2, 0)
    with pytest.raises(bubbles.InvalidInput, match="hard_rule"):
        bubbles.surface(cell, hard_rule="all")
    with pytest.raises(bubbles.InvalidInput, match="refinish_rounds"):
        bubbles.surface(cell, refinish_rounds=101)
    with pytest.raises(bubbles.InvalidInput, match="refinish_threshold_deg"):
        bubbles.surface(cell, refinish_threshold_deg=180)
    with pytest.raises(bubbles.InvalidInput, match="radial_volume_floor"):
        bubbles.surface(cell, radial_volume_floor=1.0)
    with pytest.raises(bubbles.InvalidInput, match="radial_volume_weight_floor"):
        bubbles.surface(cell, radial_volume_weight_floor=-1.0)
    with pytest.raises(bubbles.InvalidCell):
        bubbles.surface(bubbles.unit_cube()[[1, 0, 3, 2, 5, 4, 7, 6]])


def test_verify_reports_containment_and_offenders():
    cell = bubbles.random_cell("concave", 8)
    s = bubbles.surface(cell)
    r = bubbles.verify(s.vertices, s.triangles, cell)
    assert r.valid and r.contained and r.vertices == 386 and r.triangles == 768
    assert r.vertices_outside == 0 and len(r.outside_vertices) == 0 and r.verdict.startswith("valid")
    centre = s.kernel_point
    blown = centre + 1.2 * (s.vertices - centre)
    r = bubbles.verify(blown, s.triangles, cell, max_listed=5)
    assert not r.valid and 5 < r.vertices_outside < 386 and len(r.outside_vertices) == 5
    assert np.all(r.outside_vertices < 386) and r.triangles_crossing > 0
    control = bubbles.refined_control_positions(cell, 2)
    r = bubbles.verify(control, s.triangles, cell)
    # On the boundary up to rounding: never strictly inside, so never contained.
    assert r.vertices_on_boundary + r.vertices_outside > 0 and not r.contained
    # A surface folded through itself: two vertices swapped.
    folded = s.vertices.copy()
    folded[[100, 300]] = folded[[300, 100]]
    r = bubbles.verify(folded, s.triangles, cell)
    assert r.self_intersecting_pairs > 0 and r.intersecting_pairs.shape[1] == 2
    with pytest.raises(bubbles.InvalidInput, match="triangle 0 has vertex index"):
        bubbles.verify(s.vertices[:3], s.triangles, cell)


@pytest.mark.parametrize("kind,seed", [("convex", 1), ("concave", 5), ("twisted", 3)])
def test_metrics_are_bit_identical_to_cpp(reference, kind, seed):
    cell = bubbles.random_cell(kind, seed)
    s = bubbles.surface(cell, depth=2)
    m = bubbles.surface_metrics(s.vertices, s.triangles, cell)
    ref = reference("metrics", kind, seed, 2)
    assert same_bits([m.volume, m.bounding_volume, m.volume_ratio], ref["volume"])
    assert same_bits([*m.axes.extents, m.axes.aspect_ratio], ref["axes"])
    sm = m.smooth
    assert same_bits([sm.mean_dihedral_deg, sm.max_dihedral_deg, sm.p95_dihedral_deg, sm.willmore],
                     ref["smooth"])
    assert same_bits([bubbles.enclosed_volume(s.vertices, s.triangles)], ref["volume"][:1])
    assert same_bits([bubbles.smoothness(s.vertices, s.triangles).willmore], ref["smooth"][3:])
    assert bubbles.principal_axes(s.vertices, s.triangles).aspect_ratio == m.axes.aspect_ratio
    control = bubbles.refined_control_positions(cell, 2)
    h = bubbles.hausdorff_distance(s.vertices, s.triangles, control, bubbles.topology(2).triangles)
    assert same_bits([h], ref["hausdorff"]) and h > 0
    r = bubbles.verify(s.vertices, s.triangles, cell)
    assert [r.vertices, r.triangles, r.vertices_outside, r.vertices_on_boundary,
            r.triangles_crossing, r.self_intersecting_pairs, int(r.valid)] == list(ref["verify"])


def test_loop_reference_is_bit_identical_to_cpp(reference):
    cell = bubbles.random_cell("concave", 5)
    ref = reference("loop", "concave", 5, 2)
    assert same_bits(bubbles.opensubdiv_loop_positions(cell, 2), ref["opensubdiv"])
    assert same_bits(bubbles.opensubdiv_loop_limit(cell, 2), ref["opensubdiv_limit"])
    assert same_bits(bubbles.loop_positions(cell, 2), ref["loop"])
    assert same_bits(bubbles.loop_limit_positions(cell, 2), ref["loop_limit"])
    levels = bubbles.opensubdiv_loop_topology(2)
    assert [lvl["n_vertices"] for lvl in levels] == [26, 98, 386]
    assert levels[2]["triangles"].shape == (768, 3)


def test_spline_bubble_and_kernel_point():
    cell = bubbles.random_cell("concave", 5)
    v, t = bubbles.spline_bubble(cell, 3)
    assert v.shape == (6 * 4 ** 3 + 2, 3) and t.shape == (12 * 4 ** 3, 3)
    assert bubbles.enclosed_volume(v, t) > 0
    k = bubbles.kernel_point(cell)
    assert k is not None and bubbles.check_cell(cell).ok


def test_surfaces_from_threads_equal_serial_ones():
    cells = [bubbles.random_cell(kind, seed) for kind in bubbles.CELL_KINDS[:4] for seed in range(4)]
    serial = [bubbles.surface(c, depth=3).vertices for c in cells]
    results = [None] * len(cells)

    def work(i):
        results[i] = bubbles.surface(cells[i], depth=3).vertices
    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(cells))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert all(same_bits(a, b) for a, b in zip(serial, results))
