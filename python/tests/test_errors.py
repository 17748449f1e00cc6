"""Bad input raises ValueError with one clear line; a blow-up raises
drape.SimulationError with where it happened; nothing crashes."""

import numpy as np
import pytest

import drape
from conftest import square_builder, strip_mesh


def mesh_scene(vertices, faces, **cloth):
    b = drape.SceneBuilder("bad")
    b.cloth(vertices=vertices, faces=faces, **cloth)
    return b.build()


def test_wrong_dtype():
    v, f = strip_mesh()
    with pytest.raises(ValueError, match=r"vertices: expected an \(N, 3\) float32 numpy array, got a \(14, 3\) float64 array \(convert with"):
        mesh_scene(v.astype(np.float64), f)
    with pytest.raises(ValueError, match=r"faces: expected an \(F, 3\) int32 numpy array, got a \(12, 3\) float32 array"):
        mesh_scene(v, f.astype(np.float32))


def test_wrong_shape():
    v, f = strip_mesh()
    with pytest.raises(ValueError, match=r"vertices: expected .* got a \(14, 2\) float32 array"):
        mesh_scene(v[:, :2].copy(), f)
    sim = square_builder().build()
    with pytest.raises(ValueError, match=r"positions: expected a \(144, 3\) float32 numpy array, got a \(143, 3\) float32 array"):
        sim.positions = np.zeros((143, 3), dtype=np.float32)
    with pytest.raises(ValueError, match=r"positions: expected a \(144, 3\) float32 numpy array, got list"):
        sim.positions = [[0.0, 0.0, 0.0]]


def test_nan():
    v, f = strip_mesh()
    v[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"vertices\[3\]: expected finite numbers, got \[.*NaN"):
        mesh_scene(v, f)
    sim = square_builder().build()
    bad = sim.positions.copy()
    bad[10, 0] = np.inf
    with pytest.raises(ValueError, match=r"positions\[10\]: expected finite numbers"):
        sim.positions = bad
    assert np.isfinite(sim.positions).all(), "nothing was copied in"
    with pytest.raises(ValueError, match=r"forces.gravity.*expected a finite number, got nan"):
        square_builder().forces(gravity=[0.0, float("nan"), 0.0]).build()


def test_out_of_range_face_index():
    v, f = strip_mesh()
    f[4, 2] = 14
    with pytest.raises(ValueError, match=r"faces\[4\]\[2\]: expected a vertex index from 0 to 13, got 14"):
        mesh_scene(v, f)
    f[4, 2] = -1
    with pytest.raises(ValueError, match=r"faces\[4\]\[2\]: expected a vertex index from 0 to 13, got -1"):
        mesh_scene(v, f)


def test_negative_mass_names_the_field_as_a_scene_file_would(square_toml):
    with pytest.raises(ValueError, match=r"^square.toml \(built in Python\):\d+:\d+: cloth\[0\].mass: expected a positive number of kilograms, got -1$"):
        square_builder().build(overrides={"cloth[0].mass": -1.0})
    with pytest.raises(ValueError, match=r"square.toml \(with overrides\):\d+:\d+: cloth\[0\].mass: expected a positive number of kilograms, got -0.5"):
        drape.load_scene(square_toml, overrides={"cloth[0].mass": -0.5})


def test_unknown_fields_scenes_and_files():
    with pytest.raises(ValueError, match=r"unknown field `colour`"):
        square_builder().build(overrides={"cloth[0].colour": "red"})
    with pytest.raises(ValueError, match=r"overrides: cloth\[3\].mass: the scene has 1 cloth entries"):
        square_builder().build(overrides={"cloth[3].mass": 1.0})
    with pytest.raises(ValueError, match=r"unknown scene `no-such-scene`"):
        drape.load_scene("no-such-scene")
    with pytest.raises(FileNotFoundError, match=r"missing.toml: cannot read the scene file"):
        drape.load_scene("missing.toml")


def test_control_input_is_checked():
    sim = square_builder().build()
    with pytest.raises(ValueError, match=r"vertices\[0\]: expected a vertex index from 0 to 143, got 144"):
        sim.control.hold([144], np.zeros((1, 3), dtype=np.float32))
    with pytest.raises(ValueError, match=r'no collider named "table" \(colliders: sphere0\)'):
        sim.control.move_collider("table", [0.0, 0.0, 0.0])
    sim.control.hold([0], np.zeros((1, 3), dtype=np.float32))  # vertex 0 is pinned
    with pytest.raises(ValueError, match=r"control: .*pinned"):
        sim.step()


def test_a_blow_up_raises_simulation_error_with_step_time_and_vertex():
    b = square_builder(nx=8)
    b.simulation(integrator="explicit-euler", substeps=1)
    b.document["cloth"][0]["stiffness"] = {"model": "per-spring", "structural": 5e4, "shear": 5e4, "bend": 5e4}
    sim = b.build()
    with pytest.raises(drape.SimulationError) as caught:
        for _ in range(200):
            sim.frame()
    e = caught.value
    good = b.build()  # the same run, to the last frame that passed the guard
    for _ in range(sim.frame_index):
        good.frame()
    assert good.frame_index == e.step and good.steps == e.step
    np.testing.assert_array_equal(sim.positions, good.positions)
    assert isinstance(e.step, int) and isinstance(e.vertex, int) and 0 <= e.vertex < 64
    assert e.time == pytest.approx((e.step + 1) / 30, rel=1e-4)
    assert f"simulation blew up at step {e.step}" in str(e) and "hint:" in str(e)
    with pytest.raises(drape.SimulationError, match="cannot go on"):
        sim.frame()
