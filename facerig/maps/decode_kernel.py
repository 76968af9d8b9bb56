"""Decode's one pass over a map (numba, ``parallel=True``, ``cache=True``): the encoding
undone, green flipped, the validity check and the normalisation, texel by texel.

The operations are numpy's, in numpy's order (``2 p - 1``, ``y * -1``, the squared
length as ``(x x + y y) + z z`` as :func:`~facerig.maps.normals.dot` sums it, ``sqrt``, division; no fast-math),
so the texels it normalises are bit-identical to :func:`facerig.maps.normals.decode`'s
numpy sequence. This module imports numba: import it only inside the function that decodes.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

__all__ = ["decode_pass"]

_ONE = np.float32(1.0)
_TWO = np.float32(2.0)
_ZERO = np.float32(0.0)
_FLIP = np.float32(-1.0)


@njit(parallel=True, cache=True, fastmath=False, error_model="numpy")
def decode_pass(src: np.ndarray, dst: np.ndarray, encoded: bool, dx: bool) -> tuple[int, int]:
    """Decode ``src`` (float32 HxWxC, C >= 3) into ``dst`` (float32 HxWx3; may be ``src``).

    A texel whose squared length is finite and not 0 and whose z is > 0 is written unit
    length; any other is written unnormalised (decoded and flipped only), for decode's
    texel-by-texel path. Returns ``(invalid, left)``: the texels with a non-finite squared
    length or z <= 0, and all those left unnormalised (the invalid and the zero-length).
    """
    height, width = src.shape[0], src.shape[1]
    invalid = 0
    left = 0
    for i in prange(height):
        for j in range(width):
            x, y, z = src[i, j, 0], src[i, j, 1], src[i, j, 2]
            if encoded:
                x, y, z = x * _TWO - _ONE, y * _TWO - _ONE, z * _TWO - _ONE
            if dx:
                y = y * _FLIP
            squared = (x * x + y * y) + z * z
            fine = np.isfinite(squared) and z > _ZERO
            if fine and squared != _ZERO:
                length = np.sqrt(squared)
                x, y, z = x / length, y / length, z / length
            else:
                left += 1
                if not fine:
                    invalid += 1
            dst[i, j, 0], dst[i, j, 1], dst[i, j, 2] = x, y, z
    return invalid, left
