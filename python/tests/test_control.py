"""drape.Control: held vertices reach their targets, moved colliders push
the cloth, switched-off colliders let it through."""

import numpy as np
import pytest

import drape
from conftest import square_builder


def test_a_held_vertex_goes_in_a_straight_line_to_its_target_and_stays():
    sim = square_builder().build()
    v = 77
    start = sim.positions[v].copy()
    target = start + np.array([0.0, 0.3, 0.0], dtype=np.float32)
    sim.control.hold([v], target[None, :])
    assert sim.control.held == [v]
    sim.step(40)
    np.testing.assert_allclose(sim.positions[v], target, atol=1e-6)
    sim.frame()
    np.testing.assert_allclose(sim.positions[v], target, atol=1e-6)
    sim.control.release()
    sim.frame()
    assert np.linalg.norm(sim.positions[v] - target) > 1e-4, "free again: it falls"


def test_a_held_vertex_moves_by_equal_parts_over_the_steps_of_a_call():
    one_call, by_hand = square_builder().build(), square_builder().build()
    v = 70
    start = one_call.positions[v].copy()
    target = start + np.array([0.4, 0.0, 0.0], dtype=np.float32)
    one_call.control.hold([v], target[None, :])
    one_call.step(4)
    for k in range(1, 5):  # the same motion given a quarter at a time
        by_hand.control.hold([v], (start + (target - start) * (k / 4)).astype(np.float32)[None, :])
        by_hand.step(1)
    np.testing.assert_allclose(one_call.positions[v], target, atol=1e-6)
    np.testing.assert_allclose(one_call.positions, by_hand.positions, atol=1e-5)


def test_a_collider_moved_by_hand_pushes_the_cloth_and_one_switched_off_does_not():
    pushed, ghost, still = (square_builder().build() for _ in range(3))
    for sim in (pushed, ghost, still):
        for _ in range(8):
            sim.frame()
    # The sphere rises 20 cm over one frame into the draped cloth.
    for sim in (pushed, ghost):
        sim.control.move_collider(0, [0.0, 0.6, 0.0])
    ghost.control.enable_collider("sphere0", False)
    for sim in (pushed, ghost, still):
        sim.frame()
    centre = np.array([0.0, 0.6, 0.0])
    assert np.linalg.norm(pushed.positions - centre, axis=1).min() >= 0.3 - 1e-4
    assert np.linalg.norm(ghost.positions - centre, axis=1).min() < 0.25
    assert pushed.positions[:, 1].mean() > still.positions[:, 1].mean() + 0.01


def test_a_moved_collider_stays_where_it_was_put_until_released():
    sim, still = square_builder().build(), square_builder().build()
    for s in (sim, still):
        for _ in range(6):
            s.frame()
    sim.control.move_collider("sphere0", [0.0, 0.7, 0.0], rotation=[0.0, 90.0, 0.0])
    for _ in range(4):
        sim.frame()
        still.frame()
        # Held at the new place: nothing inside the sphere there.
        assert np.linalg.norm(sim.positions - np.array([0.0, 0.7, 0.0]), axis=1).min() >= 0.3 - 1e-4
    sim.control.release_collider(0)
    for _ in range(3):
        sim.frame()
    # Back at the scene's place: nothing inside the sphere at (0, 0.4, 0) either.
    assert np.linalg.norm(sim.positions - np.array([0.0, 0.4, 0.0]), axis=1).min() >= 0.3 - 1e-4
