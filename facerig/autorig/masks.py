"""Region masks drawn into the face's UV tile, and how two masks are compared.

A region's mask is per triangle; drawn, each corner takes the area-weighted mean of the
triangles around its source vertex, interpolated across each triangle, so the mask is
smooth where the mesh is coarse. Seams are padded as every strain map's are.
"""

from __future__ import annotations

import numpy as np

from facerig.autorig.regions import FaceStrain
from facerig.heads.uvraster import UVRaster

__all__ = ["corner_values", "face_raster", "draw_mask", "mask_iou"]


def corner_values(strain: FaceStrain, values: np.ndarray) -> np.ndarray:
    """Per-triangle ``values`` (F,) as per-corner values (F x 3): at each corner, the
    area-weighted mean over the face triangles that share its source vertex."""
    faces, weight = strain.plan.faces, strain.area
    total = np.zeros(strain.plan.vertex_count)
    summed = np.zeros(strain.plan.vertex_count)
    for k in range(3):
        np.add.at(total, faces[:, k], weight)
        np.add.at(summed, faces[:, k], weight * values)
    mean = np.divide(summed, total, out=np.zeros_like(summed), where=total > 0)
    return mean[faces]


def face_raster(strain: FaceStrain, size: int) -> UVRaster:
    """The face triangles' coverage of tile 1001 at ``size`` (the others draw nothing)."""
    uv = strain.head.uv[strain.head.faces].astype(np.float64)
    uv[~strain.face] = -1.0  # off the tile: never covers a texel
    return UVRaster(uv, size)


def draw_mask(strain: FaceStrain, raster: UVRaster, mask: np.ndarray) -> np.ndarray:
    """A per-triangle mask drawn as an HxW float32 image in 0..1."""
    return np.clip(raster(corner_values(strain, mask), corners=True), 0.0, 1.0)


def mask_iou(a: np.ndarray, b: np.ndarray, threshold: float = 0.5) -> float:
    """Intersection over union of two masks, each cut at ``threshold`` of its maximum."""
    hard_a = (a >= threshold * a.max()) & (a > 0)
    hard_b = (b >= threshold * b.max()) & (b > 0)
    union = np.count_nonzero(hard_a | hard_b)
    return np.count_nonzero(hard_a & hard_b) / union if union else 0.0
