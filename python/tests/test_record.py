"""Run folders: the CLI's files, checkpoints that resume bit for bit, from
Python and from `drape resume`."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

import drape
from conftest import drape_cli, required, square_builder


def files(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.name.startswith(("frame_", "animation"))}


@pytest.mark.parametrize("fmt", ["obj", "glb"])
def test_a_resumed_run_writes_the_bits_of_an_uninterrupted_one(tmp_path, fmt):
    whole = drape.run(square_builder(), tmp_path / "whole", format=fmt, checkpoint_every=4)
    assert whole["resumed_from"] is None and whole["frames"] == 12
    # Stop after frame 5 (a checkpoint at 4 and one written by hand at 5)...
    sim = square_builder().build()
    sim.record(tmp_path / "cut", format=fmt, checkpoint_every=4)
    for _ in range(5):
        sim.frame()
    sim.checkpoint()
    del sim
    # ...and go on in a new simulation.
    again = drape.run(square_builder(), tmp_path / "cut", format=fmt, checkpoint_every=4)
    assert again["resumed_from"] == 5
    assert files(tmp_path / "cut") == files(tmp_path / "whole")
    assert len(files(tmp_path / "whole")) == (13 if fmt == "obj" else 1)
    assert again["totals"] == whole["totals"]


def test_python_writes_what_the_cli_writes_and_each_resumes_the_other(tmp_path, square_toml):
    exe = drape_cli()
    if exe is None:
        required("the drape CLI (cargo build -p drape-cli)")
    subprocess.run([exe, "run", square_toml, "--out", tmp_path / "cli", "--checkpoint-every", "4", "--quiet"], check=True)
    drape.run(square_toml, tmp_path / "py", checkpoint_every=4)
    assert files(tmp_path / "py") == files(tmp_path / "cli")
    # A Python run folder stopped at frame 8, continued by the CLI.
    sim = drape.load_scene(square_toml)
    sim.record(tmp_path / "mixed", checkpoint_every=4)
    for _ in range(8):
        sim.frame()
    del sim
    subprocess.run([exe, "resume", tmp_path / "mixed", "--quiet"], check=True)
    assert files(tmp_path / "mixed") == files(tmp_path / "cli")
    # And a CLI folder extended from Python, as the CLI extends it.
    import shutil
    shutil.copytree(tmp_path / "cli", tmp_path / "cli-extended")
    subprocess.run([exe, "resume", tmp_path / "cli-extended", "--frames", "15", "--quiet"], check=True)
    more = drape.resume(tmp_path / "cli", frames=15)
    assert more.frame_index == 12 and more.frames == 15
    while more.frame_index < 15:
        more.frame()
    more.finish()
    assert more.frames == 15
    assert files(tmp_path / "cli") == files(tmp_path / "cli-extended")
    assert "frame_0015.obj" in files(tmp_path / "cli")


def test_run_refuses_to_resume_another_scenes_checkpoint_and_step_is_refused_while_recording(tmp_path):
    drape.run(square_builder(frames=3), tmp_path / "r", checkpoint_every=1)
    with pytest.raises(ValueError, match=r"holds the checkpoint of another scene"):
        drape.run(square_builder(frames=3), tmp_path / "r", overrides={"cloth[0].mass": 0.3})
    again = drape.run(square_builder(frames=3), tmp_path / "r", checkpoint_every=1)
    assert again["resumed_from"] == 3, "a finished run of the same scene is simply returned"
    sim = square_builder().build()
    sim.record(tmp_path / "s")
    with pytest.raises(ValueError, match=r"step\(\): a recorded run advances by frame\(\)"):
        sim.step(3)
    with pytest.raises(ValueError, match=r"frames=1: the checkpoint in .* is at frame 3 already"):
        drape.resume(tmp_path / "r", frames=1)


def test_record_refuses_a_folder_with_another_runs_checkpoint(tmp_path):
    drape.run(square_builder(frames=2), tmp_path / "r", checkpoint_every=1)
    sim = square_builder().build()
    with pytest.raises(ValueError, match=r"holds the checkpoint of an earlier run: continue it with drape.resume"):
        sim.record(tmp_path / "r")
    sim.record(tmp_path / "r", force=True)
    with pytest.raises(FileNotFoundError, match="no checkpoint to resume from"):
        drape.resume(tmp_path / "nothing")


def test_a_blow_up_while_recording_leaves_no_files(tmp_path):
    b = square_builder(nx=8)
    b.simulation(integrator="explicit-euler", substeps=1)
    b.document["cloth"][0]["stiffness"] = {"model": "per-spring", "structural": 5e4, "shear": 5e4, "bend": 5e4}
    sim = b.build()
    sim.record(tmp_path / "boom", checkpoint_every=1)
    with pytest.raises(drape.SimulationError):
        for _ in range(200):
            sim.frame()
    assert not (tmp_path / "boom").exists(), "the files and the folder the run made are removed"
