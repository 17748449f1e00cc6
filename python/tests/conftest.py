"""Shared scenes for the Python tests: small, so the whole suite stays quick."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import drape

SQUARE_TOML = """
description = "a small square held at two corners, falling onto a sphere"
[simulation]
integrator = "symplectic-euler"
fps = 30
substeps = 40
frames = 12
[forces]
gravity = [0.0, -9.81, 0.0]
drag = 0.1
wind = [0.5, 0.0, 0.25]
[[cloth]]
grid = { width = 1.0, height = 1.0, nx = 12, ny = 12, origin = [-0.5, 1.0, 0.5], u = [1.0, 0.0, 0.0], v = [0.0, 0.0, -1.0] }
mass = 0.2
[[cloth.pin]]
corners = ["i0j0", "iNj0"]
[[collider]]
shape = "sphere"
radius = 0.3
pose = { translation = [0.0, 0.4, 0.0] }
response = "friction"
mu = 0.3
"""


def square_builder(nx: int = 12, frames: int = 12) -> drape.SceneBuilder:
    """The same scene as SQUARE_TOML, field by field."""
    b = drape.SceneBuilder("square", description="a small square held at two corners, falling onto a sphere")
    b.simulation(integrator="symplectic-euler", fps=30, substeps=40, frames=frames)
    b.forces(gravity=[0.0, -9.81, 0.0], drag=0.1, wind=[0.5, 0.0, 0.25])
    b.cloth(grid=dict(width=1.0, height=1.0, nx=nx, ny=nx, origin=[-0.5, 1.0, 0.5], u=[1.0, 0.0, 0.0], v=[0.0, 0.0, -1.0]),
            mass=0.2, pins=[dict(corners=["i0j0", "iNj0"])])
    b.collider("sphere", radius=0.3, pose=dict(translation=[0.0, 0.4, 0.0]), response="friction", mu=0.3)
    return b


def strip_mesh(n: int = 6):
    """A flat (n+1) x 2 strip of triangles in the x-z plane at height 1 m."""
    xs = np.linspace(-0.5, 0.5, n + 1, dtype=np.float32)
    top = np.stack([xs, np.full_like(xs, 1.0), np.zeros_like(xs)], axis=1)
    bottom = top + np.array([0.0, 0.0, 0.2], dtype=np.float32)
    vertices = np.concatenate([top, bottom]).astype(np.float32)
    faces = []
    for i in range(n):
        a, b, c, d = i, i + 1, n + 1 + i, n + 2 + i
        faces += [[a, c, b], [b, c, d]]
    return vertices, np.array(faces, dtype=np.int32)


@pytest.fixture
def square_toml(tmp_path: Path) -> Path:
    path = tmp_path / "square.toml"
    path.write_text(SQUARE_TOML)
    return path


def drape_cli():
    """The CLI built by `cargo test --workspace` (the README's test command
    builds it before these tests run), or None."""
    root = Path(__file__).resolve().parents[2]
    for profile in ("debug", "release"):
        exe = root / "target" / profile / "drape"
        if exe.exists():
            return exe
    return shutil.which("drape")


def required(what: str) -> None:
    """Skips, except under CI=true where the dependency must be there."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} is required under CI=true")
    pytest.skip(f"{what} is not available")
