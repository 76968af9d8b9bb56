"""Turntables: the head turning under lights fixed to the camera (or to the head) while a
performance plays through the engine, written as a PNG sequence, an MP4, a GIF and a
contact sheet. The lights are the studio rig or an HDR environment (:mod:`.environment`).

A turntable is a frame source (:mod:`.frames`: a take through the engine, or fixed maps)
played into sinks (:mod:`.sinks`); :func:`play` composes any of them, :func:`render_turntable`
the usual four. One :class:`~facerig.review.renderer.Renderer` (one GL context) draws every
frame.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from facerig.errors import InputError
from facerig.io.sequences import SequencePath, parse_sequence
from facerig.review.frames import FrameSource, Panels, Shot, render_panels, shoot
from facerig.review.framing import frame_mesh
from facerig.review.lights import STUDIO, LightRig
from facerig.heads import load_mesh
from facerig.review.renderer import Renderer
from facerig.review.sinks import ContactSheet, Movies, PngSequence, Progress, Sink
from facerig.heads.surface import SurfaceMesh

if TYPE_CHECKING:
    from facerig.engine import LayerStack

__all__ = ["Turntable", "check_output", "play", "render_turntable", "compare_strip"]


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


def play(source: FrameSource, sinks: Sequence[Sink], *, mesh: SurfaceMesh | None = None,
         shot: Shot = Shot(), lights: LightRig = STUDIO) -> dict[str, float]:
    """Draw every frame of ``source`` on ``mesh`` (default: the bundled head), as ``shot``
    shoots it under ``lights``, into each of ``sinks`` in turn; the seconds per frame spent
    composing maps and rendering them (``compose``, ``render``).

    The GL context is made before any sink is entered: without GL, no output is begun.
    """
    mesh = load_mesh() if mesh is None else mesh
    framing = frame_mesh(mesh.positions, shot.frame)
    compose = render = 0.0
    with Renderer(mesh, shot.size, lights=lights) as renderer, ExitStack() as entered:
        opened = [entered.enter_context(sink) for sink in sinks]
        for frame in shoot(source, renderer, framing, shot):
            compose += frame.compose
            render += frame.render
            for sink in opened:
                sink.add(frame)
    return {"compose": compose / len(source), "render": render / len(source)}


def render_turntable(
    output: str | os.PathLike,
    source: FrameSource,
    *,
    mesh: SurfaceMesh | None = None,
    shot: Shot = Shot(),
    lights: LightRig = STUDIO,
    fps: float = 24.0,
    progress: Callable[[str], None] | None = None,
) -> Turntable:
    """Play ``source`` (see :func:`play`) into the PNG sequence ``output``
    (``out/turntable.####.png``), with the MP4, GIF and contact sheet beside it
    (``turntable.mp4``, ``.gif``, ``.sheet.png``), and a line per frame to ``progress``.
    ``lights``: the studio rig by default, or :func:`~facerig.review.lights.environment_rig`.
    """
    sequence = check_output(output)
    count = len(source)
    pngs = PngSequence(sequence)
    films = Movies(sequence.beside(".mp4"), sequence.beside(".gif"), fps, count)
    sheet = ContactSheet(sequence.beside(".sheet.png"), count, len(source.labels))
    sinks: list[Sink] = [pngs, films, sheet]
    if progress is not None:
        sinks.append(Progress(progress, count))
    seconds = play(source, sinks, mesh=mesh, shot=shot, lights=lights)
    return Turntable(
        frames=tuple(pngs.paths), mp4=films.mp4, gif=films.gif, sheet=sheet.path,
        pattern=sequence.pattern(), yaws=tuple(shot.yaws(count)), numbers=source.numbers,
        weights=source.weights, panels=source.labels, size=shot.size,
        turn=shot.turn if shot.swing is None else 0.0, seconds=seconds,
    )


def compare_strip(stack: LayerStack, weights: Mapping[str, float], methods: Sequence[str], *,
                  mesh: SurfaceMesh | None = None, shot: Shot = Shot(size=384),
                  yaw: float = 25.0, lights: LightRig = STUDIO) -> np.ndarray:
    """One frame's weights through each blend method, side by side and labelled (HxWx3),
    at ``yaw`` as ``shot`` frames and views it (its motion aside), under ``lights``."""
    mesh = load_mesh() if mesh is None else mesh
    panels = Panels(stack, methods)
    with Renderer(mesh, shot.size, lights=lights) as renderer:
        images = render_panels(renderer, frame_mesh(mesh.positions, shot.frame), panels.labels,
                               panels(weights), yaw, shot.view)
    return np.concatenate(images, axis=1)
