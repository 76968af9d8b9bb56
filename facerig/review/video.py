"""Moving pictures of a frame sequence, written as the frames arrive: an H.264 MP4 (the
ffmpeg that imageio-ffmpeg ships) and a looping GIF (Pillow), each replaced atomically when
complete.

The MP4 streams every frame to ffmpeg; the GIF keeps at most :data:`GIF_FRAMES` of them
(every k-th, each shown k times as long), 1 byte a pixel, so a long sequence stays small.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import numpy as np

from facerig.errors import FacerigError
from facerig.io.files import atomic_target

__all__ = ["GIF_FRAMES", "to_bytes", "movies"]

GIF_FRAMES = 240


def to_bytes(image: np.ndarray) -> np.ndarray:
    """HxWx3 0..1 floats (already sRGB) as uint8, rounded; uint8 frames as they are."""
    if image.dtype == np.uint8:
        return image[..., :3]
    return np.rint(np.clip(image[..., :3], 0.0, 1.0) * 255).astype(np.uint8)


def _even(frame: np.ndarray) -> np.ndarray:
    """Pad to even sides with the edge pixels (4:2:0 video halves both)."""
    height, width = frame.shape[:2]
    return np.pad(frame, ((0, height % 2), (0, width % 2), (0, 0)), mode="edge")


@contextmanager
def movies(mp4: str | os.PathLike, gif: str | os.PathLike, fps: float, count: int
           ) -> Iterator[Callable[[np.ndarray], None]]:
    """Yield ``add(frame)``; on leaving, ``mp4`` (H.264, yuv420p, fast start: plays in
    browsers) and ``gif`` hold the ``count`` frames added, at ``fps``."""
    import imageio_ffmpeg
    from PIL import Image

    every = max(1, -(-count // GIF_FRAMES))
    pictures: list = []
    writer = None
    added = 0

    def add(frame: np.ndarray) -> None:
        nonlocal writer, added
        pixels = np.ascontiguousarray(_even(to_bytes(frame)))
        if writer is None:
            writer = imageio_ffmpeg.write_frames(
                str(tmp), (pixels.shape[1], pixels.shape[0]), fps=fps, codec="libx264",
                pix_fmt_out="yuv420p", macro_block_size=1, quality=None,
                output_params=["-crf", "18", "-preset", "medium", "-movflags", "+faststart"])
            writer.send(None)
        try:
            writer.send(pixels)
        except (OSError, RuntimeError) as exc:
            raise FacerigError(f"{mp4}: ffmpeg failed writing the video ({exc})") from exc
        if added % every == 0:
            pictures.append(Image.fromarray(to_bytes(frame)).quantize(
                256, method=Image.Quantize.MEDIANCUT))
        added += 1

    with atomic_target(mp4) as tmp:
        try:
            yield add
        finally:
            if writer is not None:
                writer.close()
        if not pictures:
            raise FacerigError(f"{mp4}: no frames to write")
    with atomic_target(gif) as tmp_gif:
        pictures[0].save(tmp_gif, format="GIF", save_all=True, append_images=pictures[1:],
                         duration=max(20, round(1000 * every / fps)), loop=0, disposal=1)
