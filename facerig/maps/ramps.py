"""Smooth ramps shared by driver easing, the paper's bevels and the demo's masks."""

from __future__ import annotations

import numpy as np

__all__ = ["smoothstep"]


def smoothstep(x: np.ndarray, edge0: float = 0.0, edge1: float = 1.0) -> np.ndarray:
    """``3t² - 2t³`` of ``t = (x - edge0) / (edge1 - edge0)`` clamped to 0..1."""
    t = np.clip((np.asarray(x) - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)
