"""Moving pictures of a frame sequence: an H.264 MP4 (the ffmpeg that imageio-ffmpeg ships)
and a looping GIF (Pillow), both written atomically."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from facerig.errors import FacerigError
from facerig.io.files import atomic_target

__all__ = ["to_bytes", "write_mp4", "write_gif"]


def to_bytes(image: np.ndarray) -> np.ndarray:
    """HxWx3 0..1 floats (already sRGB) as uint8, rounded; uint8 frames as they are."""
    if image.dtype == np.uint8:
        return image[..., :3]
    return np.rint(np.clip(image[..., :3], 0.0, 1.0) * 255).astype(np.uint8)


def _even(frame: np.ndarray) -> np.ndarray:
    """Pad to even sides with the edge pixels (4:2:0 video halves both)."""
    height, width = frame.shape[:2]
    return np.pad(frame, ((0, height % 2), (0, width % 2), (0, 0)), mode="edge")


def write_mp4(path: str | os.PathLike, frames: Sequence[np.ndarray], fps: float) -> Path:
    """H.264, yuv420p, fast start: plays in browsers and players everywhere."""
    import imageio_ffmpeg

    path = Path(path)
    first = _even(to_bytes(frames[0]))
    with atomic_target(path) as tmp:
        writer = imageio_ffmpeg.write_frames(
            str(tmp), (first.shape[1], first.shape[0]), fps=fps, codec="libx264",
            pix_fmt_out="yuv420p", macro_block_size=1, quality=None,
            output_params=["-crf", "18", "-preset", "medium", "-movflags", "+faststart"])
        try:
            writer.send(None)
            for frame in frames:
                writer.send(np.ascontiguousarray(_even(to_bytes(frame))))
        except (OSError, RuntimeError) as exc:
            raise FacerigError(f"{path}: ffmpeg failed writing the video ({exc})") from exc
        finally:
            writer.close()
    return path


def write_gif(path: str | os.PathLike, frames: Sequence[np.ndarray], fps: float) -> Path:
    """A looping GIF, each frame on its own 256-colour palette."""
    from PIL import Image

    path = Path(path)
    pictures = [Image.fromarray(to_bytes(frame)).quantize(256, method=Image.Quantize.MEDIANCUT)
                for frame in frames]
    with atomic_target(path) as tmp:
        pictures[0].save(tmp, format="GIF", save_all=True, append_images=pictures[1:],
                         duration=max(20, round(1000 / fps)), loop=0, disposal=1)
    return path
