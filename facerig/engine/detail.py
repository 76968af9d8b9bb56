"""How much of the base's fine detail survives a composite: the correlation of the
high-passed result with the high-passed base, inside a region where a layer is fully
weighted. 1 means the pores (or freckles) are all still there, in place and in shape.

A smooth layer (a wrinkle) adds only low frequencies, so whatever the high-pass finds in
the result beyond the base's own detail is detail the method lost or bent.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import gaussian_filter

__all__ = ["high_pass", "detail_kept", "contrast_kept"]


def high_pass(image: np.ndarray, sigma: float = 2.0) -> np.ndarray:
    """``image`` (HxW or HxWxC) less its Gaussian blur of ``sigma`` texels, per channel."""
    image = np.asarray(image, dtype=np.float64)
    sigmas = (sigma, sigma) + (0,) * (image.ndim - 2)
    return image - gaussian_filter(image, sigmas, mode="nearest")


def detail_kept(result: np.ndarray, base: np.ndarray, region: np.ndarray,
                sigma: float = 2.0) -> float:
    """Correlation of the high-passed ``result`` with the high-passed ``base`` over the
    texels where ``region`` (HxW bool) is True (pass normals' x and y: ``n[..., :2]``)."""
    a = high_pass(result, sigma)[region].ravel()
    b = high_pass(base, sigma)[region].ravel()
    a, b = a - a.mean(), b - b.mean()
    return float(np.dot(a, b) / np.sqrt(np.dot(a, a) * np.dot(b, b)))


def contrast_kept(result: np.ndarray, base: np.ndarray, region: np.ndarray,
                  sigma: float = 2.0) -> float:
    """The relative contrast of fine detail (high-pass over the local mean) in ``result``
    against ``base`` over ``region``: 1 when freckles keep their contrast, < 1 when muted."""
    def relative(image: np.ndarray) -> float:
        image = np.asarray(image, dtype=np.float64)
        sigmas = (sigma, sigma) + (0,) * (image.ndim - 2)
        local = gaussian_filter(image, sigmas, mode="nearest")
        return float(np.std(((image - local) / np.maximum(local, 1e-6))[region]))
    return relative(result) / relative(base)
