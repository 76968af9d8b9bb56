"""Writes on threads (facerig.io.writepool): they land as the calling thread's would (held
back inside staged(), refused over an input), the first failure raises at the block's end
with nothing landed, and no more than the queue's worth of work waits."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest

from facerig.errors import InputError
from facerig.io.files import inputs_kept, note_input, staged, write_text
from facerig.io.images import read_image, write_image
from facerig.io.writepool import write_pool


def test_images_written_on_threads_read_back_as_written(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    images = [rng.uniform(0, 1, (16, 24, 3)).astype(np.float32) for _ in range(6)]
    with write_pool(2) as submit:
        writes = [submit(write_image, tmp_path / f"i{n}.exr", image, bits="32")
                  for n, image in enumerate(images)]
    assert [w.result() for w in writes] == [tmp_path / f"i{n}.exr" for n in range(6)]
    for n, image in enumerate(images):
        np.testing.assert_array_equal(read_image(tmp_path / f"i{n}.exr"), image)


def test_inside_staged_the_threads_writes_wait_for_the_block(tmp_path: Path) -> None:
    with staged():
        with write_pool(2) as submit:
            for n in range(4):
                submit(write_text, tmp_path / f"t{n}.txt", f"{n}\n")
        assert not list(tmp_path.glob("t*.txt"))  # written, held back
    assert sorted(p.read_text() for p in tmp_path.glob("t*.txt")) == ["0\n", "1\n", "2\n", "3\n"]


def test_a_failed_write_raises_at_the_end_and_nothing_lands(tmp_path: Path) -> None:
    def fail() -> None:
        raise InputError("disk said no")

    with pytest.raises(InputError, match="disk said no"), staged():
        with write_pool(1) as submit:
            submit(write_text, tmp_path / "a.txt", "a")
            submit(fail)
            submit(write_text, tmp_path / "b.txt", "b")
    assert not list(tmp_path.iterdir())


def test_a_thread_may_not_write_over_an_input(tmp_path: Path) -> None:
    source = write_text(tmp_path / "in.txt", "keep")
    with inputs_kept(), pytest.raises(InputError, match="would write over"):
        note_input(source, "the rig")
        with write_pool(2) as submit:
            submit(write_text, source, "lost")
    assert source.read_text() == "keep"


def test_no_more_than_the_queue_waits(tmp_path: Path) -> None:
    """Two threads and room for three: a fourth piece of work is handed over only once one
    of the first has finished, so at most three are ever in hand."""
    held, most, lock = 0, 0, threading.Lock()

    def slow() -> None:
        nonlocal held
        time.sleep(0.02)
        with lock:
            held -= 1

    with write_pool(2, queued=3) as submit:
        for _ in range(12):
            submit(slow)
            with lock:
                held += 1
                most = max(most, held)
    assert held == 0
    assert most <= 3
