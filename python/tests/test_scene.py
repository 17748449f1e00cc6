"""Scenes from TOML and from the builder: the same bits, the same checks."""

import pathlib

import numpy as np
import pytest

import drape
from conftest import square_builder, strip_mesh


def test_toml_and_builder_give_identical_positions_after_100_steps(square_toml):
    from_file = drape.load_scene(square_toml)
    built = square_builder().build()
    assert from_file.vertex_count == built.vertex_count == 144
    a, b = from_file.step(100), built.step(100)
    assert from_file.steps == built.steps == 100
    assert a["contacts"] == b["contacts"]
    np.testing.assert_array_equal(from_file.positions, built.positions)
    np.testing.assert_array_equal(from_file.velocities, built.velocities)
    # Something happened: the free vertices fell and the pins stayed.
    assert from_file.positions[:, 1].min() < 1.0 - 0.5 * 9.81 * (100 / 1200) ** 2 * 0.5


def test_a_mesh_cloth_from_numpy_equals_the_same_mesh_from_an_obj_file(tmp_path):
    vertices, faces = strip_mesh()
    obj = tmp_path / "strip.obj"
    obj.write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in vertices.tolist()) +
                   "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces.tolist()))
    (tmp_path / "strip.toml").write_text(
        '[simulation]\nsubsteps = 20\n[[cloth]]\nmesh = "strip.obj"\nmass = 0.05\n[[cloth.pin]]\nvertices = [0, 6]\n')
    from_file = drape.load_scene(tmp_path / "strip.toml")
    b = drape.SceneBuilder("strip")
    b.simulation(substeps=20).cloth(vertices=vertices, faces=faces, mass=0.05, pins=[dict(vertices=np.array([0, 6]))])
    built = b.build()
    for sim in (from_file, built):
        sim.frame()
    np.testing.assert_array_equal(from_file.positions, built.positions)
    assert np.array_equal(built.positions[[0, 6]], vertices[[0, 6]])


def test_overrides_change_the_named_field_and_only_it(square_toml):
    base = drape.load_scene(square_toml)
    heavy = drape.load_scene(square_toml, overrides={"cloth[0].mass": 0.4, "simulation.frames": 3})
    assert heavy.frames == 3 and base.frames == 12
    np.testing.assert_allclose(heavy.masses.sum(), 0.4, rtol=1e-5)
    np.testing.assert_allclose(base.masses.sum(), 0.2, rtol=1e-5)
    built = square_builder().build(overrides={"cloth[0].mass": 0.4, "simulation.frames": 3})
    heavy.step(50), built.step(50)
    np.testing.assert_array_equal(heavy.positions, built.positions)


def test_builtin_scenes_load_by_name():
    names = dict(drape.builtin_scenes())
    assert "hanging" in names and names["hanging"]
    sim = drape.load_scene("hanging")
    assert sim.name == "hanging" and sim.vertex_count == 32 * 32


def test_threads_do_not_change_the_bits(square_toml):
    one, two = drape.load_scene(square_toml, threads=1), drape.load_scene(square_toml, threads=2)
    assert (one.threads, two.threads) == (1, 2)
    for _ in range(3):
        one.frame(), two.frame()
    np.testing.assert_array_equal(one.positions, two.positions)


def test_statistics_report_the_contacts_and_the_totals_keep_the_maxima(square_toml):
    sim = drape.load_scene(square_toml)
    stats = [sim.frame() for _ in range(12)]
    assert stats[-1]["frame"] == 12 and abs(stats[-1]["time"] - 12 / 30) < 1e-5
    assert max(s["contacts"] for s in stats) > 0, "the cloth reaches the sphere"
    assert all(s["still_inside"] == 0 for s in stats)
    assert sim.totals["max_contacts"] == max(s["contacts"] for s in stats)
    assert sim.totals["max_strain"] >= max(s["max_strain"] for s in stats)
    assert sim.stats == stats[-1]
    # The invariant the response keeps: no vertex inside the sphere.
    centre = np.array([0.0, 0.4, 0.0])
    assert np.linalg.norm(sim.positions - centre, axis=1).min() >= 0.3 - 1e-4


def test_the_scene_text_of_a_builder_loads_as_a_file(tmp_path):
    built = square_builder().build()
    path = tmp_path / "again.toml"
    path.write_text(built.scene_text)
    again = drape.load_scene(path)
    built.step(30), again.step(30)
    np.testing.assert_array_equal(built.positions, again.positions)


def test_an_override_can_mend_the_file_it_changes(tmp_path, square_toml):
    broken = tmp_path / "broken.toml"
    broken.write_text(square_toml.read_text().replace("mass = 0.2", "mass = -0.2"))
    with pytest.raises(ValueError, match=r"cloth\[0\].mass: expected a positive number of kilograms, got -0.2"):
        drape.load_scene(broken)
    mended = drape.load_scene(broken, overrides={"cloth[0].mass": 0.2})
    reference = drape.load_scene(square_toml)
    mended.step(40), reference.step(40)
    np.testing.assert_array_equal(mended.positions, reference.positions)


def test_override_paths_take_one_index_per_list(square_toml):
    with pytest.raises(ValueError, match=r"overrides: cloth\[0\]\[1\].mass: expected a field path such as cloth\[0\].mass"):
        drape.load_scene(square_toml, overrides={"cloth[0][1].mass": 0.3})
    sim = drape.load_scene(square_toml, overrides={"collider[0].pose.translation": [0.0, 0.2, 0.0], "forces.wind": None})
    assert "wind" not in sim.scene_text and "0.2" in sim.scene_text


def test_guaranteed_contact_from_the_builder_keeps_the_cloth_off_the_sphere_and_reports_its_rounds():
    b = square_builder(nx=10)
    b.contact(thickness=0.002)
    sim = b.build(threads=1)
    touched = 0
    for _ in range(12):
        sim.frame()
        stats = sim.stats
        assert stats["contact_rounds"] >= 1 and stats["contact_unsaved"] == 0
        touched = max(touched, stats["contacts"] + stats["contact_triangles_pushed"])
        r = np.linalg.norm(sim.positions - np.array([0.0, 0.4, 0.0], dtype=np.float32), axis=1)
        assert (r > 0.3).all(), "no vertex inside the sphere"
    assert touched > 0, "the cloth reached the sphere"
    assert "[contact]" in sim.scene_text


def test_guaranteed_contact_refuses_a_thickness_the_cloth_cannot_hold():
    b = square_builder(nx=10)
    b.contact(thickness=0.5)
    with pytest.raises(ValueError, match=r"contact\.thickness: expected at most"):
        b.build()


def test_a_held_vertex_driven_into_a_moving_collider_is_named_in_the_statistics():
    scene = pathlib.Path(__file__).parents[2] / "tests" / "scenes" / "held_vertex_in_a_rising_ball.toml"
    sim = drape.load_scene(str(scene), threads=1)
    sim.frame()
    assert sim.stats["contact_unsaved"] == 0 and sim.stats["contact_first_unsaved"] is None
    named = []
    for _ in range(4):
        sim.frame()
        if sim.stats["contact_unsaved"] > 0:
            named.append(sim.stats["contact_first_unsaved"])
    assert named, "the ball reaches the held middle vertex"
    assert all(n.endswith(' of cloth "sheet" and collider "ball"') and n.startswith("vertex ") for n in named), named
    # The totals keep the first, with its frame's time.
    assert sim.totals["contact_unsaved"] > 0 and sim.totals["contact_first_unsaved"] == named[0]
    assert 0.0 < sim.totals["contact_first_unsaved_time"] <= sim.stats["time"]
