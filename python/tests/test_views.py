"""numpy views of the state: no copies, read-only, never dangling."""

import gc
import weakref

import numpy as np
import pytest

import drape
from conftest import square_builder


def address(a: np.ndarray) -> int:
    return a.__array_interface__["data"][0]


def test_views_share_one_buffer_across_calls_and_steps():
    sim = square_builder().build()
    p, v = sim.positions, sim.velocities
    assert p.shape == (144, 3) and p.dtype == np.float32 and v.dtype == np.float32
    before = p.copy()
    for n in (1, 2, 3):  # odd and even counts: the solver swaps its own buffers
        sim.step(n)
        assert address(sim.positions) == address(p)
        assert address(sim.velocities) == address(v)
    # The earlier view shows the new state in place.
    assert not np.array_equal(p, before)
    np.testing.assert_array_equal(p, sim.positions)
    assert p.base is not None and not p.flags.owndata


def test_views_are_read_only_and_assignment_copies_in():
    sim = square_builder().build()
    p = sim.positions
    with pytest.raises(ValueError):
        p[0, 0] = 1.0
    with pytest.raises(ValueError):
        p.flags.writeable = True
    moved = sim.positions + np.float32(0.25)
    sim.positions = moved
    np.testing.assert_array_equal(sim.positions, moved)
    assert address(sim.positions) == address(p)
    moved[:] = 0.0  # the simulation holds its own copy
    assert sim.positions[5, 1] != 0.0
    sim.velocities = np.ones((144, 3), dtype=np.float32)
    assert sim.velocities[7, 2] == 1.0


def test_a_view_keeps_the_simulation_alive_after_its_last_name_is_dropped():
    sim = square_builder().build()
    sim.step(20)
    expected = sim.positions.copy()
    view = sim.positions
    ref = weakref.ref(sim)
    del sim
    gc.collect()
    assert ref() is not None, "the view holds the simulation"
    np.testing.assert_array_equal(view, expected)
    del view
    gc.collect()
    assert ref() is None, "dropped with its last view"


def test_copies_of_the_model(square_toml):
    sim = drape.load_scene(square_toml)
    assert sim.triangles.shape == (2 * 11 * 11, 3) and sim.triangles.dtype == np.int32
    assert sim.rest_positions.shape == (144, 3)
    np.testing.assert_allclose(sim.masses.sum(), 0.2, rtol=1e-5)
    assert sim.dt == pytest.approx(1 / 1200)


def test_another_thread_gets_a_clear_error_while_the_simulation_steps():
    import threading
    b = square_builder(nx=48)
    b.simulation(substeps=400)
    sim = b.build(threads=1)
    view = sim.positions
    errors, done = [], threading.Event()

    def poke():
        while not done.is_set():
            try:
                sim.positions
            except RuntimeError as e:
                errors.append(str(e))
                return

    t = threading.Thread(target=poke)
    t.start()
    sim.step(1500)
    done.set()
    t.join()
    assert errors and "stepping in another thread" in errors[0]
    np.testing.assert_array_equal(view, sim.positions)
