"""The Recording: each step's bubbles read back as the simulation had them, histories and the
traces built from them (their exact vertex layout, flow/traces.h)."""
import numpy as np
import pytest

import bubbles
from test_flow import population


def recorded(steps=60):
    sim = population()
    rec = bubbles.Recording()
    rec.record(sim)
    corners = [sim.corners.copy()]
    for _ in range(steps):
        sim.step()
        rec.record(sim)
        corners.append(sim.corners.copy())
    return sim, rec, corners


def test_each_step_reads_back_as_the_simulation_had_it():
    sim, rec, corners = recorded()
    assert len(rec) == 61
    total = 0
    for k in range(len(rec)):
        s = rec.step(k)
        assert s["step"] == k and s["time"] == pytest.approx(0.05 * k)
        assert np.all(np.diff(s["ids"]) > 0)
        # The cells are the corners the simulation held at that step, bit for bit.
        assert np.array_equal(s["cells"], corners[k][s["ids"]])
        total += len(s["ids"])
    assert rec.bubble_count == total
    last = rec.step(len(rec) - 1)
    assert np.array_equal(last["ids"], sim.alive)
    assert np.array_equal(last["relative_volume"], sim.relative_volumes[sim.alive])
    assert np.array_equal(last["parents"], sim.parents[sim.alive])
    with pytest.raises(bubbles.InvalidInput, match="already recorded"):
        rec.record(sim)
    with pytest.raises(bubbles.InvalidInput, match="no recorded step 61"):
        rec.step(61)


def test_history_and_traces_follow_the_corners():
    sim, rec, corners = recorded()
    b = int(sim.alive[0])
    h = rec.history(b)
    n = len(h["time"])
    assert h["corners"].shape == (n, 8, 3) and h["speed"].shape == (n, 8) and n >= 2
    born = int(sim.birth_steps[b])
    assert np.array_equal(h["corners"], np.stack([corners[k][b] for k in range(born, born + n)]))
    assert np.array_equal(rec.history(b, last=born + 2)["corners"], h["corners"][:3])
    lines = rec.streamlines(b)
    assert len(lines) == 8
    for c, line in enumerate(lines):
        assert line["corner"] == c and np.array_equal(line["positions"], h["corners"][:, c])
    ribbon = rec.stream_ribbon(b, 0, 1)
    assert ribbon["triangles"].shape == (2 * (n - 1), 3)
    assert np.array_equal(ribbon["positions"][0::2], h["corners"][:, 0])
    assert np.array_equal(ribbon["positions"][1::2], h["corners"][:, 1])
    tube = rec.stream_tube(b, 0, last=born + 4)
    assert tube["positions"].shape == (4 * 5, 3) and tube["triangles"].shape == (8 * 4, 3)
    with pytest.raises(bubbles.InvalidInput, match="hex edge"):
        rec.stream_ribbon(b, 0, 6)
    with pytest.raises(bubbles.InvalidInput, match="a trace needs at least 2"):
        rec.streamlines(10**6)
    assert len(rec.history(10**6)["time"]) == 0
