"""Python against the CLI, and batches on Ray against serial runs
(BENCHMARKS.md, "Python"). Run by bench/python.sh, which builds both in
release mode first.

1. Scene 1 of the peer benchmarks at 128² (1/12000 s steps), written to PLY
   frames: `drape run` against drape.run on the same TOML file, alternated,
   medians of --repeat runs.
2. Two simulations stepped in two Python threads (the GIL released)
   against one after the other.
3. 64 small scenes (a 16² square in wind onto a sphere, 2 s each): serial in
   one process, a process pool and Ray on all cores: scenes per minute; and
   Ray's overhead per task from 64 one-step tasks.
"""

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import drape
from drape import batch


def scene1(n: int) -> drape.SceneBuilder:
    b = drape.SceneBuilder("scene1", description="peer scene 1")
    b.simulation(integrator="symplectic-euler", fps=30, substeps=round((1 / 30) / ((1 / 6000) * min(1.0, 64 / n))))
    b.forces(gravity=[0.0, 0.0, -9.81], drag=0.2)
    z = 0.05 * 2 ** 0.5
    b.cloth(grid=dict(width=1.0, height=1.0, nx=n, ny=n, origin=[-0.5, -0.5, 0.0], u=[1.0, 0.0, 0.0], v=[0.0, 1.0, 0.0]),
            mass=1.0, stiffness=dict(model="per-spring", structural=1000.0, shear=1000.0, bend=250.0),
            damping=dict(structural=z, shear=z, bend=z), pins=[dict(corners=["i0j0", "iNj0"])])
    b.collider("sphere", radius=0.3, pose=dict(translation=[0.0, -0.35, -0.45]), response="slide")
    return b


def small() -> drape.SceneBuilder:
    b = drape.SceneBuilder("small")
    b.simulation(fps=30, substeps=40, frames=60)
    b.forces(wind=[1.0, 0.0, 0.0])
    b.cloth(grid=dict(width=1.0, height=1.0, nx=16, ny=16, origin=[-0.5, 1.0, 0.5], u=[1.0, 0.0, 0.0], v=[0.0, 0.0, -1.0]),
            mass=0.2, pins=[dict(corners=["i0j0", "iNj0"])])
    b.collider("sphere", radius=0.3, pose=dict(translation=[0.0, 0.4, 0.0]))
    return b


def python_vs_cli(cli: str, n: int, frames: int, repeat: int, threads: int, work: Path) -> None:
    toml = work / "scene1.toml"
    toml.write_text(scene1(n).build().scene_text)
    cli_t, py_t, same = [], [], True
    for _ in range(repeat):
        out = work / "cli"
        shutil.rmtree(out, ignore_errors=True)
        t = time.perf_counter()
        subprocess.run([cli, "run", str(toml), "--frames", str(frames), "--format", "ply", "--threads", str(threads), "--quiet", "--out", str(out)], check=True)
        cli_t.append(time.perf_counter() - t)
        out = work / "py"
        shutil.rmtree(out, ignore_errors=True)
        t = time.perf_counter()
        drape.run(toml, out, frames=frames, format="ply", checkpoint_every=0, threads=threads)
        py_t.append(time.perf_counter() - t)
        written = sorted((work / "py").glob("frame_*.ply"))
        same = same and len(written) == frames + 1 and all((work / "cli" / f.name).read_bytes() == f.read_bytes() for f in written)
    sim = drape.load_scene(toml)
    steps = frames * sim.substeps
    c, p = statistics.median(cli_t), statistics.median(py_t)
    print(f"scene 1 at {n}², {frames} frames x {sim.substeps} steps, {threads} threads, PLY frames, median of {repeat}:")
    print(f"  drape run (CLI): {c:.3f} s  ({steps * n * n / c:.3g} vertex-steps/s)")
    print(f"  drape.run (Python): {p:.3f} s  ({steps * n * n / p:.3g} vertex-steps/s)   Python / CLI = {p / c:.3f}; same files: {same}")


def two_threads(n: int, steps: int) -> None:
    """Two simulations stepped in two Python threads against one after the other."""
    import threading
    sims = [scene1(n).build(threads=1) for _ in range(4)]
    t = time.perf_counter()
    for s in sims[:2]:
        s.step(steps)
    serial = time.perf_counter() - t
    workers = [threading.Thread(target=s.step, args=(steps,)) for s in sims[2:]]
    t = time.perf_counter()
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    parallel = time.perf_counter() - t
    print(f"two scene-1 simulations at {n}², {steps} steps each, 1 solver thread each:")
    print(f"  one after the other {serial:.2f} s; in two Python threads {parallel:.2f} s: {serial / parallel:.2f}x")


def batches(count: int, work: Path) -> None:
    variants = [{"cloth[0].mass": 0.1 + 0.005 * i} for i in range(count)]
    t = time.perf_counter()
    for i, v in enumerate(variants):
        drape.run(small(), work / "serial" / f"run_{i:04d}", overrides=v, checkpoint_every=10, threads=1)
    serial = time.perf_counter() - t
    timings = {"serial (one process)": serial}
    import ray
    t = time.perf_counter()
    ray.init(include_dashboard=False, log_to_driver=False)
    started = time.perf_counter() - t
    for backend in ("process", "ray"):
        t = time.perf_counter()
        results = batch.run_batch(small(), variants, work / backend, checkpoint_every=10, backend=backend, progress=False)
        timings[backend] = time.perf_counter() - t
        assert all("error" not in r for r in results)
    print(f"{count} small scenes (16² cloth, 2 s = 2400 steps each; Ray started in {started:.2f} s before):")
    for name, t in timings.items():
        print(f"  {name}: {t:.2f} s, {60 * count / t:.1f} scenes/min")
    tiny = [{"simulation.frames": 1, "simulation.substeps": 1}] * count
    t = time.perf_counter()
    batch.run_batch(small(), tiny, work / "tiny", backend="ray", progress=False, checkpoint_every=0)
    wall = time.perf_counter() - t
    print(f"  Ray overhead: {count} one-step tasks in {wall:.2f} s: {1000 * wall / count:.1f} ms per task (Ray started)")
    ray.shutdown()


def main() -> None:
    a = argparse.ArgumentParser()
    a.add_argument("--cli", required=True)
    a.add_argument("--n", type=int, default=128)
    a.add_argument("--frames", type=int, default=10)
    a.add_argument("--repeat", type=int, default=3)
    a.add_argument("--threads", type=int, default=2)
    a.add_argument("--scenes", type=int, default=64)
    args = a.parse_args()
    with tempfile.TemporaryDirectory() as d:
        python_vs_cli(args.cli, args.n, args.frames, args.repeat, args.threads, Path(d))
        two_threads(64, 4000)
        batches(args.scenes, Path(d))


if __name__ == "__main__":
    sys.exit(main())
