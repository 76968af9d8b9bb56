"""Texture preparation for engines: normal-aware resizing and mips, Toksvig roughness,
dithered quantisation and two-channel (BC5-ready) normals.

Normals are filtered as vectors: the texels of a block are averaged and the average
renormalised. The average is shorter than one where the normals in the block disagree;
Toksvig (2005, "Mipmapping normal maps") reads that shortening as spread,
``variance = (1 - L) / L``, which this module adds to the GGX roughness
``alpha = roughness^2``: ``alpha' = sqrt(alpha^2 + variance)``, so distant bumpy skin
keeps its dullness when its bumps vanish into the mips.
"""

from __future__ import annotations

import numpy as np

from facerig.errors import InputError
from facerig.maps.normals import dot, normalize

__all__ = ["is_power_of_two", "box_average", "resize_normals", "mip_sizes", "normal_mips",
           "data_mips", "toksvig_roughness", "quantise", "two_channel"]

#: The 8x8 Bayer matrix: thresholds spread evenly over each 8x8 tile.
_BAYER = np.array([[0, 32, 8, 40, 2, 34, 10, 42], [48, 16, 56, 24, 50, 18, 58, 26],
                   [12, 44, 4, 36, 14, 46, 6, 38], [60, 28, 52, 20, 62, 30, 54, 22],
                   [3, 35, 11, 43, 1, 33, 9, 41], [51, 19, 59, 27, 49, 17, 57, 25],
                   [15, 47, 7, 39, 13, 45, 5, 37], [63, 31, 55, 23, 61, 29, 53, 21]],
                  dtype=np.float32)


def is_power_of_two(n: int) -> bool:
    """True for 1, 2, 4, 8, ..."""
    return n > 0 and n & (n - 1) == 0


def box_average(pixels: np.ndarray, factor: int) -> np.ndarray:
    """The mean of each ``factor`` x ``factor`` block of HxWxC ``pixels`` (float32)."""
    pixels = np.asarray(pixels, dtype=np.float32)
    height, width = pixels.shape[:2]
    if factor < 1 or height % factor or width % factor:
        raise InputError(f"a {width}x{height} map cannot be reduced by {factor}: "
                         f"its sides must be multiples of it")
    if factor == 1:
        return pixels
    blocks = pixels.reshape(height // factor, factor, width // factor, factor, -1)
    return blocks.mean(axis=(1, 3), dtype=np.float64).astype(np.float32).reshape(
        height // factor, width // factor, *pixels.shape[2:])


def _factor(shape: tuple[int, ...], size: int) -> int:
    height, width = shape[:2]
    if height != width:
        raise InputError(f"the maps are {width}x{height}; resizing needs square maps")
    if size > height or height % size:
        raise InputError(f"cannot resize {width}x{height} maps to {size}: the size must divide "
                         f"{height} (sizes: powers of two up to it for a power-of-two map)")
    return height // size


def resize_normals(normals: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit normals averaged over blocks to ``size`` x ``size``, and each average's length."""
    mean = box_average(normals, _factor(normals.shape, size))
    length = np.sqrt(dot(mean, mean))
    return normalize(mean), length


def mip_sizes(size: int) -> list[int]:
    """The sides of a mip chain from ``size`` down to 1: 256, 128, ..., 1."""
    sizes = [size]
    while sizes[-1] > 1:
        sizes.append(max(1, sizes[-1] // 2))
    return sizes


def normal_mips(normals: np.ndarray, size: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Every mip level from ``size`` down to 1 of a square normal map, each averaged from
    the full map (not from the level above, so Toksvig sees the whole spread), with its
    average lengths."""
    if not is_power_of_two(size):
        raise InputError(f"mips need a power-of-two size, not {size}")
    return [resize_normals(normals, side) for side in mip_sizes(size)]


def data_mips(pixels: np.ndarray) -> list[np.ndarray]:
    """Every mip level of a square power-of-two data or linear-colour map (block means)."""
    return [box_average(pixels, pixels.shape[0] // size) for size in mip_sizes(pixels.shape[0])]


def toksvig_roughness(roughness: np.ndarray | float, length: np.ndarray) -> np.ndarray:
    """Roughness widened by the spread a shortened normal average ``length`` stands for."""
    length = np.clip(np.asarray(length, dtype=np.float64), 1e-6, 1.0)
    alpha = np.asarray(roughness, dtype=np.float64) ** 2
    widened = np.sqrt(alpha**2 + (1.0 - length) / length)
    return np.clip(np.sqrt(widened), 0.0, 1.0).astype(np.float32)


def quantise(values: np.ndarray, bits: int = 8, *, dither: bool = False) -> np.ndarray:
    """Values 0..1 rounded to ``bits``-bit codes, returned as float32 codes / levels.

    With ``dither`` the rounding threshold follows an 8x8 Bayer tile, so a smooth ramp
    becomes a fine pattern instead of bands; every texel stays within one step of its value.
    """
    levels = (1 << bits) - 1
    values = np.clip(np.asarray(values, dtype=np.float32), 0.0, 1.0) * levels
    if dither:
        height, width = values.shape[:2]
        tile = (_BAYER + 0.5) / 64.0
        threshold = np.tile(tile, (height // 8 + 1, width // 8 + 1))[:height, :width]
        if values.ndim == 3:
            threshold = threshold[..., None]
        codes = np.floor(values + threshold)
    else:
        codes = np.floor(values + 0.5)
    return (np.clip(codes, 0, levels) / levels).astype(np.float32)


def two_channel(encoded: np.ndarray) -> np.ndarray:
    """Encoded normals with blue set to 0: X and Y only, Z rebuilt by the shader (BC5)."""
    out = np.array(encoded[..., :3], dtype=np.float32, copy=True)
    out[..., 2] = 0.0
    return out

