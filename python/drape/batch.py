"""Batches of independent simulations: a list of scene variants (fields
overridden per run), each simulated into its own folder with checkpoints,
on Ray (a local `ray.init()` or a cluster by address, unchanged) or, without
Ray, on a local process pool.

A task whose worker dies is run again and resumes from its folder's last
checkpoint, so every output is the same bits as an uninterrupted serial run.

    from drape import batch
    variants = batch.grid({"cloth[0].mass": [0.1, 0.2], "forces.wind": [[0, 0, 0], [2, 0, 0]]})
    results = batch.run_batch("flag", variants, "out/sweep", frames=60)
"""

from __future__ import annotations

import concurrent.futures
import itertools
import json
import multiprocessing
import os
import socket
import sys
import time
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

from .builder import SceneBuilder
from .runs import SceneLike, run

TASK_FILE_NAME = "task.json"


def grid(axes: Dict[str, Sequence[Any]]) -> List[Dict[str, Any]]:
    """Every combination of the values of `axes` ({field path: values}), as override dicts."""
    keys = list(axes)
    return [dict(zip(keys, values)) for values in itertools.product(*(axes[k] for k in keys))]


def run_task(scene: SceneLike, overrides: Dict[str, Any], out: str, frames: Optional[int], format: Optional[str],
             checkpoint_every: int, threads: Optional[int]) -> Dict[str, Any]:
    """One variant into its folder; resumes from the folder's checkpoint if it has one.
    Writes task.json (pid, host, attempt start) first, so a batch can be watched."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    attempts = []
    task_file = folder / TASK_FILE_NAME
    if task_file.exists():
        try:
            attempts = json.loads(task_file.read_text()).get("attempts", [])
        except (ValueError, OSError):
            attempts = []
    attempts.append({"pid": os.getpid(), "host": socket.gethostname(), "started": time.time()})
    tmp = task_file.with_suffix(".json.tmp")
    tmp.write_text(json.dumps({"overrides": overrides, "attempts": attempts}))
    os.replace(tmp, task_file)
    summary = run(scene, folder, frames=frames, format=format, checkpoint_every=checkpoint_every, overrides=overrides, threads=threads)
    summary["attempts"] = len(attempts)
    summary["overrides"] = overrides
    return summary


class _Progress:
    """tqdm when installed, else a line per finished task on stderr."""

    def __init__(self, total: int, show: bool):
        self.total, self.done, self.failed, self.show = total, 0, 0, show
        self.simulated, self.start = 0.0, time.perf_counter()
        self.bar = None
        if show:
            try:
                from tqdm import tqdm
                self.bar = tqdm(total=total, unit="scene", file=sys.stderr)
            except ImportError:
                self.bar = None

    def finished(self, summary: Optional[Dict[str, Any]]) -> None:
        if summary is None:
            self.failed += 1
        else:
            self.done += 1
            self.simulated += summary["time"]
        rate = self.simulated / max(time.perf_counter() - self.start, 1e-9)
        if self.bar is not None:
            self.bar.set_postfix(failed=self.failed, sim_s_per_s=f"{rate:.3g}")
            self.bar.update(1)
        elif self.show:
            print(f"batch: {self.done + self.failed}/{self.total} done, {self.failed} failed, "
                  f"{rate:.3g} simulated s per wall s", file=sys.stderr)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_batch(scene: SceneLike, variants: Iterable[Dict[str, Any]], out: Union[str, "os.PathLike[str]"], *,
              frames: Optional[int] = None, format: Optional[str] = None, checkpoint_every: int = 10,
              threads: Optional[int] = 1, backend: str = "auto", address: Optional[str] = None,
              workers: Optional[int] = None, max_retries: int = 3, progress: bool = True) -> List[Dict[str, Any]]:
    """Runs every variant of `scene` (a scene file, built-in name or SceneBuilder;
    each variant an overrides dict) into out/run_0000, out/run_0001, ... and
    returns their summaries in order (see drape.run; a failed task's entry is
    {"out", "overrides", "error"}).

    backend: "ray" (a worker's death retries the task, up to max_retries, which
    resumes from its checkpoint), "process" (a local process pool; a broken pool
    is restarted and the unfinished tasks resumed, up to max_retries), or "auto"
    (Ray if it imports, else processes). address: a Ray cluster ("auto" or
    "ray://host:port"); by default a local Ray is started if none is running.
    threads: solver threads per task (1: one task per core; Ray reserves that
    many CPUs per task). workers: the process pool's size (default: the core
    count ÷ threads). On a cluster, `out` must be on a file system every node
    sees (a retried task may run on another node)."""
    variants = [dict(v) for v in variants]
    # Workers may start elsewhere: absolute paths (a cluster needs them on a shared file system).
    root = Path(out).resolve()
    root.mkdir(parents=True, exist_ok=True)
    if not isinstance(scene, SceneBuilder) and Path(scene).exists():
        scene = str(Path(scene).resolve())
    tasks = [(scene, v, str(root / f"run_{i:04d}"), frames, format, checkpoint_every, threads) for i, v in enumerate(variants)]
    if backend == "auto":
        try:
            import ray  # noqa: F401
            backend = "ray"
        except ImportError:
            backend = "process"
    bar = _Progress(len(tasks), progress)
    try:
        if backend == "ray":
            return _on_ray(tasks, bar, address, max_retries, threads or 1)
        if backend == "process":
            return _on_processes(tasks, bar, workers or max(1, (os.cpu_count() or 1) // (threads or 1)), max_retries)
        raise ValueError(f"backend: expected auto, ray or process, got {backend!r}")
    finally:
        bar.close()


def _failure(task: tuple, error: BaseException) -> Dict[str, Any]:
    return {"out": task[2], "overrides": task[1], "error": f"{type(error).__name__}: {error}"}


def _on_ray(tasks: List[tuple], bar: _Progress, address: Optional[str], max_retries: int, cpus: int) -> List[Dict[str, Any]]:
    import ray

    if not ray.is_initialized():
        ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
    # Retried on a worker's death only: a task that raises (bad input, a
    # blow-up) fails the same way every time.
    remote = ray.remote(num_cpus=cpus, max_retries=max_retries, retry_exceptions=False)(run_task)
    pending = {remote.remote(*t): i for i, t in enumerate(tasks)}
    results: List[Optional[Dict[str, Any]]] = [None] * len(tasks)
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1)
        for ref in ready:
            i = pending.pop(ref)
            try:
                results[i] = ray.get(ref)
                bar.finished(results[i])
            except Exception as e:  # the task's own error, or retries exhausted
                results[i] = _failure(tasks[i], e)
                bar.finished(None)
    return results  # type: ignore[return-value]


def _on_processes(tasks: List[tuple], bar: _Progress, workers: int, max_retries: int) -> List[Dict[str, Any]]:
    results: List[Optional[Dict[str, Any]]] = [None] * len(tasks)
    todo = list(range(len(tasks)))
    tries = 0
    while todo:
        broken = []
        # Spawned, not forked: a fork copies the solver's worker threads' locks, not the threads.
        context = multiprocessing.get_context("spawn")
        with concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            futures = {pool.submit(run_task, *tasks[i]): i for i in todo}
            for f in concurrent.futures.as_completed(futures):
                i = futures[f]
                try:
                    results[i] = f.result()
                    bar.finished(results[i])
                except concurrent.futures.process.BrokenProcessPool as e:
                    # A worker died: every unfinished task goes again, from its checkpoint.
                    broken.append((i, e))
                except Exception as e:
                    results[i] = _failure(tasks[i], e)
                    bar.finished(None)
        tries += 1
        todo = [i for i, _ in broken]
        if todo and tries > max_retries:
            for i, e in broken:
                results[i] = _failure(tasks[i], e)
                bar.finished(None)
            todo = []
    return results  # type: ignore[return-value]
