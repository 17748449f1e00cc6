"""Batches: every task's folder equals a serial run's, bit for bit, even when
a worker is killed mid-run (the retried task resumes from its checkpoint)."""

import json
import os
import signal
import threading
import time
from pathlib import Path

import pytest

import drape
from drape import batch
from conftest import required, square_builder

VICTIM = 5


def variants(n):
    vs = [{"cloth[0].mass": round(0.1 + 0.01 * i, 3), "forces.wind": [0.2 * (i % 4), 0.0, 0.0]} for i in range(n)]
    # The task to kill runs longer, so that it is surely killed mid-run.
    vs[VICTIM]["simulation.frames"] = 600
    return vs


def outputs(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.name.startswith("frame_")}


def kill_mid_run(folder: Path) -> int:
    """Waits for the task's first checkpoint, then SIGKILLs its worker; returns the pid."""
    deadline = time.time() + 120
    while time.time() < deadline:
        if (folder / "checkpoint.drape").exists() and (folder / batch.TASK_FILE_NAME).exists():
            pid = json.loads((folder / batch.TASK_FILE_NAME).read_text())["attempts"][-1]["pid"]
            os.kill(pid, signal.SIGKILL)
            return pid
        time.sleep(0.005)
    pytest.fail("the task never wrote a checkpoint")


def check_against_serial(tmp_path: Path, scene, vs, results):
    for i, (v, r) in enumerate(zip(vs, results)):
        assert "error" not in r, r
        serial = drape.run(scene, tmp_path / "serial" / f"run_{i:04d}", overrides=v, checkpoint_every=3)
        assert outputs(Path(r["out"])) == outputs(Path(serial["out"])), f"task {i} differs from its serial run"
        assert len(outputs(Path(r["out"]))) == v.get("simulation.frames", 12) + 1


def run_with_a_kill(tmp_path, backend, n, **kw):
    scene = square_builder(nx=10)
    vs = variants(n)
    results = []
    worker = threading.Thread(target=lambda: results.extend(
        batch.run_batch(scene, vs, tmp_path / backend, checkpoint_every=3, backend=backend, progress=False, **kw)))
    worker.start()
    killed = kill_mid_run(tmp_path / backend / f"run_{VICTIM:04d}")
    worker.join()
    victim = results[VICTIM]
    assert victim["attempts"] == 2 and killed != os.getpid()
    assert victim["resumed_from"] is not None and 0 < victim["resumed_from"] < 600, "it went on from its checkpoint"
    check_against_serial(tmp_path, scene, vs, results)
    return results


def test_grid_makes_every_combination():
    g = batch.grid({"cloth[0].mass": [0.1, 0.2], "forces.wind": [[0, 0, 0], [1, 0, 0], [2, 0, 0]]})
    assert len(g) == 6 and {"cloth[0].mass": 0.2, "forces.wind": [2, 0, 0]} in g


def test_a_process_pool_batch_survives_a_killed_worker(tmp_path):
    run_with_a_kill(tmp_path, "process", 8, workers=2)


def test_a_ray_batch_of_16_survives_a_killed_worker(tmp_path):
    try:
        import ray
    except ImportError:
        required("ray (pip install ray)")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    try:
        results = run_with_a_kill(tmp_path, "ray", 16)
        assert sum(r["attempts"] for r in results) == 17, "only the killed task ran twice"
    finally:
        ray.shutdown()


def test_a_failing_task_is_reported_and_the_others_finish(tmp_path):
    vs = [{"cloth[0].mass": 0.1}, {"cloth[0].mass": -1.0}]
    results = batch.run_batch(square_builder(nx=6, frames=2), vs, tmp_path / "b", backend="process", workers=2, progress=False)
    assert "error" not in results[0] and results[0]["frames"] == 2
    assert "cloth[0].mass: expected a positive number of kilograms" in results[1]["error"]
