"""Image files through OpenImageIO: reading to float32, bit-depth policy, atomic writes.

Integer files decode to float32 0..1 here, once; nothing past this module sees uint8 or
uint16. A write goes to a temporary file in the destination folder and is moved into
place with ``os.replace``, so a file on disk is whole or absent.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.files import atomic_target, check_readable, write_error

__all__ = ["BitDepth", "BIT_DEPTHS", "FORMATS", "read_image", "write_image", "resolve_bits"]


@dataclass(frozen=True)
class BitDepth:
    """One storage depth: its name, OpenImageIO type and the largest integer code it holds."""

    name: str
    oiio_type: str
    levels: int  # largest integer code; 0 for floating point


BIT_DEPTHS: dict[str, BitDepth] = {
    "8": BitDepth("8", "uint8", 255),
    "16": BitDepth("16", "uint16", 65535),
    "half": BitDepth("half", "half", 0),
    "32": BitDepth("32", "float", 0),
}


@dataclass(frozen=True)
class Format:
    """A file format: the depths it can store, and the one used when none is asked for."""

    name: str
    depths: tuple[str, ...]
    default: str


FORMATS: dict[str, Format] = {
    ".png": Format("PNG", ("8", "16"), "16"),
    ".tif": Format("TIFF", ("8", "16", "32"), "16"),
    ".tiff": Format("TIFF", ("8", "16", "32"), "16"),
    ".exr": Format("OpenEXR", ("half", "32"), "half"),
    ".tga": Format("Targa", ("8",), "8"),
}


@functools.cache
def _oiio():
    """OpenImageIO, imported where an image is first read or written (not on ``--help``)."""
    import OpenImageIO

    return OpenImageIO


@functools.cache
def _read_config():
    # Channels are data, never premultiplied: packed masks keep their RGB where alpha is low.
    config = _oiio().ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    return config

_BITS_ALIASES = {"16f": "half", "float": "32", "32f": "32"}


def _format_of(path: Path) -> Format:
    fmt = FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise InputError(
            f"{path}: unsupported file type {path.suffix or '(none)'!r}; "
            f"expected one of {', '.join(FORMATS)}"
        )
    return fmt


def resolve_bits(path: str | os.PathLike, bits: str | int | None = None) -> BitDepth:
    """The depth to write ``path`` at: ``bits`` if its format stores it, else its default.

    For EXR, ``16`` means half; ``float`` and ``32`` mean full float.
    """
    path = Path(path)
    fmt = _format_of(path)
    if bits is None:
        return BIT_DEPTHS[fmt.default]
    key = _BITS_ALIASES.get(str(bits), str(bits))
    if fmt.name == "OpenEXR" and key == "16":
        key = "half"
    if key not in fmt.depths:
        raise InputError(
            f"{path}: {fmt.name} cannot store {bits}-bit data; it stores {', '.join(fmt.depths)}"
        )
    return BIT_DEPTHS[key]


#: The most values (texels times channels) an image read may hold: a 16K RGBA map; more
#: is refused from the header, before anything is allocated.
MAX_VALUES = 16384 * 16384 * 4


def _check_size(path: Path, spec) -> None:
    values = spec.width * spec.height * max(spec.depth, 1) * spec.nchannels
    if values > MAX_VALUES:
        raise InputError(f"{path}: {spec.width}x{spec.height}x{spec.nchannels} is past the "
                         f"limit of {MAX_VALUES} values (a 16384x16384 RGBA map) per image")


def read_image(path: str | os.PathLike) -> np.ndarray:
    """Read the first subimage of ``path`` as float32 HxWxC (integer data scaled to 0..1)."""
    path = check_readable(path)
    oiio = _oiio()
    image = oiio.ImageInput.open(str(path), _read_config())
    if image is None:
        raise InputError(f"{path}: exists but cannot be read as an image ({oiio.geterror()})")
    try:
        _check_size(path, image.spec())
        pixels = image.read_image(format="float")
        error = image.geterror()
    finally:
        image.close()
    if pixels is None:
        raise InputError(f"{path}: exists but its pixels cannot be read ({error})")
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    return pixels


def write_image(
    path: str | os.PathLike,
    pixels: np.ndarray,
    *,
    bits: str | int | None = None,
    colorspace: str = "Raw",
    compression: str | None = None,
) -> Path:
    """Write float ``pixels`` (HxW or HxWxC) atomically at the depth :func:`resolve_bits` picks.

    Data maps (normals, masks) are tagged ``Raw``; colour maps pass ``colorspace="sRGB"``.
    ``compression`` is OpenImageIO's name (``zip``, ``piz``, ``zip:4``); EXR defaults to zip.
    """
    path = Path(path)
    depth = resolve_bits(path, bits)
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    if pixels.ndim != 3:
        raise InputError(f"{path}: expected HxW or HxWxC pixels, got shape {pixels.shape}")
    height, width, channels = pixels.shape
    oiio = _oiio()
    spec = oiio.ImageSpec(width, height, channels, depth.oiio_type)
    spec.attribute("oiio:ColorSpace", colorspace)
    spec.attribute("oiio:UnassociatedAlpha", 1)
    spec.attribute("DateTime", "")  # no write time in EXR/TIFF headers: same pixels, same bytes
    if compression is not None or path.suffix.lower() == ".exr":
        spec.attribute("compression", compression or "zip")
    with atomic_target(path, verify=lambda tmp: _check_whole(path, tmp, pixels.shape)) as tmp:
        out = oiio.ImageOutput.create(str(tmp))
        if out is None:
            raise InputError(f"{path}: cannot create a {depth.name} writer ({oiio.geterror()})")
        if not out.open(str(tmp), spec):  # the format cannot hold these pixels
            raise InputError(f"{path}: cannot write ({out.geterror() or oiio.geterror()})")
        ok = out.write_image(pixels)
        ok = out.close() and ok
        if not ok:  # opened, so the data fits: the machine failed
            raise write_error(path, out.geterror() or oiio.geterror())
    return path


def _check_whole(path: Path, tmp: Path, shape: tuple[int, ...]) -> None:
    """Read a written image back whole (writers may not report a full disk); refuse it,
    as the machine's failure, unless every pixel reads."""
    try:
        back = read_image(tmp)
    except InputError as exc:
        raise write_error(path, f"the file on disk is not whole, most likely the disk is "
                                f"full: {exc}") from None
    if back.shape != shape:
        raise write_error(path, f"the file on disk is {back.shape}, not {shape}: "
                                f"most likely the disk is full")
