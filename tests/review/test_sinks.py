"""Where turntable frames go (facerig.review.sinks), fed hand-made frames: a numbered 8-bit
PNG per frame, read back; the movies of the frames; a contact sheet of every k-th frame,
at most twelve cards, written only when the block succeeds; a progress bar counting the
frames on stderr; the frames' images kept in memory, in order."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from facerig.io.images import read_image
from facerig.io.sequences import parse_sequence
from facerig.review.contactsheet import Card, contact_sheet
from facerig.review.frames import Frame
from facerig.review.sinks import ContactSheet, Kept, Movies, PngSequence, Progress


def _frame(index, panels=1):
    value = (index % 10) / 10 + 0.05
    image = np.full((8, 8 * panels, 3), value, np.float32)
    return Frame(index, 100 + index, 15.0 * index,
                 [np.full((8, 8, 3), value, np.float32)] * panels, image,
                 [f"note {index}"], 0.0, 0.0)


def test_png_sequence_numbers_frames_from_one_and_writes_their_pixels(tmp_path):
    sequence = parse_sequence(tmp_path / "deep" / "t.####.png")
    with PngSequence(sequence) as sink:  # entering makes the folder
        for index in range(3):
            sink.add(_frame(index))
    assert [p.name for p in sink.paths] == ["t.0001.png", "t.0002.png", "t.0003.png"]
    for index, path in enumerate(sink.paths):
        with Image.open(path) as png:
            assert png.mode == "RGB" and png.size == (8, 8)
            assert np.asarray(png)[0, 0, 0] == round(_frame(index).image[0, 0, 0] * 255)


def test_movies_hold_every_frame(tmp_path):
    import imageio_ffmpeg

    with Movies(tmp_path / "t.mp4", tmp_path / "t.gif", 10, 4) as sink:
        for index in range(4):
            sink.add(_frame(index))
    assert sum(1 for _ in imageio_ffmpeg.read_frames(str(sink.mp4))) - 1 == 4
    with Image.open(sink.gif) as gif:
        assert gif.n_frames == 4


@pytest.mark.parametrize("count, panels, cards, columns", [
    (5, 1, 5, 4),  # fewer than twelve: every frame
    (30, 1, 10, 4),  # every third: frames 0, 3, ..., 27
    (24, 2, 12, 2),  # every second, two panels a frame: two cards a row
])
def test_the_contact_sheet_holds_every_kth_frame(tmp_path, count, panels, cards, columns):
    every = max(1, -(-count // 12))
    with ContactSheet(tmp_path / "sheet.png", count, panels) as sheet:
        for index in range(count):
            sheet.add(_frame(index, panels))
    expected = contact_sheet(
        [Card(f"{i + 1:04d}  frame {100 + i}  yaw {15.0 * i:.0f}", _frame(i, panels).panels,
              [f"note {i}"]) for i in range(0, count, every)], columns=columns, tile=192)
    assert len(range(0, count, every)) == cards
    got = read_image(sheet.path)
    assert got.shape == expected.shape
    # as an 8-bit sRGB file holds it
    np.testing.assert_allclose(got, expected, atol=1 / 255 + 1e-6)


def test_a_failed_block_writes_no_sheet(tmp_path):
    with pytest.raises(RuntimeError):
        with ContactSheet(tmp_path / "sheet.png", 3) as sheet:
            sheet.add(_frame(0))
            raise RuntimeError("render failed")
    assert not (tmp_path / "sheet.png").exists()


def test_progress_counts_the_frames_on_stderr(capsys):
    with Progress(3, desc="spin") as bar:
        for index in range(3):
            bar.add(_frame(index))
    err = capsys.readouterr().err
    assert "spin" in err and "3/3" in err and "take frame 102, yaw 30" in err


def test_kept_holds_each_frames_image_in_order() -> None:
    frames = [_frame(index) for index in (2, 0, 1)]
    with Kept() as kept:
        for frame in frames:
            kept.add(frame)
    assert len(kept.images) == 3
    assert all(image is frame.image for image, frame in zip(kept.images, frames))
