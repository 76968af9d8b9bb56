"""Image-based diffuse lighting: a lat-long HDR environment as nine spherical-harmonic
irradiance coefficients, evaluated per fragment with the normal-mapped normal.

Ramamoorthi, R. and Hanrahan, P. (2001). "An Efficient Representation for Irradiance
Environment Maps". Proceedings of SIGGRAPH 2001, pp. 497-500. The radiance is projected
onto the real spherical harmonics of order 0 to 2 (their eq. 10: each texel weighted by its
solid angle, ``cos(latitude) * dtheta * dphi``), and the irradiance ``E(n)`` is their
eq. 12, the quadratic form ``(n, 1)^T M (n, 1)`` with one symmetric 4x4 ``M`` per colour
channel. Order 2 holds the clamped cosine within a few percent for real environments; a
single small bright source rings up to about 9 % of its peak (below zero behind it, which
is clamped).

**Convention** (the map as seen from inside the sphere, as DCC tools show it): +Y is up,
row 0 is the zenith; the map's centre (``u = 0.5``, the middle row) lies towards +Z,
behind the camera, so the middle of the map lights a face looking at the camera at yaw 0;
``u`` grows to the right of someone looking at the centre: ``u = 0.75`` lies towards -X
(the camera's left), ``u = 0.25`` towards +X, the left and right edges towards -Z (the
backdrop behind the head). A rotation turns the environment right-handed about +Y (+Z
towards +X), the same sense as a turntable's yaw.

Files are read through :mod:`facerig.io.images` (OpenImageIO) as linear light, with no
sRGB decode: ``.exr`` or ``.hdr``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.review.framing import yaw_rotation

__all__ = [
    "ENVIRONMENT_SUFFIXES", "Environment", "check_environment", "directions",
    "irradiance", "irradiance_matrices", "load_environment", "radiance_coefficients",
    "rotation4",
]

ENVIRONMENT_SUFFIXES = (".exr", ".hdr")

# eq. 13's constants
_C1, _C2, _C3, _C4, _C5 = 0.429043, 0.511664, 0.743125, 0.886227, 0.247708


def directions(height: int, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit directions (HxWx3) of each texel centre of a lat-long map in the module's
    convention, and each texel's solid angle (H, a row's texels share it)."""
    latitude = np.pi / 2 - (np.arange(height) + 0.5) * np.pi / height
    phi = ((np.arange(width) + 0.5) / width - 0.5) * 2 * np.pi  # 0 at the centre, +Z
    cos_lat = np.cos(latitude)[:, None]
    vectors = np.stack(np.broadcast_arrays(-np.sin(phi)[None, :] * cos_lat,
                                           np.sin(latitude)[:, None],
                                           np.cos(phi)[None, :] * cos_lat), axis=-1)
    solid_angle = np.cos(latitude) * (np.pi / height) * (2 * np.pi / width)
    return vectors, solid_angle


def _basis(vectors: np.ndarray) -> np.ndarray:
    """The nine real spherical harmonics Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22 of
    unit ``vectors`` (...x3), stacked last."""
    x, y, z = vectors[..., 0], vectors[..., 1], vectors[..., 2]
    return np.stack([np.full_like(x, 0.282095), 0.488603 * y, 0.488603 * z, 0.488603 * x,
                     1.092548 * x * y, 1.092548 * y * z, 0.315392 * (3 * z * z - 1),
                     1.092548 * x * z, 0.546274 * (x * x - y * y)], axis=-1)


def radiance_coefficients(image: np.ndarray) -> np.ndarray:
    """The 9 x C coefficients ``L_lm`` of a lat-long radiance map (HxWxC, linear)."""
    image = np.asarray(image, dtype=np.float64)
    vectors, solid_angle = directions(*image.shape[:2])
    weighted = _basis(vectors) * solid_angle[:, None, None]  # H x W x 9
    return np.einsum("hwk,hwc->kc", weighted, image)


def irradiance_matrices(coefficients: np.ndarray) -> np.ndarray:
    """Eq. 12's symmetric 4x4 matrix per channel (C x 4 x 4) from 9 x C coefficients."""
    l00, l1m1, l10, l11, l2m2, l2m1, l20, l21, l22 = np.asarray(coefficients, np.float64)
    rows = [[_C1 * l22, _C1 * l2m2, _C1 * l21, _C2 * l11],
            [_C1 * l2m2, -_C1 * l22, _C1 * l2m1, _C2 * l1m1],
            [_C1 * l21, _C1 * l2m1, _C3 * l20, _C2 * l10],
            [_C2 * l11, _C2 * l1m1, _C2 * l10, _C4 * l00 - _C5 * l20]]
    return np.moveaxis(np.array(rows), -1, 0)


def irradiance(matrices: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Irradiance (...xC, clamped at 0) at unit ``normals`` (...x3): what the shader computes."""
    n = np.concatenate([normals, np.ones(normals.shape[:-1] + (1,))], axis=-1)
    return np.clip(np.einsum("...i,cij,...j->...c", n, matrices, n), 0.0, None)


def rotation4(rotation: np.ndarray) -> np.ndarray:
    """A 3x3 rotation as the 4x4 that acts on ``(n, 1)``."""
    out = np.eye(4)
    out[:3, :3] = rotation
    return out


@dataclass(frozen=True)
class Environment:
    """A lat-long environment's irradiance: C x 4 x 4 matrices (C = 3, linear RGB), in the
    frame where the map's centre lies towards +Z; ``source`` names the file."""

    matrices: np.ndarray
    source: str = ""

    def turned(self, rotation: np.ndarray) -> Environment:
        """The environment turned by a 3x3 ``rotation``: light that came from ``d`` comes
        from ``rotation @ d``, so ``E'(n) = E(rotation^T n)``."""
        r = rotation4(rotation)
        return Environment(r @ self.matrices @ r.T, self.source)


def check_environment(path: str | os.PathLike, image: np.ndarray) -> np.ndarray:
    """The RGB radiance (HxWx3 float32) of a lat-long map read from ``path``, refused unless
    its width is twice its height (within a texel) and every texel is finite and >= 0."""
    height, width, channels = image.shape
    if abs(width - 2 * height) > 2:
        raise InputError(f"{path}: a lat-long environment is twice as wide as it is high; "
                         f"this one is {width}x{height} (expected {2 * height}x{height})")
    rgb = image[..., :3] if channels >= 3 else np.repeat(image[..., :1], 3, axis=-1)
    for bad, what in ((~np.isfinite(rgb), "non-finite (NaN or infinite)"),
                      (rgb < 0, "negative")):
        if bad.any():
            row, col, _ = np.argwhere(bad)[0]
            raise InputError(f"{path}: {int(bad.any(axis=-1).sum())} texel(s) are {what}, "
                             f"the first at row {row}, column {col} ({rgb[row, col].tolist()}); "
                             f"an environment holds radiance, finite and >= 0")
    return np.ascontiguousarray(rgb, dtype=np.float32)


def load_environment(path: str | os.PathLike, *, rotate: float = 0.0) -> Environment:
    """Read a lat-long ``.exr``/``.hdr`` environment, check it, and project it; turned
    ``rotate`` degrees about +Y (right-handed: the map's centre towards +X at 90)."""
    path = Path(path)
    if path.suffix.lower() not in ENVIRONMENT_SUFFIXES:
        raise InputError(f"{path}: an environment is a lat-long HDR map, "
                         f"{' or '.join(ENVIRONMENT_SUFFIXES)}, not {path.suffix or '(none)'!r}")
    radiance = check_environment(path, read_image(path))
    environment = Environment(irradiance_matrices(radiance_coefficients(radiance)), str(path))
    return environment.turned(yaw_rotation(rotate))
