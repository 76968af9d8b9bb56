"""Normal maps and masks as files: read and decode, encode and write, in one call each."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.images import read_image, write_image
from facerig.maps.normals import Convention, Encoding, decode, encode

__all__ = [
    "CHANNEL_NAMES", "read_normals", "write_normals", "read_mask", "parse_mask_spec",
    "check_same_size",
]

CHANNEL_NAMES = ("R", "G", "B", "A")


def read_normals(
    path: str | os.PathLike,
    *,
    convention: Convention = "gl",
    encoding: Encoding = "encoded",
    repair: bool = False,
) -> np.ndarray:
    """Read a normal map file into unit OpenGL normals (float32 HxWx3)."""
    return decode(
        read_image(path), convention=convention, encoding=encoding, repair=repair, source=str(path)
    )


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


def _channel_index(path: Path, channel: str | int, count: int) -> int:
    if isinstance(channel, str) and channel.upper() in CHANNEL_NAMES:
        index = CHANNEL_NAMES.index(channel.upper())
    else:
        try:
            index = int(channel)
        except ValueError:
            raise InputError(
                f"{path}: mask channel {channel!r} is not one of R, G, B, A or an index"
            ) from None
    if not 0 <= index < count:
        names = ", ".join(CHANNEL_NAMES[:count]) if count <= 4 else f"0..{count - 1}"
        raise InputError(f"{path}: mask channel {channel!r} does not exist; it has {names}")
    return index


def read_mask(path: str | os.PathLike, channel: str | int | None = None) -> np.ndarray:
    """Read one channel of a mask file (the first unless named) as float32 HxW in 0..1."""
    path = Path(path)
    pixels = read_image(path)
    index = 0 if channel is None else _channel_index(path, channel, pixels.shape[2])
    mask = pixels[..., index]
    if not np.all(np.isfinite(mask)):
        raise InputError(f"{path}: mask holds NaN or infinite values")
    return np.clip(mask, 0.0, 1.0)


def parse_mask_spec(spec: str) -> tuple[str, str | None]:
    """Split ``FILE`` or ``FILE:CHANNEL`` (channel R, G, B, A or an index)."""
    head, sep, tail = spec.rpartition(":")
    if sep and head and (tail.upper() in CHANNEL_NAMES or tail.isdigit()):
        return head, tail
    return spec, None


def check_same_size(
    path: str | os.PathLike, pixels: np.ndarray, reference: str, shape: tuple[int, ...]
) -> None:
    """Refuse a map or mask read from ``path`` whose width and height are not ``shape``'s.

    ``reference`` names what it must match (``"base.png"``) and is quoted as given.
    """
    if pixels.shape[:2] != shape[:2]:
        raise InputError(f"{path} is {pixels.shape[1]}x{pixels.shape[0]} but {reference} is "
                         f"{shape[1]}x{shape[0]}")
