"""Block-compressed DDS files (BC1, BC3, BC4, BC5, BC7) with their mip chains.

BC1, BC3 and BC7 (colour and packed masks) are encoded by etcpak; BC4 and BC5 (one and two
channels: two-channel normals) by :mod:`facerig.gamekit.bc4`, which picks each texel's
nearest palette level and refits the endpoints, where etcpak keeps each block's minimum
and maximum and rounds the indices off (on a prepared normal map 22 levels off at worst,
against 11.6).

BC1, BC3, BC4 and BC5 use the classic header with a FourCC (``DXT1``, ``DXT5``, ``ATI1``,
``ATI2``),
which every engine and OpenImageIO read. BC7 has no FourCC of its own: the FourCC is
``DX10`` and the 124-byte header is followed by a 20-byte DDS_HEADER_DXT10 of five
little-endian uint32s: dxgiFormat 98 (DXGI_FORMAT_BC7_UNORM), resourceDimension 3
(TEXTURE2D), miscFlag 0 (not a cube map), arraySize 1 and miscFlags2 0 (alpha mode
unknown), so its blocks (16 bytes each) start at byte 148. BC7 is encoded with equal
R, G, B, A weights, since its channels are data. Levels smaller than a 4x4 block are
padded by repeating their edge texels, as block compressors do. etcpak is imported when
a BC1, BC3 or BC7 DDS is first written.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError, require
from facerig.gamekit import bc4
from facerig.io.files import atomic_target

__all__ = ["BlockFormat", "BLOCK_FORMATS", "require_etcpak", "compress", "write_dds"]


@dataclass(frozen=True)
class BlockFormat:
    """A block format: its FourCC, bytes per 4x4 block, and its encoder: the etcpak
    function named, or (``etcpak`` None) :func:`facerig.gamekit.bc4.encode` on the first
    ``channels`` channels."""

    fourcc: bytes
    block_bytes: int
    etcpak: str | None = None
    channels: int = 4


BLOCK_FORMATS = {"bc1": BlockFormat(b"DXT1", 8, "compress_bc1"),
                 "bc3": BlockFormat(b"DXT5", 16, "compress_bc3"),
                 "bc4": BlockFormat(b"ATI1", 8, channels=1),
                 "bc5": BlockFormat(b"ATI2", 16, channels=2),
                 "bc7": BlockFormat(b"DX10", 16, "compress_bc7")}
#: DXGI formats of the block formats that need the DX10 header extension.
_DXGI_FORMATS = {"bc7": 98}  # DXGI_FORMAT_BC7_UNORM
_DIMENSION_TEXTURE2D = 3

_DDSD = 0x1 | 0x2 | 0x4 | 0x1000 | 0x80000  # caps, height, width, pixel format, linear size
_DDSD_MIPMAPCOUNT = 0x20000
_DDPF_FOURCC = 0x4
_DDSCAPS_TEXTURE, _DDSCAPS_COMPLEX, _DDSCAPS_MIPMAP = 0x1000, 0x8, 0x400000


def require_etcpak():
    """etcpak, which BC1, BC3 and BC7 need, or :class:`MissingBackend` with its hint."""
    return require("etcpak", "DDS output")


def _rgba8(pixels: np.ndarray) -> np.ndarray:
    """HxWxC values 0..1 as HxWx4 uint8 codes (missing channels 0, alpha 255), padded to
    whole 4x4 blocks by repeating the edge."""
    pixels = np.asarray(pixels, dtype=np.float32)
    height, width, channels = pixels.shape
    out = np.zeros((height, width, 4), dtype=np.uint8)
    out[..., 3] = 255
    out[..., :min(channels, 4)] = np.rint(np.clip(pixels[..., :4], 0, 1) * 255)
    pad_h, pad_w = -height % 4, -width % 4
    if pad_h or pad_w:
        out = np.pad(out, ((0, pad_h), (0, pad_w), (0, 0)), mode="edge")
    return np.ascontiguousarray(out)


def compress(pixels: np.ndarray, block_format: str) -> bytes:
    """One level (HxWxC, 0..1) compressed to ``block_format`` (a key of BLOCK_FORMATS)."""
    if block_format not in BLOCK_FORMATS:
        raise InputError(f"unknown block format {block_format!r}; formats: "
                         f"{', '.join(BLOCK_FORMATS)}")
    rgba = _rgba8(pixels)
    spec = BLOCK_FORMATS[block_format]
    if spec.etcpak is None:
        return bc4.encode(rgba[..., :spec.channels])
    etcpak = require_etcpak()
    function = getattr(etcpak, spec.etcpak)
    if block_format == "bc7":  # channels are data: equal RGBA weights, not perceptual YCbCr
        params = etcpak.BC7CompressBlockParams()
        params.init_linear_weights()
        return function(rgba.tobytes(), rgba.shape[1], rgba.shape[0], params)
    return function(rgba.tobytes(), rgba.shape[1], rgba.shape[0])


def _header(width: int, height: int, levels: int, block_format: str) -> bytes:
    spec = BLOCK_FORMATS[block_format]
    linear = max(1, (width + 3) // 4) * max(1, (height + 3) // 4) * spec.block_bytes
    flags = _DDSD | (_DDSD_MIPMAPCOUNT if levels > 1 else 0)
    caps = _DDSCAPS_TEXTURE | (_DDSCAPS_COMPLEX | _DDSCAPS_MIPMAP if levels > 1 else 0)
    pixel_format = struct.pack("<II4s5I", 32, _DDPF_FOURCC, spec.fourcc, 0, 0, 0, 0, 0)
    header = struct.pack("<7I44x", 124, flags, height, width, linear, 0, levels)
    dx10 = (struct.pack("<5I", _DXGI_FORMATS[block_format], _DIMENSION_TEXTURE2D, 0, 1, 0)
            if block_format in _DXGI_FORMATS else b"")
    return b"DDS " + header + pixel_format + struct.pack("<5I", caps, 0, 0, 0, 0) + dx10


def write_dds(path: str | os.PathLike, levels: Sequence[np.ndarray], block_format: str) -> Path:
    """Write mip ``levels`` (largest first, each HxWxC 0..1) as one DDS file, atomically."""
    if not levels:
        raise InputError(f"{path}: no levels to write")
    height, width = levels[0].shape[:2]
    data = b"".join(compress(level, block_format) for level in levels)
    path = Path(path)
    with atomic_target(path) as tmp:
        tmp.write_bytes(_header(width, height, len(levels), block_format) + data)
    return path
