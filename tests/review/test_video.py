"""Moving pictures (facerig.review.video): to_bytes rounding and clipping by hand; an MP4
of odd-sized frames padded to even sides with the edge pixels, its colours read back; a
GIF keeping every k-th frame past GIF_FRAMES, each shown k times as long; nothing written
when no frame comes or the block fails."""

from __future__ import annotations

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

from facerig.errors import FacerigError
from facerig.review.video import GIF_FRAMES, movies, to_bytes


def test_to_bytes_rounds_clips_and_drops_alpha():
    image = np.array([[[0.0, 1.0, 0.5, 0.3], [-0.2, 1.7, 0.25, 1.0], [0.002, 0.998, 1 / 255, 0]]],
                     np.float32)
    got = to_bytes(image)
    assert got.dtype == np.uint8 and got.shape == (1, 3, 3)
    np.testing.assert_array_equal(got, [[[0, 255, 128], [0, 255, 64], [1, 254, 1]]])
    raw = np.arange(24, dtype=np.uint8).reshape(2, 3, 4)
    np.testing.assert_array_equal(to_bytes(raw), raw[..., :3])


def _frames(count, height, width):
    rng = np.random.default_rng(0)
    colours = rng.uniform(0.1, 0.9, (count, 3)).astype(np.float32)
    return [np.broadcast_to(c, (height, width, 3)).copy() for c in colours]


def test_odd_frames_are_padded_to_even_and_read_back_in_their_colours(tmp_path):
    frames = _frames(4, 17, 23)
    # the last column and row differ, so the edge padding shows
    for frame in frames:
        frame[:, -1] = (1.0, 1.0, 1.0)
    mp4, gif = tmp_path / "t.mp4", tmp_path / "t.gif"
    with movies(mp4, gif, 10, len(frames)) as add:
        for frame in frames:
            add(frame)
    reader = imageio_ffmpeg.read_frames(str(mp4))
    meta = next(reader)
    assert tuple(meta["size"]) == (24, 18) and meta["fps"] == 10
    back = [np.frombuffer(f, np.uint8).reshape(18, 24, 3) for f in reader]
    assert len(back) == 4
    for got, frame in zip(back, frames):
        want = to_bytes(frame)
        assert np.abs(got[4:12, 4:16].astype(int) - want[4:12, 4:16]).max() <= 6
        assert got[8:12, -2:].min() > 235  # the padded column repeats the white edge
    with Image.open(gif) as picture:
        assert picture.n_frames == 4 and picture.size == (23, 17)
        assert picture.info["duration"] == 100 and picture.info["loop"] == 0
        picture.seek(2)
        got = np.asarray(picture.convert("RGB"))[5, 5]
        assert np.abs(got.astype(int) - to_bytes(frames[2])[5, 5]).max() <= 2


def test_a_long_sequence_keeps_every_kth_frame_in_the_gif(tmp_path):
    count = GIF_FRAMES + 10  # every second frame, each shown twice as long
    frames = _frames(count, 4, 4)
    mp4, gif = tmp_path / "t.mp4", tmp_path / "t.gif"
    with movies(mp4, gif, 25, count) as add:
        for frame in frames:
            add(frame)
    assert sum(1 for _ in imageio_ffmpeg.read_frames(str(mp4))) - 1 == count
    with Image.open(gif) as picture:
        assert picture.n_frames == -(-count // 2)
        assert picture.info["duration"] == 80
        picture.seek(3)  # the sequence's seventh frame
        got = np.asarray(picture.convert("RGB"))[1, 1]
        assert np.abs(got.astype(int) - to_bytes(frames[6])[1, 1]).max() <= 2


def test_no_frames_or_a_failure_writes_nothing(tmp_path):
    mp4, gif = tmp_path / "t.mp4", tmp_path / "t.gif"
    with pytest.raises(FacerigError, match="no frames"):
        with movies(mp4, gif, 10, 3):
            pass
    with pytest.raises(ValueError, match="stop"):
        with movies(mp4, gif, 10, 3) as add:
            add(_frames(1, 4, 4)[0])
            raise ValueError("stop")
    assert list(tmp_path.iterdir()) == []
