"""Normal-map files folded a strip of rows at a time: the engine of ``facerig blend``.

Folding whole maps holds every input decoded at once (200 MB of float32 per 4K map) and
reads, folds and writes one after another. Here each input is opened and checked from its
header (size, channels, mask channel) before any pixel is read; then strips of
:data:`ROWS` rows are read, folded (:data:`FOLD_ROWS` at a time) and written in a
pipeline: one thread reads the next strips and one writes the last while others fold the
ones between. OpenImageIO decodes and encodes in C++ outside the GIL, and numpy's loops
run outside it too, so the three overlap; memory stays at a few strips whatever the map
size or the layer count.

Each strip is folded by the reference maths, :func:`facerig.maps.blend.blend_stack`,
which works texel by texel, so the file holds exactly the whole-map fold. The compiled
kernel is not used: for the one frame a command makes, loading numba (about 0.6 s on two
cores, and more while the reader competes for them) costs more than it saves
(``tools/bench_engine.py`` prints the figures).
"""

from __future__ import annotations

import math
import os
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
from facerig.maps.normals import Convention, Encoding, check_channels, decode, encode

__all__ = ["ROWS", "FOLD_ROWS", "FOLDS", "MaskFile", "fold_files"]

#: Rows read and written at once: several of the EXR codecs' blocks (16 rows for zip, 32
#: for PIZ), so that OpenEXR works on them in parallel.
ROWS = 128
#: Rows folded at once: a 4K input's block (768 KB of float32) stays in the cache between
#: numpy's passes; a quarter less CPU than folding 64 rows at once.
FOLD_ROWS = 16
#: Threads folding strips at once (numpy's loops run outside the GIL).
FOLDS = min(os.cpu_count() or 1, 8)


@dataclass(frozen=True)
class MaskFile:
    """A layer's mask: one channel of an image file (the first unless named)."""

    path: Path
    channel: str | int | None = None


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

        def decoded(pixels: np.ndarray, path: Path) -> np.ndarray:
            """A block of ``path``'s pixels as unit normals. A block that does not decode
            is reported for the whole file (how many texels, the first), as a whole read is."""
            options = dict(convention=convention, encoding=encoding, repair=repair)
            try:
                return decode(pixels, **options, source=str(path), copy=False, compiled=False)
            except InputError:
                read_normals(path, **options)
                raise

        def fold_block(block: list[np.ndarray]) -> np.ndarray:
            normals = [decoded(pixels, source.path)
                       for pixels, source in zip(block, sources[:count + 1])]
            planes = iter(block[count + 1:])
            weight_maps = [None if mask is None else mask_channel(next(planes), mask.channel,
                                                                  mask.path)
                           for mask in masks]
            out = blend_stack(normals[0], normals[1:], method, weights=weights,
                              masks=weight_maps)
            return encode(out, convention=convention, encoding=encoding)

        def fold(strip: list[np.ndarray]) -> np.ndarray:
            out = np.empty(strip[0].shape[:2] + (3,), np.float32)
            for top in range(0, out.shape[0], FOLD_ROWS):
                out[top:top + FOLD_ROWS] = fold_block([pixels[top:top + FOLD_ROWS]
                                                       for pixels in strip])
            return out

        with image_writer(output, (height, width, 3), bits=bits,
                          compression=compression) as writer:
            _pipeline(range(0, height, rows), read, fold, writer.write_rows)
    return Path(output)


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
