"""Type stubs of drape's native module. Units are SI: m, s, kg, N."""

import os
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
CHECKPOINT_FILE_NAME: str

_Path = Union[str, "os.PathLike[str]"]
_Points = npt.NDArray[np.float32]
_Stats = Dict[str, Union[int, float, str, None]]


class SimulationError(RuntimeError):
    """A step failed: the blow-up guard stopped it."""
    step: int
    """Index of the step that produced the bad state (0 = first)."""
    time: float
    """Simulated time at the end of that step [s]."""
    vertex: int
    cause: str
    hint: str


class Control:
    """Run-time inputs of a Simulation (its `control`), read at every call."""

    held: List[int]
    marbles: Optional[bool]
    """Cloth–cloth collisions forced on (True) or off (False); None: as the scene says."""

    def hold(self, vertices: Union[Sequence[int], npt.NDArray[np.integer]], targets: _Points) -> None:
        """Carries the vertices in a straight line to targets [m] ((k, 3) float32) over the next call, then holds them."""
    def release(self, vertices: Optional[Union[Sequence[int], npt.NDArray[np.integer]]] = None) -> None:
        """Lets the vertices go (all when None)."""
    def move_collider(self, collider: Union[int, str], translation: Sequence[float], rotation: Optional[Sequence[float]] = None) -> None:
        """Moves a collider to translation [m] and rotation (rotation vector, degrees) over the next call."""
    def release_collider(self, collider: Union[int, str]) -> None:
        """Gives a moved collider back to the scene's motion."""
    def enable_collider(self, collider: Union[int, str], enabled: bool) -> None:
        """Switches a collider on or off (off: the cloth passes through it)."""


class Simulation:
    """A scene's model, solver and state. positions/velocities are read-only
    (N, 3) float32 views without copying; assigning an array copies it in."""

    positions: _Points
    """Vertex positions [m]."""
    velocities: _Points
    """Vertex velocities [m/s]."""
    @property
    def control(self) -> Control: ...
    @property
    def stats(self) -> _Stats:
        """Statistics of the last step()/frame() call."""
    @property
    def totals(self) -> _Stats:
        """Totals over the frames so far (maxima, sums, the first unmet condition), as a checkpoint keeps them."""
    @property
    def time(self) -> float:
        """Simulated time [s]."""
    @property
    def steps(self) -> int: ...
    @property
    def frame_index(self) -> int: ...
    @property
    def frames(self) -> int:
        """The run's last frame."""
    @property
    def fps(self) -> float:
        """Output frames per second [1/s]."""
    @property
    def substeps(self) -> int: ...
    @property
    def dt(self) -> float:
        """Step length [s]."""
    @property
    def vertex_count(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def scene_text(self) -> str:
        """The scene file text the simulation was built from."""
    @property
    def threads(self) -> int: ...
    @property
    def model_fingerprint(self) -> int:
        """The fingerprint a checkpoint records of the model, solver settings and step."""
    @property
    def triangles(self) -> npt.NDArray[np.int32]: ...
    @property
    def rest_positions(self) -> _Points: ...
    @property
    def masses(self) -> npt.NDArray[np.float32]:
        """Vertex masses [kg]."""
    @property
    def out(self) -> Optional[Path]:
        """The run folder being written, if recording."""

    def step(self, n: int = 1) -> _Stats:
        """n steps of dt, GIL released. Raises SimulationError on a blow-up; refused while recording."""
    def frame(self) -> _Stats:
        """One output frame (substeps steps); written to the run folder when recording."""
    def energy(self) -> float:
        """Kinetic + gravitational + spring energy [J]."""
    def record(self, out: _Path, format: Optional[str] = None, frames: Optional[int] = None,
               checkpoint_every: int = 0, force: bool = False) -> None:
        """Writes frames (obj | ply | glb) and checkpoints into out, as `drape run`."""
    def checkpoint(self) -> Path:
        """Writes a checkpoint into the run folder now."""
    def finish(self) -> Path:
        """Ends the recording (writes the GLB); returns the folder."""


def load_scene(scene: _Path, overrides: Optional[Dict[str, Any]] = None, threads: Optional[int] = None) -> Simulation:
    """A scene file or built-in name; overrides {"cloth[0].mass": 0.3, ...}."""
def build_scene(document: Dict[str, Any], meshes: Dict[str, Tuple[_Points, npt.NDArray[np.integer]]],
                name: str = "scene", overrides: Optional[Dict[str, Any]] = None, threads: Optional[int] = None) -> Simulation:
    """A scene from a dict with the scene file's structure (see SceneBuilder)."""
def builtin_scenes() -> List[Tuple[str, str]]:
    """(name, description) of every built-in scene."""
def resume(out: _Path, frames: Optional[int] = None, threads: Optional[int] = None) -> Simulation:
    """The run in folder out, from its checkpoint, recording into out again."""
