"""drape: mass-spring cloth simulation, from Python.

Units are SI throughout: metres, seconds, kilograms, newtons.

    import drape
    sim = drape.load_scene("hanging")            # a scene file or a built-in name
    for _ in range(30):
        stats = sim.frame()                      # one output frame, GIL released
    sim.positions                                # (N, 3) float32, a view, no copy

Scenes can also be built in Python (drape.SceneBuilder, the scene file's
structure with numpy meshes), written to run folders with checkpoints
(Simulation.record, drape.run, drape.resume), and run in batches on Ray or a
local process pool (drape.batch).
"""

from ._drape import Control, Simulation, SimulationError, __version__, build_scene, builtin_scenes, load_scene, resume
from .builder import SceneBuilder
from .runs import run

__all__ = [
    "Control",
    "SceneBuilder",
    "Simulation",
    "SimulationError",
    "__version__",
    "build_scene",
    "builtin_scenes",
    "load_scene",
    "resume",
    "run",
]
