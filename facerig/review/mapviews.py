"""Pictures of flat maps, no mesh and no GL: a normal map's diffuse shading under a raking
light, its encoded colours, and heat maps of angular error."""

from __future__ import annotations

import numpy as np

from facerig.maps.normals import encode

__all__ = ["raking_light", "diffuse", "heatmap", "encoded_rgb"]


def raking_light(azimuth_deg: float = 135.0, elevation_deg: float = 25.0) -> np.ndarray:
    """A unit light direction in tangent space: azimuth from +X towards +Y, low elevation."""
    az, el = np.radians(azimuth_deg), np.radians(elevation_deg)
    return np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], np.float32)


def diffuse(
    normals: np.ndarray,
    light: np.ndarray | None = None,
    *,
    albedo: float = 0.85,
    ambient: float = 0.04,
) -> np.ndarray:
    """Lambert shading (HxW, 0..1) of a flat plane with these normals under one light.

    A raking light exaggerates relief, so a wrongly combined map is easy to see.
    """
    light = raking_light() if light is None else np.asarray(light, dtype=np.float32)
    lit = np.clip(normals @ light, 0.0, None)
    return np.clip(ambient + albedo * lit, 0.0, 1.0).astype(np.float32)


def heatmap(error: np.ndarray, limit: float) -> np.ndarray:
    """An HxWx3 colour image of ``error``: black at 0, through red and yellow, white at ``limit``."""
    t = np.clip(np.asarray(error, dtype=np.float32) / limit, 0.0, 1.0)
    red = np.clip(t * 3.0, 0.0, 1.0)
    green = np.clip(t * 3.0 - 1.0, 0.0, 1.0)
    blue = np.clip(t * 3.0 - 2.0, 0.0, 1.0)
    return np.stack([red, green, blue], axis=-1)


def encoded_rgb(normals: np.ndarray) -> np.ndarray:
    """The familiar lilac picture of a normal map: its encoded values, ``n * 0.5 + 0.5``."""
    return encode(normals).clip(0.0, 1.0)
