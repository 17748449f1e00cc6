"""run(): a scene simulated into a run folder with checkpoints, resumed from
the last checkpoint when the folder already holds one (a crashed or killed
run goes on where it stopped, with the same bits)."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any, Dict, Optional, Union

from . import _drape
from ._drape import CHECKPOINT_FILE_NAME
from .builder import SceneBuilder

SceneLike = Union[str, "os.PathLike[str]", SceneBuilder]


def open_scene(scene: SceneLike, overrides: Optional[Dict[str, Any]] = None, threads: Optional[int] = None) -> "_drape.Simulation":
    """A Simulation of a scene file, built-in name or SceneBuilder, with overrides."""
    if isinstance(scene, SceneBuilder):
        return scene.build(overrides=overrides, threads=threads)
    return _drape.load_scene(scene, overrides, threads)


def run(scene: SceneLike, out: Union[str, "os.PathLike[str]"], *, frames: Optional[int] = None,
        format: Optional[str] = None, checkpoint_every: int = 10, overrides: Optional[Dict[str, Any]] = None,
        threads: Optional[int] = None) -> Dict[str, Any]:
    """Simulates `scene` into the folder `out` as `drape run` does (frames 0..=frames,
    format obj | ply | glb, a checkpoint every `checkpoint_every` frames and at the
    last). If `out` holds a checkpoint of the same scene (the same model fingerprint),
    the run resumes from it instead: the frames written are then the same bits as an
    uninterrupted run's; a checkpoint of another scene is refused. Ctrl-C writes a
    checkpoint after the frame in progress, then raises KeyboardInterrupt. Returns a summary:
    out, frames, resumed_from (the checkpoint's frame, or None), time [s],
    wall_seconds, totals (over the frames: see Simulation.totals)."""
    out = Path(out)
    start = time.perf_counter()
    resumed_from = None
    sim = open_scene(scene, overrides, threads)
    if (out / CHECKPOINT_FILE_NAME).exists():
        fresh, sim = sim, _drape.resume(out, frames, threads)
        if sim.model_fingerprint != fresh.model_fingerprint:
            raise ValueError(f"{out}: holds the checkpoint of another scene (or other overrides) than the one given; "
                             "use another folder, or remove it to start over")
        resumed_from = sim.frame_index
    else:
        sim.record(out, format=format, frames=frames, checkpoint_every=checkpoint_every)
    last = sim.frames
    try:
        while sim.frame_index < last:
            sim.frame()
    except KeyboardInterrupt:
        sim.checkpoint()
        raise
    sim.finish()
    return {
        "out": str(out),
        "frames": last,
        "resumed_from": resumed_from,
        "time": sim.time,
        "wall_seconds": time.perf_counter() - start,
        "totals": sim.totals,
    }
