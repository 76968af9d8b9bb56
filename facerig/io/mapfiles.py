"""Normal maps and masks as files: read and decode, encode and write, in one call each."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.images import read_image, write_image
from facerig.maps.channels import channel_index
from facerig.maps.normals import Convention, Encoding, decode, encode

__all__ = [
    "read_normals", "write_normals", "read_mask", "mask_channel", "check_same_size",
]


def read_normals(
    path: str | os.PathLike,
    *,
    convention: Convention = "gl",
    encoding: Encoding = "encoded",
    repair: bool = False,
) -> np.ndarray:
    """Read a normal map file into unit OpenGL normals (float32 HxWx3)."""
    return decode(read_image(path), convention=convention, encoding=encoding, repair=repair,
                  source=str(path), copy=False)  # the pixels just read are decode's own


def write_normals(
    path: str | os.PathLike,
    normals: np.ndarray,
    *,
    convention: Convention = "gl",
    encoding: Encoding = "encoded",
    bits: str | int | None = None,
) -> Path:
    """Encode unit normals and write them atomically, tagged as non-colour data."""
    return write_image(path, encode(normals, convention=convention, encoding=encoding), bits=bits)


def read_mask(path: str | os.PathLike, channel: str | int | None = None) -> np.ndarray:
    """Read one channel of a mask file (the first unless named) as float32 HxW in 0..1."""
    return mask_channel(read_image(path), channel, path)


def mask_channel(
    pixels: np.ndarray, channel: str | int | None, source: str | os.PathLike
) -> np.ndarray:
    """One channel of a mask file's pixels (HxWxC, read from ``source``) as float32 0..1."""
    mask = pixels[..., channel_index(channel, pixels.shape[2], str(source))]
    if not np.all(np.isfinite(mask)):
        raise InputError(f"{source}: mask holds NaN or infinite values")
    return np.clip(mask, 0.0, 1.0)


def check_same_size(
    path: str | os.PathLike, shape: tuple[int, ...], reference: str, reference_shape: tuple[int, ...]
) -> None:
    """Refuse a map or mask ``path`` of ``shape`` whose width and height are not those of
    ``reference_shape``; ``reference`` names what it must match (``"base.png"``), as given."""
    if tuple(shape[:2]) != tuple(reference_shape[:2]):
        raise InputError(f"{path} is {shape[1]}x{shape[0]} but {reference} is "
                         f"{reference_shape[1]}x{reference_shape[0]}")
