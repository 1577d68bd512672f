"""Fields, seeds, obstacles and the Simulation against the C++ results; lifetimes; threads."""
import gc
import threading

import numpy as np
import pytest

import bubbles
from conftest import same_bits

POINTS = [(0.3, -1.2, 0.7), (2.0, 0.5, -0.25), (0.1, 0.05, 0.2)]


@pytest.mark.parametrize("name", ["uniform", "rankine", "abc", "hill", "potential_sphere",
                                  "stokes_sphere", "lorenz", "vortical", "burgers"])
def test_sample_is_bit_identical_to_cpp(reference, name):
    field = bubbles.analytic_field(name)
    velocity, validity = field.sample(np.array(POINTS))
    assert velocity.shape == (3, 3) and validity.dtype == np.uint8
    for i, p in enumerate(POINTS):
        ref = reference("sample", name, *(float(x).hex() for x in p))
        assert same_bits(velocity[i], ref["velocity"]) and validity[i] == ref["validity"][0]


def test_analytic_fields_by_name_and_parameters():
    assert bubbles.analytic_field_names() == [
        "uniform", "rotation", "linear", "saddle", "rankine", "burgers", "abc", "hill",
        "potential_sphere", "stokes_sphere", "lorenz", "vortical"]
    defaults = bubbles.analytic_field_defaults("uniform")
    assert defaults == {"velocity_x": 1.0, "velocity_y": 0.0, "velocity_z": 0.0}
    f = bubbles.analytic_field("uniform", velocity_y=2.5)
    assert isinstance(f, bubbles.AnalyticField) and f.name == "uniform"
    assert f.parameters["velocity_y"] == 2.5 and f.divergence_free
    v, ok = f.sample(np.zeros((4, 3)))
    assert np.array_equal(v, np.tile([1.0, 2.5, 0.0], (4, 1))) and not ok.any()
    lorenz = bubbles.analytic_field("lorenz")
    assert lorenz.divergence(np.zeros((2, 3))) == pytest.approx([-(10 + 1 + 8 / 3)] * 2)
    sphere = bubbles.analytic_field("potential_sphere", radius=2)
    _, validity = sphere.sample(np.array([[0.0, 0, 0], [3, 0, 0]]))
    assert bubbles.VALIDITY[validity[0]] == "inside_obstacle" and validity[1] == 0
    with pytest.raises(bubbles.InvalidInput, match="wobble"):
        bubbles.analytic_field("rankine", wobble=1)
    with pytest.raises(bubbles.InvalidInput, match="nonesuch"):
        bubbles.analytic_field("nonesuch")
    with pytest.raises(bubbles.InvalidInput, match=r"points: expected an array of shape \(n, 3\)"):
        f.sample(np.zeros((4, 2)))


def linear_grid(n=(5, 4, 3), spacing=(0.5, 0.25, 1.0), origin=(-1.0, 0.0, 2.0)):
    """Vectors of v = A p + b at the points of a uniform grid, (nk, nj, ni, 3)."""
    A = np.array([[0.1, -1.0, 0.2], [1.0, 0.3, 0.0], [0.0, 0.5, -0.4]])
    b = np.array([0.5, -0.2, 1.0])
    ni, nj, nk = n
    k, j, i = np.meshgrid(np.arange(nk), np.arange(nj), np.arange(ni), indexing="ij")
    pts = np.stack([i, j, k], axis=-1) * spacing + origin
    return pts, pts @ A.T + b, (A, b)


def test_grid_fields_reproduce_an_affine_field():
    pts, vec, (A, b) = linear_grid()
    uniform = bubbles.uniform_grid_field(vec, origin=(-1.0, 0.0, 2.0), spacing=(0.5, 0.25, 1.0))
    assert uniform.dims == [5, 4, 3] and isinstance(uniform, bubbles.GridField)
    flat = bubbles.uniform_grid_field(vec.reshape(-1, 3), (-1.0, 0.0, 2.0), (0.5, 0.25, 1.0),
                                      dims=(5, 4, 3))
    rect = bubbles.rectilinear_grid_field(-1 + 0.5 * np.arange(5), 0.25 * np.arange(4),
                                          2 + np.arange(3.0), vec)
    curv = bubbles.curvilinear_grid_field(pts, vec)
    rng = np.random.default_rng(3)
    q = rng.uniform([-1, 0, 2], [1, 0.75, 4], size=(50, 3))
    for f in (uniform, flat, rect, curv):
        v, ok = f.sample(q)
        assert not ok.any()
        assert np.abs(v - (q @ A.T + b)).max() < 1e-12
    _, ok = uniform.sample(np.array([[10.0, 0, 0]]))
    assert bubbles.VALIDITY[ok[0]] == "outside_domain"
    walled = bubbles.uniform_grid_field(vec, (-1.0, 0.0, 2.0), (0.5, 0.25, 1.0), wall_sides=["i-"])
    _, ok = walled.sample(np.array([[-1.5, 0.3, 3.0]]))
    assert bubbles.VALIDITY[ok[0]] == "inside_obstacle" and walled.has_walls
    with pytest.raises(bubbles.InvalidInput, match="wall_sides"):
        bubbles.uniform_grid_field(vec, (0, 0, 0), (1, 1, 1), wall_sides=["top"])
    with pytest.raises(bubbles.InvalidInput, match="dims"):
        bubbles.uniform_grid_field(vec.reshape(-1, 3), (0, 0, 0), (1, 1, 1))
    with pytest.raises(bubbles.InvalidInput):
        bubbles.uniform_grid_field(vec.reshape(-1, 3), (0, 0, 0), (1, 1, 1), dims=(5, 4, 4))


def test_grid_vectors_view_outlives_the_field():
    _, vec, _ = linear_grid()
    field = bubbles.uniform_grid_field(vec, (0, 0, 0), (1, 1, 1))
    view = field.vectors
    assert np.shares_memory(view, field.vectors) and not view.flags.writeable
    del field
    gc.collect()
    assert np.array_equal(view, vec.reshape(-1, 3))


def test_seeds_and_obstacles():
    box = bubbles.seed_box((1.0, 2.0, 3.0), (0.5, 0.4, 0.2))
    assert bubbles.bounding_volume(box) == pytest.approx(0.04)
    rake = bubbles.seed_rake((0, 0, 0), (1, 0, 0), [0.1, 0.2, 0.1])
    assert rake.shape == (3, 8, 3) and np.allclose(rake[1].mean(axis=0), [0.5, 0, 0])
    with pytest.raises(bubbles.InvalidInput, match="rotation"):
        bubbles.seed_box((0, 0, 0), (1, 1, 1), orientation=np.diag([1.0, 1.0, -1.0]))
    v, t = bubbles.icosphere((0, 0, 0), 0.5, 2)
    ball = bubbles.Obstacle("ball", v, t)
    assert ball.inside(np.array([[0.0, 0, 0], [1, 0, 0]])).tolist() == [True, False]
    d = ball.signed_distance(np.array([[2.0, 0, 0]]))
    assert 1.5 - 1e-12 <= d[0] <= 1.5 + 0.05
    c = ball.closest(np.array([[2.0, 0, 0]]))
    assert c["point"].shape == (1, 3) and c["normal"][0, 0] > 0.9
    assert ball.intersects_cell(bubbles.seed_box((0.6, 0, 0), (0.4, 0.4, 0.4)))
    with pytest.raises(bubbles.InvalidInput, match="obstacle 'open'"):
        bubbles.Obstacle("open", v, t[:-1])
    with pytest.raises(bubbles.InvalidInput, match="seed 'inside'"):
        bubbles.check_seed(bubbles.seed_box((0, 0, 0), (0.1, 0.1, 0.1)),
                           bubbles.analytic_field("uniform"), ball, "inside")


@pytest.mark.parametrize("point", [(0.9, 0.2, -0.1), (0.3, 0.1, 0.05), (0.1, 0.0, -0.5)])
def test_obstacle_queries_are_bit_identical_to_cpp(reference, point):
    ball = bubbles.Obstacle("ball", *bubbles.icosphere((0.1, 0, 0), 0.5, 2))
    ref = reference("obstacle", *(float(x).hex() for x in point))
    p = np.array([point])
    assert same_bits([ball.signed_distance(p)[0], ball.distance(p)[0], float(ball.inside(p)[0])],
                     ref["signed_distance"])
    c = ball.closest(p)
    assert same_bits(np.concatenate([c["point"], c["normal"]]), ref["closest"])
    assert c["triangle"][0] == ref["triangle"][0]


def population(threads=0):
    """The population of the reference program's 'simulation' command."""
    sim = bubbles.Simulation(bubbles.analytic_field("potential_sphere"), dt=0.05, threads=threads)
    sim.add_obstacle(bubbles.Obstacle("ball", *bubbles.icosphere((0, 0, 0), 1.05, 3)))
    for i, cell in enumerate(bubbles.seed_rake((-3, -0.4, 0), (-3, 0.4, 0), [0.3, 0.2, 0.3])):
        sim.add_seed(cell, f"rake{i}")
    sim.add_seed(bubbles.seed_box((-2.5, 0, 0.6), (0.4, 0.2, 0.3)), "box")
    return sim


def test_simulation_is_bit_identical_to_cpp(reference):
    sim = population()
    sim.run(80)
    ref = reference("simulation", 80)
    assert same_bits(sim.corners, ref["corners"]) and sim.corners.shape == (len(sim), 8, 3)
    assert same_bits(sim.volumes, ref["volumes"])
    assert np.array_equal(sim.parents, ref["parents"].astype(np.int64))
    assert len(sim.events) == ref["events"][0]
    # The default batch is adaptive: every bubble's vertices one after the other, as the
    # reference prints them; uniform depth on request.
    batch = sim.surfaces()
    assert batch.adaptive and batch.vertex_offsets[-1] == len(batch.vertices)
    assert same_bits(batch.vertices, ref["surfaces"])
    assert np.array_equal(batch.ids, sim.alive)
    uniform = sim.surfaces(adaptive=False)
    assert uniform.vertices.shape == (len(sim.alive), 386, 3)
    assert uniform.triangles.shape == (768, 3)


def test_simulation_state_and_events():
    sim = population()
    assert sim.step_index == 0 and sim.alive.tolist() == [0, 1, 2, 3]
    assert [e["kind"] for e in sim.events] == ["seed"] * 4
    sim.step()
    sim.run(79)
    assert sim.step_index == 80 and sim.time == pytest.approx(4.0)
    kinds = {e["kind"] for e in sim.events}
    assert "erode" in kinds or "split" in kinds  # the rake runs into the sphere
    e = sim.events[-1]
    assert set(e) == {"kind", "step", "time", "bubble", "children", "place", "detail"}
    assert sim.names[:4] == ["rake0", "rake1", "rake2", "box"]
    alive = sim.alive_mask
    assert np.array_equal(np.flatnonzero(alive), sim.alive)
    assert all((r == "alive") == a for r, a in zip(sim.end_reasons, alive))
    assert sim.total_volume == pytest.approx(sim.volumes[alive].sum(), rel=1e-12)
    assert np.all(sim.end_steps[alive] == -1)
    assert np.allclose(sim.relative_volumes, sim.volumes / sim.initial_volumes)


def test_simulation_thread_counts_and_python_threads_agree():
    one, two = population(threads=1), population(threads=2)
    one.run(60)
    two.run(60)
    assert same_bits(one.corners, two.corners)
    sims = [population() for _ in range(3)]
    threads = [threading.Thread(target=s.run, args=(60,)) for s in sims]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(same_bits(s.corners, one.corners) for s in sims)
    # A reader while another thread runs the same simulation sees whole steps only.
    shared = population()
    runner = threading.Thread(target=shared.run, args=(60,))
    runner.start()
    while runner.is_alive():
        assert shared.corners.shape[1:] == (8, 3) and len(shared.alive) >= 1
    runner.join()
    assert same_bits(shared.corners, one.corners)


def test_arrays_outlive_their_simulation():
    sim = population()
    sim.run(20)
    corners, batch, field = sim.corners, sim.surfaces(depth=1), sim.field
    expected = corners.copy(), batch.vertices.copy()
    del sim
    gc.collect()
    assert np.array_equal(corners, expected[0]) and np.array_equal(batch.vertices, expected[1])
    assert field.describe().startswith("potential_sphere")


def test_simulation_errors():
    field = bubbles.analytic_field("potential_sphere")
    with pytest.raises(bubbles.InvalidInput, match="dt"):
        bubbles.Simulation(field, dt=-1)
    with pytest.raises(bubbles.InvalidInput, match="method"):
        bubbles.Simulation(field, method="rk3")
    sim = bubbles.Simulation(field)
    with pytest.raises(bubbles.InvalidInput, match="seed 'core'"):
        sim.add_seed(bubbles.seed_box((0, 0, 0), (0.2, 0.2, 0.2)), "core")
    with pytest.raises(bubbles.InvalidInput, match="observer"):
        sim.surfaces(observer=print)
    v, t = bubbles.icosphere((0, 3, 0), 0.3, 1)
    sim.add_obstacle(bubbles.Obstacle("ball", v, t))
    with pytest.raises(bubbles.InvalidInput, match="ball"):
        sim.add_seed(bubbles.seed_box((0, 3, 0), (0.1, 0.1, 0.1)), "in-ball")


def test_a_field_view_outlives_its_simulation_and_field():
    _, vec, _ = linear_grid()
    sim = bubbles.Simulation(bubbles.uniform_grid_field(vec, (-1.0, 0.0, 2.0), (0.5, 0.25, 1.0)))
    sim.add_seed(bubbles.seed_box((0.0, 0.4, 3.0), (0.1, 0.1, 0.1)), "grid")
    sim.run(3)
    view = sim.field.vectors
    assert isinstance(sim.field, bubbles.GridField)
    del sim
    gc.collect()
    assert np.array_equal(view, vec.reshape(-1, 3)) and not view.flags.writeable


def test_a_grids_walls_are_an_obstacle_of_the_simulation(source_dir):
    grid, q = (str(source_dir / "data/real" / n) for n in ("bluntfinxyz.bin", "bluntfinq.bin"))
    field = bubbles.read_plot3d_field(grid, q)
    sim = bubbles.Simulation(field, dt=0.02)
    assert [o.name for o in sim.obstacles] == ["walls"]
    walls = sim.obstacles[0]
    assert walls.is_wall and walls.volume == 0.0
    # Inside the fin's flat part; in the flow beside it.
    assert walls.inside([[3.0, 0.25, 2.0], [3.0, 1.0, 2.0]]).tolist() == [True, False]
    assert not bubbles.Simulation(field, wall_obstacles=False).obstacles


def test_iblank_holes_are_walls_unless_turned_off():
    # A 6 x 6 x 3 grid with the 2 x 2 points at its centre blanked through its height: the hole is
    # the 3 x 3 cells with a blanked corner per layer, 12 side faces per layer between them and the
    # live cells, 2 layers.
    n = (6, 6, 3)
    vec = np.zeros((n[2], n[1], n[0], 3))
    vec[..., 0] = 1.0
    iblank = np.ones((n[2], n[1], n[0]), dtype=np.int32)
    iblank[:, 2:4, 2:4] = 0
    walled = bubbles.uniform_grid_field(vec, (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), iblank=iblank,
                                        wall_speed_fraction=0)
    assert walled.hole_face_count == 2 * 12
    assert not walled.has_walls  # no boundary walls: the hole's faces only
    sim = bubbles.Simulation(walled)
    assert [o.is_wall for o in sim.obstacles] == [True]
    open_hole = bubbles.uniform_grid_field(vec, (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), iblank=iblank,
                                           wall_speed_fraction=0, blanked_walls=False)
    assert open_hole.hole_face_count == 0
    assert bubbles.Simulation(open_hole).obstacles == []
