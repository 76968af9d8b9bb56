"""Turntables: the head turning under lights fixed to the camera (or to the head) while a
performance plays through the engine and, where the head has shapes, moves its face,
written as a PNG sequence, an MP4, a GIF and a contact sheet. The lights are the studio rig
or an HDR environment (:mod:`.environment`).

A turntable is a frame source (:mod:`.frames`: a take through the engine, or fixed maps)
and a head's motion (:mod:`.motion`) played into sinks (:mod:`.sinks`); :func:`play`
composes any of them, :func:`render_turntable` the usual four. Frames are drawn by one
:class:`~facerig.review.renderer.Renderer` (one GL context), or by ``workers`` processes
or Dask tasks (:mod:`facerig.workers`), each with a renderer of its own; the sinks take
the frames in order whoever drew them, so the files hold the same bytes.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator, Mapping, Sequence
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from facerig import workers as pool
from facerig.errors import InputError
from facerig.heads import SurfaceMesh
from facerig.io.sequences import SequencePath, parse_sequence
from facerig.review.frames import (Frame, FrameSource, Panels, Shot, draw_frame, render_panels,
                                   shoot)
from facerig.review.framing import Framing, frame_mesh
from facerig.review.lights import STUDIO, LightRig
from facerig.review.motion import Motion
from facerig.review.renderer import Renderer
from facerig.review.sinks import ContactSheet, Movies, PngSequence, Progress, Sink

if TYPE_CHECKING:
    from facerig.engine import LayerStack

__all__ = ["Turntable", "Drawing", "check_output", "frames_of", "play", "render_turntable",
           "compare_strip"]

#: Frames a worker draws per task: enough to pay for a task's trip, few enough that the
#: frames reach the sinks soon and in order.
CHUNK = 4


@dataclass(frozen=True)
class Turntable:
    """What a turntable wrote, and what each frame showed."""

    frames: tuple[Path, ...]
    mp4: Path
    gif: Path
    sheet: Path
    pattern: str
    yaws: tuple[float, ...]
    numbers: tuple[int, ...]  # the take's frame shown at each turntable frame
    weights: tuple[dict[str, float], ...]
    panels: tuple[str, ...]
    size: int
    turn: float  # degrees over the sequence (0 where it swings)
    seconds: dict[str, float] = field(default_factory=dict)  # per frame: compose, render


def check_output(output: str | os.PathLike) -> SequencePath:
    """The parsed sequence template of a turntable; refuses one that is not a PNG sequence."""
    sequence = parse_sequence(output)
    if sequence.suffix != ".png":
        raise InputError(f"{output}: a turntable is a PNG sequence; end the template in .png")
    if sequence.has_channel:
        raise InputError(f"{output}: a turntable has no channels; remove {{channel}}")
    return sequence


@dataclass(frozen=True)
class Drawing:
    """Everything a worker needs to draw frames of a turntable, sent to it once: the
    source, the head's motion, the shot, the lights, and the threads each worker's GL
    driver may start (None: the driver's own choice)."""

    source: FrameSource
    motion: Motion
    shot: Shot
    lights: LightRig
    threads: int | None = None
    token: str = field(default_factory=lambda: uuid.uuid4().hex)

    def framing(self) -> Framing:
        """The camera's framing, from the neutral surface: it holds still as the face moves."""
        return frame_mesh(self.motion.neutral.positions, self.shot.frame)

    def renderer(self) -> Renderer:
        return Renderer(self.motion.neutral, self.shot.size, lights=self.lights,
                        paint=self.motion.paint)


# per worker process: the drawing last set up, its renderer and framing
_drawn: dict[str, tuple[Renderer, Framing]] = {}


def _draw(drawing: Drawing, indices: tuple[int, ...]) -> list[Frame]:
    """Frames ``indices`` of ``drawing``, by this process's renderer for it (made on the
    first task; a worker keeps one drawing's renderer at a time)."""
    if drawing.token not in _drawn:
        for renderer, _ in _drawn.values():
            renderer.close()
        _drawn.clear()
        if drawing.threads is not None:  # read by Mesa's CPU driver when a context is made
            os.environ["LP_NUM_THREADS"] = str(drawing.threads)
        _drawn[drawing.token] = (drawing.renderer(), drawing.framing())
    renderer, framing = _drawn[drawing.token]
    return [draw_frame(drawing.source, renderer, framing, drawing.shot, index, drawing.motion)
            for index in indices]


def _in_order(results: Iterator[list[Frame]]) -> Iterator[Frame]:
    """Frames arriving in any order, passed on in the order of their index."""
    waiting: dict[int, Frame] = {}
    due = 0
    for frames in results:
        waiting.update((frame.index, frame) for frame in frames)
        while due in waiting:
            yield waiting.pop(due)
            due += 1


def frames_of(drawing: Drawing, *, workers: int = 1, dask: str | None = None
              ) -> Iterator[Frame]:
    """Every frame of ``drawing`` in order: drawn by one renderer in this process
    (``workers`` 1, no ``dask``), by ``workers`` spawned processes, or as Dask tasks at
    ``dask`` (``local`` or ``tcp://HOST:PORT``, see :func:`facerig.workers.dask_client`).

    Local workers check that GL works here before any is started."""
    if workers < 1:
        raise InputError(f"--workers {workers}: expected at least 1")
    count = len(drawing.source)
    if dask is None and (workers == 1 or count == 1):
        with drawing.renderer() as renderer:
            yield from shoot(drawing.source, renderer, drawing.framing(), drawing.shot,
                             drawing.motion)
        return
    from dataclasses import replace

    from facerig.gl import GLContext

    workers = min(workers, count)
    drawing = replace(drawing, threads=pool.threads_per_worker(workers))
    chunks = [tuple(range(first, min(count, first + CHUNK))) for first in range(0, count, CHUNK)]
    if dask is None:
        GLContext().close()  # without GL, the error comes before any worker starts
        yield from _in_order(pool.run_local(_draw, chunks, workers, shared=drawing))
        return
    with pool.dask_client(dask, workers, verb="turntable") as client:
        keys = [f"facerig-turntable-{drawing.token[:8]}-{chunk[0]}" for chunk in chunks]
        yield from _in_order(pool.run_dask(client, _draw, chunks, keys, shared=drawing))


def play(source: FrameSource, sinks: Sequence[Sink], *,
         mesh: SurfaceMesh | Motion | None = None, shot: Shot = Shot(),
         lights: LightRig = STUDIO, workers: int = 1, dask: str | None = None
         ) -> dict[str, float]:
    """Draw every frame of ``source`` on ``mesh`` (a still surface, a head's
    :class:`~facerig.review.motion.Motion`; default: the bundled head, still), as ``shot``
    shoots it under ``lights``, into each of ``sinks`` in turn, on ``workers`` processes
    or ``dask`` (see :func:`frames_of`); the seconds per frame spent composing maps (and
    deforming the head) and rendering them (``compose``, ``render``).

    The first frame is drawn before any sink is entered: without GL, no output is begun.
    """
    motion = Motion.of(mesh)
    if motion.moving and len(motion.weights) != len(source):
        raise InputError(f"{len(motion.weights)} rows of shape weights for a turntable of "
                         f"{len(source)} frames")
    frames = frames_of(Drawing(source, motion, shot, lights), workers=workers, dask=dask)
    compose = render = 0.0
    with ExitStack() as entered:
        first = next(frames)
        opened = [entered.enter_context(sink) for sink in sinks]
        for frame in _chain(first, frames):
            compose += frame.compose
            render += frame.render
            for sink in opened:
                sink.add(frame)
    return {"compose": compose / len(source), "render": render / len(source)}


def _chain(first: Frame, rest: Iterator[Frame]) -> Iterator[Frame]:
    yield first
    yield from rest


def render_turntable(
    output: str | os.PathLike,
    source: FrameSource,
    *,
    mesh: SurfaceMesh | Motion | None = None,
    shot: Shot = Shot(),
    lights: LightRig = STUDIO,
    fps: float = 24.0,
    progress: bool = False,
    workers: int = 1,
    dask: str | None = None,
) -> Turntable:
    """Play ``source`` (see :func:`play`) into the PNG sequence ``output``
    (``out/turntable.####.png``), with the MP4, GIF and contact sheet beside it
    (``turntable.mp4``, ``.gif``, ``.sheet.png``), and a progress bar where ``progress``.
    ``lights``: the studio rig by default, or :func:`~facerig.review.lights.environment_rig`.
    """
    sequence = check_output(output)
    count = len(source)
    pngs = PngSequence(sequence)
    films = Movies(sequence.beside(".mp4"), sequence.beside(".gif"), fps, count)
    sheet = ContactSheet(sequence.beside(".sheet.png"), count, len(source.labels))
    sinks: list[Sink] = [pngs, films, sheet]
    if progress:
        sinks.append(Progress(count))
    seconds = play(source, sinks, mesh=mesh, shot=shot, lights=lights, workers=workers,
                   dask=dask)
    return Turntable(
        frames=tuple(pngs.paths), mp4=films.mp4, gif=films.gif, sheet=sheet.path,
        pattern=sequence.pattern(), yaws=tuple(shot.yaws(count)), numbers=source.numbers,
        weights=source.weights, panels=source.labels, size=shot.size,
        turn=shot.turn if shot.swing is None else 0.0, seconds=seconds,
    )


def compare_strip(stack: LayerStack, weights: Mapping[str, float], methods: Sequence[str], *,
                  mesh: SurfaceMesh | Motion | None = None, surface: SurfaceMesh | None = None,
                  shot: Shot = Shot(size=384), yaw: float = 25.0, lights: LightRig = STUDIO
                  ) -> np.ndarray:
    """One frame's weights through each blend method, side by side and labelled (HxWx3),
    at ``yaw`` as ``shot`` frames and views it (its turn aside), under ``lights``, on
    ``surface`` (that frame's, where the head moves) or the neutral's."""
    motion = Motion.of(mesh)
    panels = Panels(stack, methods)
    framing = frame_mesh(motion.neutral.positions, shot.frame)
    with Renderer(motion.neutral, shot.size, lights=lights, paint=motion.paint) as renderer:
        images = render_panels(renderer, framing, panels.labels, panels(weights), yaw,
                               shot.view, [surface] * len(panels.labels) if surface else [])
    return np.concatenate(images, axis=1)
