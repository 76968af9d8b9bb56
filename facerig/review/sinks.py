"""Where turntable frames go: a PNG sequence, the movies, a contact sheet, a progress bar,
or a list in memory.

Each sink is a context manager that takes :class:`~facerig.review.frames.Frame` objects
one at a time (``add``) and finishes its files on leaving; a verb composes the ones it
wants (:func:`facerig.review.turntable.play`).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from contextlib import AbstractContextManager
from pathlib import Path
from typing import Protocol

import numpy as np

from facerig.io.files import ensure_folder
from facerig.io.images import write_image
from facerig.io.sequences import SequencePath
from facerig.review.contactsheet import Card, contact_sheet
from facerig.review.frames import Frame
from facerig.review.video import movies

__all__ = ["Sink", "PngSequence", "Movies", "ContactSheet", "Progress", "Kept"]

_SHEET_CARDS = 12


class Sink(Protocol):
    """Takes frames in order while entered; its files are complete once it is left."""

    def __enter__(self) -> Sink: ...

    def __exit__(self, *exc_info: object) -> bool | None: ...

    def add(self, frame: Frame) -> None: ...


class PngSequence:
    """Each frame as an 8-bit sRGB PNG, numbered from 1 (``paths`` lists them)."""

    def __init__(self, sequence: SequencePath) -> None:
        self.sequence = sequence
        self.paths: list[Path] = []

    def __enter__(self) -> PngSequence:
        ensure_folder(self.sequence.path(1).parent)
        return self

    def __exit__(self, *exc_info: object) -> None:
        return None

    def add(self, frame: Frame) -> None:
        self.paths.append(write_image(self.sequence.path(frame.index + 1), frame.image,
                                      bits=8, colorspace="sRGB"))


class Movies:
    """The MP4 and GIF of ``count`` frames at ``fps`` (:func:`facerig.review.video.movies`)."""

    def __init__(self, mp4: str | os.PathLike, gif: str | os.PathLike, fps: float,
                 count: int) -> None:
        self.mp4, self.gif = Path(mp4), Path(gif)
        self._movies: AbstractContextManager[Callable] = movies(mp4, gif, fps, count)
        self._add: Callable | None = None

    def __enter__(self) -> Movies:
        self._add = self._movies.__enter__()
        return self

    def __exit__(self, *exc_info: object) -> bool | None:
        return self._movies.__exit__(*exc_info)

    def add(self, frame: Frame) -> None:
        self._add(frame.image)


class ContactSheet:
    """Every k-th of ``count`` frames (at most twelve cards), its panels titled with the
    frame, the take's frame and the yaw, its notes below; written to ``path`` on leaving,
    four cards to a row, or two where frames hold ``panels`` > 1."""

    def __init__(self, path: str | os.PathLike, count: int, panels: int = 1) -> None:
        self.path = Path(path)
        self._every = max(1, -(-count // _SHEET_CARDS))
        self._columns = 4 if panels == 1 else 2
        self._cards: list[Card] = []

    def __enter__(self) -> ContactSheet:
        return self

    def __exit__(self, exc_type: object, *exc_info: object) -> None:
        if exc_type is None:
            self.path = write_image(self.path, contact_sheet(self._cards, columns=self._columns,
                                                             tile=192),
                                    bits=8, colorspace="sRGB")

    def add(self, frame: Frame) -> None:
        if frame.index % self._every == 0:
            self._cards.append(Card(f"{frame.index + 1:04d}  frame {frame.number}  "
                                    f"yaw {frame.yaw:.0f}", frame.panels, frame.notes))


class Progress:
    """A progress bar on stderr over ``count`` frames (tqdm), the take's frame and the yaw
    of the last one drawn beside it."""

    def __init__(self, count: int, desc: str = "turntable") -> None:
        self._count, self._desc = count, desc
        self._bar = None

    def __enter__(self) -> Progress:
        import sys

        from tqdm import tqdm

        self._bar = tqdm(total=self._count, unit="frame", desc=self._desc, file=sys.stderr,
                         dynamic_ncols=True, smoothing=0.1)
        return self

    def __exit__(self, *exc_info: object) -> None:
        self._bar.close()

    def add(self, frame: Frame) -> None:
        self._bar.set_postfix_str(f"take frame {frame.number}, yaw {frame.yaw:.0f}",
                                  refresh=False)
        self._bar.update(1)


class Kept:
    """Each frame's image kept in memory, in order (``images``): for figures and checks
    that look at the frames rather than write them."""

    def __init__(self) -> None:
        self.images: list[np.ndarray] = []

    def __enter__(self) -> Kept:
        return self

    def __exit__(self, *exc_info: object) -> None:
        return None

    def add(self, frame: Frame) -> None:
        self.images.append(frame.image)
