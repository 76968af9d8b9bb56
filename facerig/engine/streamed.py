"""Normal-map files folded a strip of rows at a time: the engine of ``facerig blend``.

Folding whole maps holds every input decoded at once (200 MB of float32 per 4K map) and
reads, folds and writes one after another. Here each input is opened and checked from its
header (size, channels, mask channel) before any pixel is read; then strips of
:data:`ROWS` rows are read, folded (:data:`FOLD_ROWS` at a time) and written in a
pipeline: one thread reads the next strips and one writes the last while others fold the
ones between. OpenImageIO decodes and encodes in C++ outside the GIL, and numpy's loops
run outside it too, so the three overlap; memory stays at a few strips whatever the map
size or the layer count.

Each block is folded by the reference maths, :func:`facerig.maps.blend.blend_stack`'s
fold of :func:`~facerig.maps.blend.blend`, which works texel by texel, so the file holds
exactly the whole-map fold; a layer whose weight is 0 over the whole block (its mask
there, or its weight) is passed by, blend returning the base beneath. The block's
normals are held channel by channel (three planes viewed as HxWx3), so that the
per-channel steps of decode, the blend methods and encode run over contiguous memory; a
texel's values, and so its bits, do not depend on the layout. Decode's numpy sequence runs
into these planes with its two checks as two reductions (:func:`_decode_planes`), and the
encoding is written into the output strip itself. The compiled kernel is not used: for the
one frame a command makes, loading numba (about 0.6 s on two cores, and more while the
reader competes for them) costs more than it saves (``tools/bench_engine.py`` prints the
figures).
"""

from __future__ import annotations

import ctypes
import math
import os
import sys
from collections import deque
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.images import ImageReader, image_writer
from facerig.io.mapfiles import check_same_size, mask_channel, read_normals
from facerig.maps.blend import blend_stack, resolve
from facerig.maps.channels import channel_index
from facerig.maps.normals import Convention, Encoding, check_channels, decode, dot, to_hemisphere

__all__ = ["ROWS", "FOLD_ROWS", "FOLDS", "MaskFile", "fold_files", "reuse_freed_memory"]

#: Rows read and written at once: several of the EXR codecs' blocks (16 rows for zip, 32
#: for PIZ), so that OpenEXR works on them in parallel. 64 runs as fast as 128 on two
#: cores and holds 50 MB less; 32 is slower.
ROWS = 64
#: Rows folded at once: a 4K input's block (768 KB of float32) stays in the cache between
#: numpy's passes. A 4K pair's compound takes 0.27 s of CPU so, 0.30 s 32 rows at a time
#: and 0.34 s 8 at a time.
FOLD_ROWS = 16
#: Threads folding strips at once (numpy's loops run outside the GIL).
FOLDS = min(os.cpu_count() or 1, 8)


@dataclass(frozen=True)
class MaskFile:
    """A layer's mask: one channel of an image file (the first unless named)."""

    path: Path
    channel: str | int | None = None


#: glibc's ``mallopt`` parameters (``malloc.h``) and the values :func:`reuse_freed_memory`
#: sets, in this order.
_MALLOC_OPTIONS = {-3: 128 << 20,  # M_MMAP_THRESHOLD: larger blocks are mapped apart
                   -1: 256 << 20,  # M_TRIM_THRESHOLD: free memory kept at the heap's top
                   -8: 1}  # M_ARENA_MAX: one heap for every thread


def reuse_freed_memory() -> bool:
    """Have glibc's allocator reuse the blocks a streamed fold frees, instead of mapping
    each one afresh. False, with nothing changed, where the C library is not glibc or is a
    glibc before 2.35, which refuses the first option (``all`` stops there).

    By default glibc maps every block of more than 128 KB to 32 MB apart, in a heap per
    thread of at most 64 MB, and hands freed memory back to the system: OpenImageIO's EXR
    reader takes a 64 MB scratch block for each strip it reads, and the strips, their
    copies and the fold's temporaries come and go, each faulted in a page at a time again.
    With one heap, blocks of up to 128 MB taken from it and 256 MB of free memory kept,
    they are reused: a 4K blend takes 33,000 page faults instead of 85,000, and 0.1-0.2 s
    less CPU. A process that streams (``facerig blend``) calls this once, before its
    threads start; its memory stays at the few strips it holds.
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    return all(mallopt(option, value) == 1 for option, value in _MALLOC_OPTIONS.items())


def fold_files(
    base: str | os.PathLike,
    layers: Sequence[str | os.PathLike],
    output: str | os.PathLike,
    *,
    method: str = "compound",
    weights: Sequence[float] | None = None,
    masks: Sequence[MaskFile | None] | None = None,
    convention: Convention = "gl",
    encoding: Encoding = "encoded",
    repair: bool = False,
    bits: str | None = None,
    compression: str | None = None,
    rows: int = ROWS,
) -> Path:
    """Fold the normal maps ``layers`` over ``base`` with ``method`` (each at its weight
    times its mask) and write the result to ``output``, atomically.

    Every input is checked from its header before a pixel is read; a texel that does not
    decode, or a failed write, leaves ``output`` as it was.
    """
    method = resolve(method)
    count = len(layers)
    weights = [1.0] * count if weights is None else [float(w) for w in weights]
    masks = [None] * count if masks is None else list(masks)
    if len(weights) != count or len(masks) != count:
        raise InputError(f"{count} layer(s) but {len(weights)} weight(s) and {len(masks)} mask(s)")
    if not all(math.isfinite(w) for w in weights):
        raise InputError(f"weights {weights}: expected finite numbers")
    with ExitStack() as files:
        base_in = files.enter_context(ImageReader(base))
        check_channels(base_in.shape, str(base))
        sources = [base_in]  # the base, the layers, then the masks given
        for path in layers:
            sources.append(files.enter_context(ImageReader(path)))
            check_channels(sources[-1].shape, str(path))
            check_same_size(path, sources[-1].shape, str(base), base_in.shape)
        for mask in filter(None, masks):
            sources.append(files.enter_context(ImageReader(mask.path)))
            channel_index(mask.channel, sources[-1].shape[2], str(mask.path))
            check_same_size(mask.path, sources[-1].shape, str(base), base_in.shape)
        height, width = base_in.shape[:2]

        def read(start: int) -> list[np.ndarray]:
            return [source.read_rows(start, min(start + rows, height)) for source in sources]

        def decoded(pixels: np.ndarray, path: Path, planes: np.ndarray,
                    scratch: np.ndarray) -> np.ndarray:
            """A block of ``path``'s pixels as unit normals, in ``planes`` where it can. A
            block that does not decode is reported for the whole file (how many texels,
            the first), as a whole read is."""
            if pixels.shape[2] >= 3 and _decode_planes(pixels, planes, scratch,
                                                       convention, encoding):
                normals = planes.transpose(1, 2, 0)
                return to_hemisphere(normals, copy=False) if repair else normals
            options = dict(convention=convention, encoding=encoding, repair=repair)
            try:  # decode's own sequence finds what is wrong, or repairs it
                return decode(pixels, **options, source=str(path), copy=False, compiled=False)
            except InputError:
                read_normals(path, **options)
                raise

        def fold(strip: list[np.ndarray]) -> np.ndarray:
            out = np.empty(strip[0].shape[:2] + (3,), np.float32)
            planes = np.empty((count + 1, 3, min(FOLD_ROWS, out.shape[0]), width), np.float32)
            scratch = np.empty((2,) + planes.shape[2:], np.float32)
            for top in range(0, out.shape[0], FOLD_ROWS):
                block = [pixels[top:top + FOLD_ROWS] for pixels in strip]
                size = block[0].shape[0]
                normals = [decoded(pixels, source.path, planes[i, :, :size], scratch[:, :size])
                           for i, (pixels, source) in enumerate(zip(block[:count + 1], sources))]
                mask_blocks = iter(block[count + 1:])
                weight_maps = [None if mask is None else
                               mask_channel(next(mask_blocks), mask.channel, mask.path)
                               for mask in masks]
                folded = blend_stack(normals[0], normals[1:], method, weights=weights,
                                     masks=weight_maps)
                _encode_into(folded, out[top:top + size], convention, encoding)
            return out

        with image_writer(output, (height, width, 3), bits=bits,
                          compression=compression) as writer:
            _pipeline(range(0, height, rows), read, fold, writer.write_rows)
    return Path(output)


def _decode_planes(pixels: np.ndarray, planes: np.ndarray, scratch: np.ndarray,
                   convention: Convention, encoding: Encoding) -> bool:
    """Decode's numpy sequence (:func:`~facerig.maps.normals.decode`, ``compiled=False``)
    on ``pixels`` (hxwxC float32, C >= 3) into ``planes`` (3xhxw), the same operations in
    the same order, so the same bits; ``scratch`` (2xhxw) holds the squared lengths
    (:func:`~facerig.maps.normals.dot`'s result and its term). Its
    two checks (every squared length finite, every z above 0) are one maximum and one
    minimum. False, with ``planes`` not normalised, where a texel fails them: decode itself
    then refuses or repairs the block."""
    for k in range(3):
        if encoding == "encoded":
            np.multiply(pixels[..., k], 2.0, out=planes[k])
        else:
            np.copyto(planes[k], pixels[..., k])
    if encoding == "encoded":
        planes -= 1.0
    if convention == "dx":
        planes[1] *= -1.0
    normals = planes.transpose(1, 2, 0)
    squared = dot(normals, normals, out=scratch[0], term=scratch[1])
    with np.errstate(invalid="ignore"):  # inf and NaN are checked here
        if not (math.isfinite(squared.max()) and planes[2].min() > 0):
            return False
    np.sqrt(squared, out=squared)
    planes /= squared
    return True


def _encode_into(normals: np.ndarray, out: np.ndarray, convention: Convention,
                 encoding: Encoding) -> None:
    """Write :func:`~facerig.maps.normals.encode` of ``normals`` (hxwx3, any layout) into
    ``out`` (C-contiguous hxwx3 float32): green negated for DirectX (``-y * 0.5`` is
    ``(-y) * 0.5`` bit for bit), then ``* 0.5 + 0.5`` when encoded."""
    scale = 0.5 if encoding == "encoded" else 1.0
    for k in range(3):
        np.multiply(normals[..., k], -scale if k == 1 and convention == "dx" else scale,
                    out=out[..., k])
    if encoding == "encoded":
        out += 0.5


def _pipeline(starts: Sequence[int], read: Callable[[int], list[np.ndarray]],
              fold: Callable[[list[np.ndarray]], np.ndarray],
              write: Callable[[int, np.ndarray], None]) -> None:
    """Read, fold and write each strip: one thread reads in order, ahead of the folds;
    :data:`FOLDS` threads fold; one thread writes, in order. The first failure (or an
    interrupt) is raised once the strips being worked on are done; those not begun are
    dropped."""
    reads = ThreadPoolExecutor(1, thread_name_prefix="facerig-read")
    folds = ThreadPoolExecutor(FOLDS, thread_name_prefix="facerig-fold")
    writes = ThreadPoolExecutor(1, thread_name_prefix="facerig-write")
    ahead = FOLDS + 1
    read_queue: deque[Future] = deque(reads.submit(read, start) for start in starts[:ahead])
    fold_queue: deque[tuple[int, Future]] = deque()
    write_queue: deque[Future] = deque()

    def write_next() -> None:
        start, folded = fold_queue.popleft()
        write_queue.append(writes.submit(write, start, folded.result()))
        while len(write_queue) > 2:
            write_queue.popleft().result()

    try:
        for index, start in enumerate(starts):
            strip = read_queue.popleft().result()
            if index + ahead < len(starts):
                read_queue.append(reads.submit(read, starts[index + ahead]))
            fold_queue.append((start, folds.submit(fold, strip)))
            if len(fold_queue) > FOLDS:
                write_next()
        while fold_queue:
            write_next()
        for written in write_queue:
            written.result()
    finally:
        for pool in (reads, folds, writes):
            pool.shutdown(cancel_futures=True)
