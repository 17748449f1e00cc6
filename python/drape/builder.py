"""SceneBuilder: a scene described from Python with the scene file's
structure (scenes/README.md documents every field, its unit and default),
checked and built by the same loader as a TOML file.
"""

from __future__ import annotations

import copy
from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _drape


def _plain(value: Any) -> Any:
    """numpy arrays and scalars as lists and Python numbers; None kept."""
    if isinstance(value, np.ndarray) or isinstance(value, np.generic):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _fields(**fields: Any) -> Dict[str, Any]:
    return {k: _plain(v) for k, v in fields.items() if v is not None}


class SceneBuilder:
    """Builds a scene field by field; every keyword is the scene file's field
    of the same name (None: the default), so a builder and a TOML file that
    say the same thing give the same bits.

        b = drape.SceneBuilder("square")
        b.simulation(fps=30, substeps=40, frames=60)
        b.cloth(grid=dict(width=1.0, height=1.0, nx=16, ny=16), mass=0.2,
                pins=[dict(corners=["top-left", "top-right"])])
        b.collider("sphere", radius=0.3, pose=dict(translation=[0.5, -0.6, 0.5]))
        sim = b.build()

    Mesh cloths and mesh colliders take numpy arrays: vertices (N, 3)
    float32 [m] and faces (F, 3) int32 (counter-clockwise triangles).
    """

    def __init__(self, name: str = "scene", description: Optional[str] = None):
        self.name = name
        self.document: Dict[str, Any] = {}
        if description is not None:
            self.document["description"] = description
        self.meshes: Dict[str, tuple] = {}

    def _mesh(self, kind: str, vertices: Any, faces: Any) -> str:
        path = f"{kind}{len(self.meshes)}.obj"
        self.meshes[path] = (vertices, faces)
        return path

    def simulation(self, *, integrator: Optional[str] = None, fps: Optional[float] = None, substeps: Optional[int] = None,
                   frames: Optional[int] = None, max_stretch: Optional[float] = None, collision_passes: Optional[int] = None,
                   tolerance: Optional[float] = None, max_iterations: Optional[int] = None) -> "SceneBuilder":
        """[simulation]: integrator (explicit-euler | symplectic-euler | verlet | rk4 | backward-euler),
        fps [1/s], substeps per frame, frames, max_stretch (blow-up guard), collision_passes,
        tolerance and max_iterations (implicit solves)."""
        self.document.setdefault("simulation", {}).update(_fields(
            integrator=integrator, fps=fps, substeps=substeps, frames=frames, max_stretch=max_stretch,
            collision_passes=collision_passes, tolerance=tolerance, max_iterations=max_iterations))
        return self

    def forces(self, *, gravity: Optional[Sequence[float]] = None, drag: Optional[float] = None,
               wind: Optional[Sequence[float]] = None, aero: Optional[float] = None,
               air_density: Optional[float] = None) -> "SceneBuilder":
        """[forces]: gravity [m/s²], drag [1/s], wind [m/s], aero (dimensionless), air_density [kg/m³]."""
        self.document.setdefault("forces", {}).update(_fields(gravity=gravity, drag=drag, wind=wind, aero=aero, air_density=air_density))
        return self

    def cloth(self, *, grid: Optional[Dict[str, Any]] = None, vertices: Any = None, faces: Any = None,
              name: Optional[str] = None, mass: Optional[float] = None, density: Optional[float] = None,
              material: Optional[str] = None, stiffness: Optional[Dict[str, Any]] = None,
              damping: Optional[Dict[str, Any]] = None, velocity: Optional[Sequence[float]] = None,
              pins: Optional[Sequence[Dict[str, Any]]] = None) -> "SceneBuilder":
        """A [[cloth]]: a grid (width, height [m], nx, ny, origin, u, v) or a mesh
        (vertices, faces); mass [kg] or density [kg/m²]; material (cotton | silk |
        denim | jersey); stiffness {model, structural, shear, bend}; damping ratios;
        initial velocity [m/s]; pins, each a dict of the [[cloth.pin]] fields
        (vertices, grid, corners, box, keyframes, pivot)."""
        if (vertices is None) != (faces is None):
            raise ValueError("cloth: vertices and faces go together (a mesh cloth needs both)")
        mesh = self._mesh("cloth", vertices, faces) if vertices is not None else None
        self.document.setdefault("cloth", []).append(_fields(
            name=name, grid=grid, mesh=mesh, mass=mass, density=density, material=material,
            stiffness=stiffness, damping=damping, velocity=velocity, pin=pins))
        return self

    def collider(self, shape: str, *, vertices: Any = None, faces: Any = None, name: Optional[str] = None,
                 radius: Optional[float] = None, half_height: Optional[float] = None,
                 half_extents: Optional[Sequence[float]] = None, pose: Optional[Dict[str, Any]] = None,
                 velocity: Optional[Sequence[float]] = None, angular_velocity: Optional[Sequence[float]] = None,
                 keyframes: Optional[Sequence[Dict[str, Any]]] = None, response: Optional[str] = None,
                 mu: Optional[float] = None, thickness: Optional[float] = None) -> "SceneBuilder":
        """A [[collider]]: shape (sphere | plane | box | cylinder | capsule | mesh); radius,
        half_height, half_extents [m]; a closed mesh (vertices, faces) for shape "mesh";
        pose {translation [m], rotation [degrees, axis × angle]}; velocity [m/s],
        angular_velocity [degrees/s] or keyframes; response (stick | slide | friction),
        mu, thickness [m]."""
        if (vertices is None) != (faces is None):
            raise ValueError("collider: vertices and faces go together (a mesh collider needs both)")
        mesh = self._mesh("collider", vertices, faces) if vertices is not None else None
        self.document.setdefault("collider", []).append(_fields(
            name=name, shape=shape, radius=radius, half_height=half_height, half_extents=half_extents, mesh=mesh,
            pose=pose, velocity=velocity, angular_velocity=angular_velocity, keyframes=keyframes,
            response=response, mu=mu, thickness=thickness))
        return self

    def self_collision(self, *, enabled: Optional[bool] = True, radius: Optional[float] = None,
                       radius_factor: Optional[float] = None, exemption: Optional[str] = None,
                       response: Optional[str] = None, max_iterations: Optional[int] = None,
                       iterations: Optional[int] = None, velocity: Optional[str] = None,
                       restitution: Optional[float] = None) -> "SceneBuilder":
        """[self_collision] (marbles): radius [m] or radius_factor (× mean edge length),
        exemption, response (backup | separate), velocity (zero | bounce), restitution."""
        self.document["self_collision"] = _fields(
            enabled=enabled, radius=radius, radius_factor=radius_factor, exemption=exemption, response=response,
            max_iterations=max_iterations, iterations=iterations, velocity=velocity, restitution=restitution)
        return self

    def contact(self, *, mode: Optional[str] = "guaranteed", thickness: Optional[float] = None,
                friction: Optional[float] = None, max_rounds: Optional[int] = None,
                iterations: Optional[int] = None) -> "SceneBuilder":
        """[contact]: mode (easy | guaranteed; "guaranteed" here, since calling this asks for
        it, while a scene without the section is "easy"), thickness [m] kept between layers
        and outside colliders (default 1 mm), friction between layers (default 0.3),
        max_rounds of the fail-safe (default 8) and iterations of the proximity response
        (default 4)."""
        self.document["contact"] = _fields(mode=mode, thickness=thickness, friction=friction,
                                           max_rounds=max_rounds, iterations=iterations)
        return self

    def output(self, *, format: Optional[str] = None, dir: Optional[str] = None) -> "SceneBuilder":
        """[output]: format (obj | ply | glb) and dir (the CLI's, when scene_text is saved as a file;
        from Python, record() and drape.run take the folder)."""
        self.document.setdefault("output", {}).update(_fields(format=format, dir=dir))
        return self

    def copy(self) -> "SceneBuilder":
        """An independent copy (meshes shared: they are only read)."""
        other = SceneBuilder(self.name)
        other.document = copy.deepcopy(self.document)
        other.meshes = dict(self.meshes)
        return other

    def build(self, overrides: Optional[Dict[str, Any]] = None, threads: Optional[int] = None) -> "_drape.Simulation":
        """Checks the scene as a scene file is checked and returns a Simulation at time 0.
        overrides: {"cloth[0].mass": 0.3, ...} as for drape.load_scene. Raises
        ValueError with the loader's one-line message on bad input."""
        return _drape.build_scene(self.document, self.meshes, self.name, overrides, threads)
