"""Where an orthographic review camera looks and how much it sees, from a mesh's bounds,
and the turn about the vertical axis that every turntable, light and environment shares."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.errors import InputError

__all__ = ["FRAMES", "Framing", "frame_mesh", "sphere_framing", "yaw_rotation"]

#: ``head``: the whole mesh at any yaw; ``face``: the upper front of a head's bounds, where
#: a head's face lies (chin to hairline is about a third to nine tenths of its height).
FRAMES = ("face", "head")

_FACE_CENTRE = 0.6  # of the height, from the bottom
_FACE_HALF = 0.3  # of the height


def yaw_rotation(yaw_deg: float) -> np.ndarray:
    """Rotation by ``yaw_deg`` about +Y, right-handed: +Z turns towards +X."""
    yaw = np.radians(yaw_deg)
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


@dataclass(frozen=True)
class Framing:
    """The view's centre, half its height (model units) and the radius about the centre
    that holds the mesh at every yaw (sets the depth range)."""

    centre: np.ndarray
    half: float
    radius: float


def _radius(positions: np.ndarray, centre: np.ndarray) -> float:
    return float(np.linalg.norm(positions - centre, axis=1).max())


def frame_mesh(positions: np.ndarray, frame: str = "head", *, margin: float = 1.06) -> Framing:
    """Frame ``positions`` turning about the vertical axis through the centre of the bounds."""
    if frame not in FRAMES:
        raise InputError(f"unknown framing {frame!r}; expected one of {', '.join(FRAMES)}")
    positions = np.asarray(positions, dtype=np.float64)
    lo, hi = positions.min(axis=0), positions.max(axis=0)
    centre = (lo + hi) / 2
    height = float(hi[1] - lo[1])
    if frame == "head":
        across = float(np.hypot(*(positions[:, [0, 2]] - centre[[0, 2]]).T).max())
        half = max(height / 2, across) * margin
    else:
        centre = centre.copy()
        centre[1] = lo[1] + _FACE_CENTRE * height
        half = _FACE_HALF * height * margin
    return Framing(centre, half, _radius(positions, centre))


def sphere_framing(positions: np.ndarray, margin: float) -> Framing:
    """The sphere about the centre of the bounds that holds every vertex, times ``margin``."""
    positions = np.asarray(positions, dtype=np.float64)
    centre = positions.min(axis=0) / 2 + positions.max(axis=0) / 2
    radius = _radius(positions, centre)
    return Framing(centre, radius * margin, radius)
