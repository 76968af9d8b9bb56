"""The paper's test maps, computed from geometry.

A base with a concave circular indentation, an addition with an embossed bevelled cross,
and the ground truth: the cross displaced along the indented surface's normal, so that it
follows the indentation's topology ("Combining normal maps", section 1, figures 1-4).
The truth is the normal of that displaced surface, differentiated from its positions; no
blend method is involved. The undesired outcome keeps the cross as it is over the base.

Heights and slopes are in UV units (the map spans 0..1); v grows upward, towards row 0.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from facerig.errors import InputError
from facerig.maps.ramps import smoothstep

__all__ = ["TestGeometry", "TestMaps", "uv_grid", "make_test_maps"]

# Central-difference step for differentiating surface positions (UV units, float64).
_STEP = 1e-5
#: The largest test map side: 4096² is 1.2 GB of float64 geometry while it is computed.
MAX_SIZE = 4096


@dataclass(frozen=True)
class TestGeometry:
    """Shapes of the indentation and the cross, in UV units."""

    __test__ = False  # not a pytest class

    bowl_radius: float = 0.34
    bowl_depth: float = 0.20
    arm_half_width: float = 0.075
    arm_half_length: float = 0.40
    cross_height: float = 0.022
    bevel_width: float = 0.035

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


@dataclass(frozen=True)
class TestMaps:
    """Decoded unit normals (float32 HxWx3) of the test, the cross's footprint, and the
    geometry they were computed from."""

    __test__ = False

    base: np.ndarray
    cross: np.ndarray
    truth: np.ndarray
    undesired: np.ndarray
    cross_region: np.ndarray  # bool HxW: texels the cross covers
    geometry: TestGeometry

    @property
    def size(self) -> int:
        """The maps' width and height in texels."""
        return self.cross_region.shape[0]


def uv_grid(size: int) -> tuple[np.ndarray, np.ndarray]:
    """Texel-centre UV coordinates (float64 HxW) with v growing towards row 0."""
    t = (np.arange(size, dtype=np.float64) + 0.5) / size
    u, v = np.meshgrid(t, 1.0 - t)
    return u, v


def _bowl(geometry: TestGeometry, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, ...]:
    """Height ``-D (1 - (r/R)^2)^2`` inside radius R, and its exact slopes."""
    du, dv = u - 0.5, v - 0.5
    s2 = (du * du + dv * dv) / geometry.bowl_radius**2
    inside = s2 < 1.0
    k = np.where(inside, 1.0 - s2, 0.0)
    height = -geometry.bowl_depth * k * k
    # d/du of -D k^2 = -D 2k (-2 du / R^2)
    scale = 4.0 * geometry.bowl_depth * k / geometry.bowl_radius**2
    return height, scale * du, scale * dv


def _cross(geometry: TestGeometry, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Height of the embossed cross: a plateau with smooth bevels of the given width."""
    x, y = np.abs(u - 0.5), np.abs(v - 0.5)
    w, length = geometry.arm_half_width, geometry.arm_half_length
    across = np.minimum(w - y, length - x)  # inside distance of the horizontal arm
    along = np.minimum(w - x, length - y)  # inside distance of the vertical arm
    inside = np.maximum(across, along)
    return geometry.cross_height * smoothstep(inside / geometry.bevel_width)


def _normal_of(position, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Unit normal of the parametric surface ``position(u, v)`` by central differences."""
    p_u = (position(u + _STEP, v) - position(u - _STEP, v)) / (2 * _STEP)
    p_v = (position(u, v + _STEP) - position(u, v - _STEP)) / (2 * _STEP)
    n = np.cross(p_u, p_v)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _heightfield(height):
    return lambda u, v: np.stack([u, v, height(u, v)], axis=-1)


def make_test_maps(size: int = 512, geometry: TestGeometry | None = None) -> TestMaps:
    """Compute the base, cross, truth and undesired-outcome normal maps at ``size``²."""
    if not isinstance(size, (int, np.integer)) or not 16 <= size <= MAX_SIZE:
        raise InputError(f"test map size must be an integer from 16 to {MAX_SIZE} (the limit: "
                         f"each map takes 24 bytes a texel while it is computed), got {size!r}")
    g = geometry or TestGeometry()
    u, v = uv_grid(size)

    def bowl_height(uu, vv):
        return _bowl(g, uu, vv)[0]

    def cross_height(uu, vv):
        return _cross(g, uu, vv)

    def displaced(uu, vv):
        height, h_u, h_v = _bowl(g, uu, vv)
        n = np.stack([-h_u, -h_v, np.ones_like(h_u)], axis=-1)
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
        point = np.stack([uu, vv, height], axis=-1)
        return point + cross_height(uu, vv)[..., None] * n

    base = _normal_of(_heightfield(bowl_height), u, v)
    cross = _normal_of(_heightfield(cross_height), u, v)
    truth = _normal_of(displaced, u, v)
    region = cross_height(u, v) > 0
    undesired = np.where(region[..., None], cross, base)
    base, cross, truth, undesired = (
        n.astype(np.float32) for n in (base, cross, truth, undesired)
    )
    return TestMaps(base, cross, truth, undesired, region, g)
