"""The sRGB transfer function (IEC 61966-2-1): colour maps are stored in sRGB and
composited in linear light, decoded once on read and encoded once on write."""

from __future__ import annotations

import numpy as np

__all__ = ["srgb_to_linear", "linear_to_srgb"]


def srgb_to_linear(srgb: np.ndarray) -> np.ndarray:
    """Linear light of sRGB-encoded values (float64 in, float64 out; float32 stays float32)."""
    srgb = np.asarray(srgb)
    if srgb.dtype != np.float32:
        srgb = srgb.astype(np.float64)
    return np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4).astype(srgb.dtype)


def linear_to_srgb(linear: np.ndarray) -> np.ndarray:
    """sRGB-encoded float32 values of linear light, clipped to 0..1."""
    linear = np.clip(linear, 0.0, 1.0)
    srgb = np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)
    return np.clip(srgb, 0.0, 1.0).astype(np.float32)  # float32 also rounds 1 - 1e-16 to 1
