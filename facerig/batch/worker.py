"""One frame of a bake, as any worker runs it: in this process, a local worker process
or a Dask worker. Every argument is plain data (it travels by pickle); each process
builds its :class:`~facerig.engine.LayerStack` once, on its first frame, checks that the
rig and maps it read still hash as the plan recorded (see :mod:`facerig.batch.manifest`),
and keeps it for every later frame of the same rig and inputs. A UDIM rig's frames come
tile by tile, each tile a stack of its own, so a process holds one tile's maps at a time.
"""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from facerig.batch.manifest import FileRecord, check_unchanged, record_file
from facerig.batch.outputs import FrameFormat, write_frame
from facerig.errors import FacerigError, InputError

if TYPE_CHECKING:
    from facerig.engine import Compositor

__all__ = ["StackSpec", "FrameTask", "FrameResult", "run_frame"]


@dataclass(frozen=True)
class StackSpec:
    """What a worker needs to build its stack: the rig file, the channels, ``repair``;
    ``hashes`` (absolute path and sha256 of the rig and each map, as planned) are checked
    once the stack is read and key the stacks a long-lived worker keeps, and ``threads``
    (None: leave as is) caps the threads each worker process uses."""

    rig: str
    channels: tuple[str, ...]
    repair: bool
    hashes: tuple[tuple[str, str], ...]
    threads: int | None = None


@dataclass(frozen=True)
class FrameTask:
    """One frame to bake: its number, its layer weights, each channel's file, and its
    UDIM tile (None: the rig has none)."""

    frame: int
    weights: tuple[tuple[str, float], ...]
    outputs: tuple[tuple[str, str], ...]
    tile: int | None = None


@dataclass(frozen=True)
class FrameResult:
    """A frame baked: its number, each channel's file (absolute paths), the worker (host
    and process), the seconds taken, and its tile."""

    frame: int
    files: dict[str, FileRecord]
    worker: str
    seconds: float
    tile: int | None = None


# per process: the compositor of the stack last built, and a lock for its callers
_stacks: dict[tuple, tuple[Compositor, threading.Lock]] = {}
_lock = threading.Lock()


def _limit_threads(threads: int) -> None:
    """Cap OpenImageIO's and numba's threads in a worker process, so that N workers on
    N cores do not each start N threads."""
    import OpenImageIO as oiio

    os.environ.setdefault("NUMBA_NUM_THREADS", str(threads))
    oiio.attribute("threads", threads)
    oiio.attribute("exr_threads", threads)


def _stack(spec: StackSpec, tile: int | None) -> tuple[Compositor, threading.Lock]:
    from facerig.engine import Compositor, LayerStack
    from facerig.rig import load_rig

    key = (spec.rig, spec.channels, spec.repair, spec.hashes, tile)
    with _lock:
        if key not in _stacks:
            if spec.threads is not None:
                _limit_threads(spec.threads)
            _stacks.clear()  # one rig (tile) at a time: a long-lived worker piles up none
            rig = load_rig(spec.rig)
            stack = LayerStack.from_rig(rig if tile is None else rig.tile(tile),
                                        channels=spec.channels, repair=spec.repair)
            read = {os.path.abspath(path) for path in [spec.rig, *stack.files()]}
            # what was read is what the manifest records (another tile's files are not read)
            check_unchanged({path: sha for path, sha in spec.hashes
                             if os.path.abspath(path) in read})
            _stacks[key] = (Compositor(stack, channels=spec.channels), threading.Lock())
        return _stacks[key]


def _name(task: FrameTask) -> str:
    """The frame as errors name it: ``frame 12``, or ``frame 12 of tile 1002``."""
    return f"frame {task.frame}" + ("" if task.tile is None else f" of tile {task.tile}")


def run_frame(spec: StackSpec, encoding: FrameFormat, task: FrameTask) -> FrameResult:
    """Composite one frame and write each channel's file atomically.

    Errors come back as plain :class:`InputError` / :class:`FacerigError` with the
    message only, so that they cross process boundaries whatever their own type holds.
    """
    start = time.perf_counter()
    try:
        compositor, lock = _stack(spec, task.tile)
        with lock:  # a Compositor keeps the previous frame: one caller at a time
            frame = compositor(dict(task.weights))
        outputs = {channel: Path(path) for channel, path in task.outputs}
        write_frame(outputs, frame, encoding)
        files = {channel: record_file(path) for channel, path in outputs.items()}
    except InputError as exc:
        raise InputError(f"{_name(task)}: {exc}") from None
    except FacerigError as exc:
        raise FacerigError(f"{_name(task)}: {exc}") from None
    except OSError as exc:
        raise FacerigError(f"{_name(task)}: {exc}") from None
    return FrameResult(task.frame, files, f"{os.uname().nodename}:{os.getpid()}",
                       time.perf_counter() - start, task.tile)

