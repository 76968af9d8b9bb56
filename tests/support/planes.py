"""A flat square head for autorig tests: the 40 x 40 grid of support.grids over UV tile
1001, whose shapes squeeze strips of it by known amounts, as a Head and as a folder of
OBJ files."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from support.grids import grid, grid_head

from facerig.heads import Head

#: Grid cells a side: strips bounded at multiples of 1/40 of the UV square lie on grid lines.
N = 40
#: A shape: the deformed positions (Vx3) of the grid's neutral positions.
Move = Callable[[np.ndarray], np.ndarray]


def squeeze(start: float, stop: float, ratio: float, axis: int = 0) -> Move:
    """Skin between ``start`` and ``stop`` (UV units) along ``axis`` shortened to ``ratio``
    of its length, the skin beyond moved rigidly with it: compression ``-ln ratio``
    there, none elsewhere."""
    def move(points: np.ndarray) -> np.ndarray:
        out = points.copy()
        at = np.clip(points[:, axis] / N, start, stop) - start
        out[:, axis] -= (1.0 - ratio) * at * N
        return out

    return move


def plane_head(shapes: dict[str, Move]) -> Head:
    """The grid as a Head with ``shapes``."""
    return grid_head(shapes, n=N)


def _obj(points: np.ndarray, faces: np.ndarray) -> str:
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in points]
    lines += [f"vt {x / N:.9g} {y / N:.9g}" for x, y, _ in grid(N)[0]]
    lines += [f"f {a}/{a} {b}/{b} {c}/{c}" for a, b, c in faces + 1]
    return "\n".join(lines) + "\n"


def write_plane(folder: Path, shapes: dict[str, Move]) -> Path:
    """The grid head as a folder of OBJ files: ``neutral.obj`` and one per shape."""
    folder.mkdir(parents=True, exist_ok=True)
    points, faces = grid(N)
    (folder / "neutral.obj").write_text(_obj(points, faces))
    for name, move in shapes.items():
        (folder / f"{name}.obj").write_text(_obj(move(points), faces))
    return folder
