"""How a baked frame's maps become files: depth, compression and colour space per channel.

Normals are encoded (``n * 0.5 + 0.5``, the rig's convention) and, like roughness and
cavity, tagged as data; albedo is linear inside the engine and sRGB-encoded on write,
tagged sRGB. EXR is half by default with :data:`DEFAULT_EXR_COMPRESSION`, PIZ, chosen
by ``tools/bench_bake.py`` on a 4K frame: of the lossless codecs every OpenEXR reader
knows, the fastest to write that compresses (``none`` and ``rle`` write faster but keep
84-100 % of the bytes; ``zstd`` writes faster still, but readers before OpenEXR 3.4
cannot open it) and the smallest. PNG and TIFF are 16-bit. Lossy codecs (DWAA, DWAB, B44, JPEG) are refused for data
channels: they bend normals.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.images import FORMATS, resolve_bits, write_image
from facerig.maps.colour import linear_to_srgb
from facerig.maps.normals import encode

__all__ = [
    "CHANNELS",
    "DATA_CHANNELS",
    "DEFAULT_EXR_COMPRESSION",
    "COMPRESSIONS",
    "Encoding",
    "parse_channels",
    "check_encoding",
    "frame_pixels",
    "write_frame",
]

#: The channels a bake writes, in the order a rig names its maps.
CHANNELS = ("normal", "albedo", "roughness", "cavity")
#: Channels that are data, not colour: tagged ``Raw``, never lossily compressed.
DATA_CHANNELS = ("normal", "roughness", "cavity")
#: The EXR codec a bake uses unless told: see the module docstring and the README's table.
DEFAULT_EXR_COMPRESSION = "piz"

#: Per format: the lossless codecs and the lossy ones (OpenImageIO's names).
COMPRESSIONS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "OpenEXR": (("none", "rle", "zips", "zip", "piz", "pxr24", "zstd"),
                ("b44", "b44a", "dwaa", "dwab")),
    "TIFF": (("none", "lzw", "zip", "packbits"), ("jpeg",)),
}


@dataclass(frozen=True)
class Encoding:
    """What every file of a bake is written as: the file type's depth and codec, the
    normals' convention. ``bits`` and ``compression`` are resolved (never None for EXR)."""

    suffix: str
    bits: str
    compression: str | None
    convention: str


def parse_channels(text: str | Sequence[str]) -> tuple[str, ...]:
    """``normal,albedo`` as a tuple of known channel names, each once, in the given order."""
    items = [item.strip() for item in text.split(",")] if isinstance(text, str) else list(text)
    unknown = [item for item in items if item not in CHANNELS]
    if unknown or not items:
        raise InputError(f"--channels {','.join(items)!r}: {unknown[0] if unknown else 'none'} "
                         f"is not a channel; channels: {', '.join(CHANNELS)}")
    return tuple(dict.fromkeys(items))


def check_encoding(path: Path, channels: Sequence[str], *, bits: str | None,
                   compression: str | None, convention: str) -> Encoding:
    """The encoding of a sequence whose frames are like ``path``: a depth its format holds
    and a codec it knows, lossless wherever a data channel is written."""
    depth = resolve_bits(path, bits)
    fmt = FORMATS[path.suffix.lower()]
    if fmt.name == "OpenEXR" and compression is None:
        compression = DEFAULT_EXR_COMPRESSION
    if compression is not None:
        if fmt.name not in COMPRESSIONS:
            raise InputError(f"--compression {compression}: {fmt.name} files take no codec; "
                             f"EXR and TIFF do")
        lossless, lossy = COMPRESSIONS[fmt.name]
        name = compression.split(":", 1)[0].lower()
        if name not in lossless + lossy:
            raise InputError(f"--compression {compression}: not a {fmt.name} codec; lossless: "
                             f"{', '.join(lossless)}; lossy: {', '.join(lossy)}")
        data = [channel for channel in channels if channel in DATA_CHANNELS]
        if data and (name in lossy or (name == "pxr24" and depth.name == "32")):
            raise InputError(f"--compression {compression} is lossy (for {depth.name}-bit "
                             f"data) and {', '.join(data)} are data; use one of "
                             f"{', '.join(c for c in lossless if c != 'pxr24')}")
    return Encoding(path.suffix.lower(), depth.name, compression, convention)


def frame_pixels(channel: str, array: np.ndarray, encoding: Encoding) -> tuple[np.ndarray, str]:
    """The pixels a file of ``channel`` holds for the engine's ``array``, and their colour
    space: encoded normals and linear data as ``Raw``, albedo sRGB-encoded as ``sRGB``."""
    if channel == "normal":
        return encode(array, convention=encoding.convention), "Raw"
    if channel == "albedo":
        return linear_to_srgb(array), "sRGB"
    return array, "Raw"


def write_frame(outputs: Mapping[str, Path], frame: Mapping[str, np.ndarray],
                encoding: Encoding) -> None:
    """Write each channel of one composited frame to its file, each atomically."""
    for channel, path in outputs.items():
        pixels, colorspace = frame_pixels(channel, frame[channel], encoding)
        write_image(path, pixels, bits=encoding.bits, colorspace=colorspace,
                    compression=encoding.compression)
