"""Image files through OpenImageIO: reading to float32, bit-depth policy, atomic writes.

Integer files decode to float32 0..1 here, once; nothing past this module sees uint8 or
uint16. A write goes to a temporary file in the destination folder and is moved into
place with ``os.replace``, so a file on disk is whole or absent.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.files import atomic_target, check_readable, write_error

__all__ = [
    "BitDepth", "BIT_DEPTHS", "FORMATS", "DEFAULT_EXR_COMPRESSION", "COMPRESSIONS",
    "ImageReader", "ImageWriter", "read_image", "image_writer", "write_image", "resolve_bits",
    "check_compression",
]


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


class ImageReader:
    """An image file open for reading, its header checked: ``shape`` (rows, columns,
    channels) is known before any pixel is read, and rows can be read a strip at a time."""

    def __init__(self, path: str | os.PathLike):
        self.path = check_readable(path)
        oiio = _oiio()
        image = oiio.ImageInput.open(str(self.path), _read_config())
        if image is None:
            raise InputError(f"{self.path}: exists but cannot be read as an image "
                             f"({oiio.geterror()})")
        self._image = image
        spec = image.spec()
        try:
            _check_size(self.path, spec)
        except InputError:
            image.close()
            raise
        self.shape = (spec.height, spec.width, spec.nchannels)

    def _pixels(self, pixels, error: str) -> np.ndarray:
        if pixels is None:
            raise InputError(f"{self.path}: exists but its pixels cannot be read ({error})")
        pixels = np.asarray(pixels, dtype=np.float32)
        return pixels[..., None] if pixels.ndim == 2 else pixels

    def read(self) -> np.ndarray:
        """The whole first subimage as float32 HxWxC (integer data scaled to 0..1)."""
        return self._pixels(self._image.read_image(format="float"), self._image.geterror())

    def read_rows(self, start: int, stop: int) -> np.ndarray:
        """Rows ``start`` to ``stop`` (exclusive) as float32 (stop - start)xWxC."""
        spec = self._image.spec()
        pixels = self._image.read_scanlines(0, 0, spec.y + start, spec.y + stop, 0, 0,
                                            spec.nchannels, "float")
        return self._pixels(pixels, self._image.geterror())

    def close(self) -> None:
        self._image.close()

    def __enter__(self) -> "ImageReader":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_image(path: str | os.PathLike) -> np.ndarray:
    """Read the first subimage of ``path`` as float32 HxWxC (integer data scaled to 0..1)."""
    with ImageReader(path) as image:
        return image.read()


#: The EXR codec written unless one is asked for: PIZ, chosen by ``tools/bench_bake.py`` on
#: a 4K frame: of the lossless codecs every OpenEXR reader knows, the fastest to write that
#: compresses (``none`` and ``rle`` write faster but keep 84-100 % of the bytes; ``zstd``
#: writes faster still, but readers before OpenEXR 3.4 cannot open it) and the smallest.
DEFAULT_EXR_COMPRESSION = "piz"

#: Per format: the lossless codecs and the lossy ones (OpenImageIO's names).
COMPRESSIONS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "OpenEXR": (("none", "rle", "zips", "zip", "piz", "pxr24", "zstd"),
                ("b44", "b44a", "dwaa", "dwab")),
    "TIFF": (("none", "lzw", "zip", "packbits"), ("jpeg",)),
}


def check_compression(path: str | os.PathLike, compression: str | None, bits: str,
                      data: Sequence[str] = ()) -> str | None:
    """The codec to write ``path`` with at depth ``bits``: ``compression`` if its format
    knows it (EXR: :data:`DEFAULT_EXR_COMPRESSION` when None), refused when lossy and
    ``data`` (the data channels it would hold, named in the message) is not empty."""
    fmt = _format_of(Path(path))
    if fmt.name == "OpenEXR" and compression is None:
        return DEFAULT_EXR_COMPRESSION
    if compression is None:
        return None
    if fmt.name not in COMPRESSIONS:
        raise InputError(f"--compression {compression}: {fmt.name} files take no codec; "
                         f"EXR and TIFF do")
    lossless, lossy = COMPRESSIONS[fmt.name]
    name = compression.split(":", 1)[0].lower()
    if name not in lossless + lossy:
        raise InputError(f"--compression {compression}: not a {fmt.name} codec; lossless: "
                         f"{', '.join(lossless)}; lossy: {', '.join(lossy)}")
    if data and (name in lossy or (name == "pxr24" and bits == "32")):
        raise InputError(f"--compression {compression} is lossy (for {bits}-bit data) and "
                         f"{', '.join(data)} are data; use one of "
                         f"{', '.join(c for c in lossless if c != 'pxr24')}")
    return compression


class ImageWriter:
    """An image being written to its temporary file, all at once or a strip of rows at a
    time in order (see :func:`image_writer`)."""

    def __init__(self, path: Path, out, shape: tuple[int, int, int]):
        self.path = path
        self.shape = shape
        self._out = out
        self._failure: str | None = None

    def _check(self, ok: bool) -> None:
        if not ok:  # opened, so the data fits: the machine failed
            self._failure = self._out.geterror() or _oiio().geterror()
            raise write_error(self.path, self._failure)

    def _refuse_after_failure(self) -> None:
        # OpenEXR's writer never returns from a write after a failed one (seen on a full disk)
        if self._failure is not None:
            raise write_error(self.path, self._failure)

    def write(self, pixels: np.ndarray) -> None:
        """Write every pixel (HxWxC float32, the writer's shape)."""
        self._refuse_after_failure()
        self._check(self._out.write_image(pixels))

    def write_rows(self, start: int, pixels: np.ndarray) -> None:
        """Write rows ``start`` on (float32 hxWxC); strips must come in order. After a
        failed write, every later one fails the same way without touching the file."""
        self._refuse_after_failure()
        self._check(self._out.write_scanlines(start, start + pixels.shape[0], 0, pixels))


@contextmanager
def image_writer(
    path: str | os.PathLike,
    shape: tuple[int, ...],
    *,
    bits: str | int | None = None,
    colorspace: str = "Raw",
    compression: str | None = None,
) -> Iterator[ImageWriter]:
    """Write an image of ``shape`` (HxW or HxWxC) atomically at the depth
    :func:`resolve_bits` picks: the file appears, whole, when the block ends without error.

    Data maps (normals, masks) are tagged ``Raw``; colour maps pass ``colorspace="sRGB"``.
    ``compression`` is OpenImageIO's name (``zip``, ``piz``, ``zip:4``); EXR defaults to
    :data:`DEFAULT_EXR_COMPRESSION`, and a lossy codec is refused for data.
    """
    path = Path(path)
    depth = resolve_bits(path, bits)
    if len(shape) not in (2, 3):
        raise InputError(f"{path}: expected HxW or HxWxC pixels, got shape {tuple(shape)}")
    height, width, channels = (*shape, 1)[:3]
    compression = check_compression(path, compression, depth.name,
                                    ["its pixels"] if colorspace == "Raw" else [])
    oiio = _oiio()
    spec = oiio.ImageSpec(width, height, channels, depth.oiio_type)
    spec.attribute("oiio:ColorSpace", colorspace)
    spec.attribute("oiio:UnassociatedAlpha", 1)
    spec.attribute("DateTime", "")  # no write time in EXR/TIFF headers: same pixels, same bytes
    if compression is not None:
        spec.attribute("compression", compression)
    whole = (height, width, channels)
    with atomic_target(path, verify=lambda tmp: _check_whole(path, tmp, whole)) as tmp:
        out = oiio.ImageOutput.create(str(tmp))
        if out is None:
            raise InputError(f"{path}: cannot create a {depth.name} writer ({oiio.geterror()})")
        if not out.open(str(tmp), spec):  # the format cannot hold these pixels
            raise InputError(f"{path}: cannot write ({out.geterror() or oiio.geterror()})")
        writer = ImageWriter(path, out, whole)
        try:
            yield writer
        except BaseException:
            out.close()
            raise
        writer._check(out.close())


def write_image(
    path: str | os.PathLike,
    pixels: np.ndarray,
    *,
    bits: str | int | None = None,
    colorspace: str = "Raw",
    compression: str | None = None,
) -> Path:
    """Write float ``pixels`` (HxW or HxWxC) atomically (see :func:`image_writer`)."""
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    with image_writer(path, pixels.shape, bits=bits, colorspace=colorspace,
                      compression=compression) as writer:
        writer.write(pixels)
    return Path(path)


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
