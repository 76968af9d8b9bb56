"""How a baked frame's maps become files: depth, compression and colour space per channel.

Normals are encoded (``n * 0.5 + 0.5``, the rig's convention) and, like roughness and
cavity, tagged as data; albedo is linear inside the engine and sRGB-encoded on write,
tagged sRGB. EXR is half by default with
:data:`~facerig.io.images.DEFAULT_EXR_COMPRESSION`, PIZ (why: see there); PNG and TIFF
are 16-bit. Lossy codecs (DWAA, DWAB, B44, JPEG) are refused for data
channels: they bend normals.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.images import DEFAULT_EXR_COMPRESSION, check_compression, resolve_bits, write_image
from facerig.maps.colour import linear_to_srgb
from facerig.maps.normals import encode
from facerig.rig.schema import MAP_KINDS

__all__ = [
    "CHANNELS",
    "DATA_CHANNELS",
    "DEFAULT_EXR_COMPRESSION",
    "FrameFormat",
    "parse_channels",
    "check_encoding",
    "frame_pixels",
    "write_frame",
]

#: The channels a bake writes: the maps a rig names, in its order.
CHANNELS = MAP_KINDS
#: Channels that are data, not colour: tagged ``Raw``, never lossily compressed.
DATA_CHANNELS = ("normal", "roughness", "cavity")


@dataclass(frozen=True)
class FrameFormat:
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
                   compression: str | None, convention: str) -> FrameFormat:
    """The encoding of a sequence whose frames are like ``path``: a depth its format holds
    and a codec it knows, lossless wherever a data channel is written."""
    depth = resolve_bits(path, bits)
    data = [channel for channel in channels if channel in DATA_CHANNELS]
    compression = check_compression(path, compression, depth.name, data)
    return FrameFormat(path.suffix.lower(), depth.name, compression, convention)


def frame_pixels(channel: str, array: np.ndarray, encoding: FrameFormat) -> tuple[np.ndarray, str]:
    """The pixels a file of ``channel`` holds for the engine's ``array``, and their colour
    space: encoded normals and linear data as ``Raw``, albedo sRGB-encoded as ``sRGB``."""
    if channel == "normal":
        return encode(array, convention=encoding.convention), "Raw"
    if channel == "albedo":
        return linear_to_srgb(array), "sRGB"
    return array, "Raw"


def write_frame(outputs: Mapping[str, Path], frame: Mapping[str, np.ndarray],
                encoding: FrameFormat) -> None:
    """Write each channel of one composited frame to its file, each atomically."""
    for channel, path in outputs.items():
        pixels, colorspace = frame_pixels(channel, frame[channel], encoding)
        write_image(path, pixels, bits=encoding.bits, colorspace=colorspace,
                    compression=encoding.compression)
