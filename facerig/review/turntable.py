"""Turntables: the head turning under lights fixed to the camera (or to the head) while a
performance plays through the engine, written as a PNG sequence, an MP4, a GIF and a
contact sheet. The lights are the studio rig or an HDR environment (:mod:`.environment`).

One :class:`~facerig.review.renderer.Renderer` (one GL context) draws every frame. A frame
is one or more panels side by side: the expression, or neutral beside it (``split``), or
the same weights through several blend methods (``methods``), each labelled.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.files import ensure_folder
from facerig.io.images import write_image
from facerig.io.sequences import parse_sequence
from facerig.maps.blend import resolve
from facerig.review.contactsheet import Card, contact_sheet, labelled
from facerig.review.framing import frame_mesh
from facerig.review.lights import STUDIO, LightRig
from facerig.review.meshes import load_mesh
from facerig.review.renderer import VIEWS, Renderer
from facerig.review.tangents import SurfaceMesh
from facerig.review.video import movies

__all__ = [
    "MAX_FRAMES", "Turntable", "pick_frames", "weight_notes", "render_turntable", "compare_strip",
    "check_output",
]

MAX_FRAMES = 100_000
_GREY = 0.45  # linear albedo where the maps hold none
_SHEET_CARDS = 12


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


def pick_frames(frames: np.ndarray, count: int | None) -> np.ndarray:
    """``count`` of ``frames`` spread evenly from first to last (all of them when None)."""
    frames = np.asarray(frames)
    if count is None:
        return frames
    return frames[np.rint(np.linspace(0, len(frames) - 1, count)).astype(int)]


def weight_notes(weights: Mapping[str, float], *, limit: int = 4) -> list[str]:
    """The strongest non-zero weights, one ``name 0.00`` line each."""
    shown = sorted(((w, n) for n, w in weights.items() if abs(w) > 5e-3), reverse=True)
    return [f"{name} {weight:.2f}" for weight, name in shown[:limit]] or ["neutral"]


class _Maps:
    """Each panel's maps for a frame's weights: the engine's, or fixed maps."""

    def __init__(self, stack, normal, albedo, methods: Sequence[str], split: bool):
        from facerig.engine import Compositor, LayerStack

        self.fixed = stack is None
        if self.fixed:
            self.labels = ("maps",)
            self._fixed = {"normal": normal, "albedo": albedo}
            return
        self.channels = ("normal", "albedo") if "albedo" in stack.channels else ("normal",)
        if methods:
            stacks = {resolve(m): LayerStack(stack.base, stack.layers, method=m, rig=stack.rig)
                      for m in methods}
            self.labels = tuple(stacks)
        else:
            stacks = {stack.method: stack}
            self.labels = ("neutral", "expression") if split else (stack.method,)
        self._split = split and not methods
        self._compositors = [Compositor(s, channels=self.channels) for s in stacks.values()]

    def __call__(self, weights: Mapping[str, float]) -> list[dict[str, np.ndarray]]:
        if self.fixed:
            return [self._fixed]
        if self._split:
            compositor = self._compositors[0]
            return [compositor({}), compositor(weights)]
        return [compositor(weights) for compositor in self._compositors]


def _panels(renderer: Renderer, framing, labels: Sequence[str],
            panel_maps: Sequence[Mapping[str, np.ndarray]], yaw: float, view: str
            ) -> list[np.ndarray]:
    """Each panel's maps drawn at ``yaw``; labelled where there are several."""
    panels = []
    for label, frame_maps in zip(labels, panel_maps):
        renderer.set_maps(normal=frame_maps["normal"],
                          albedo=frame_maps.get("albedo", np.full((1, 1, 3), _GREY)))
        image = renderer.render(framing, yaw=yaw, view=view)
        panels.append(labelled(image, label) if len(labels) > 1 else image)
    return panels


def compare_strip(stack, weights: Mapping[str, float], methods: Sequence[str], *,
                  mesh: SurfaceMesh | None = None, size: int = 384, frame: str = "face",
                  yaw: float = 25.0, lights: LightRig = STUDIO) -> np.ndarray:
    """One frame's weights through each blend method, side by side and labelled (HxWx3),
    under ``lights`` (see :func:`render_turntable`)."""
    mesh = load_mesh() if mesh is None else mesh
    maps = _Maps(stack, None, None, methods, False)
    with Renderer(mesh, size, lights=lights) as renderer:
        panels = _panels(renderer, frame_mesh(mesh.positions, frame), maps.labels,
                         maps(weights), yaw, "shaded")
    return np.concatenate(panels, axis=1)


def check_output(output: str | os.PathLike):
    """The parsed sequence template of a turntable; refuses one that is not a PNG sequence."""
    sequence = parse_sequence(output)
    if sequence.suffix != ".png":
        raise InputError(f"{output}: a turntable is a PNG sequence; end the template in .png")
    if sequence.has_channel:
        raise InputError(f"{output}: a turntable has no channels; remove {{channel}}")
    return sequence


def render_turntable(
    output: str | os.PathLike,
    *,
    mesh: SurfaceMesh | None = None,
    stack=None,
    table=None,
    normal: np.ndarray | None = None,
    albedo: np.ndarray | None = None,
    count: int = 48,
    turn: float = 360.0,
    swing: float | None = None,
    size: int = 512,
    frame: str = "face",
    methods: Sequence[str] = (),
    split: bool = False,
    view: str = "shaded",
    fps: float = 24.0,
    lights: LightRig = STUDIO,
    progress: Callable[[str], None] | None = None,
) -> Turntable:
    """Render a turntable to the PNG sequence ``output`` (``out/turntable.####.png``), with
    the MP4, GIF and contact sheet beside it (``turntable.mp4``, ``.gif``, ``.sheet.png``).

    Either ``stack`` (an engine ``LayerStack``) and ``table`` (a ``WeightTable`` holding one
    row per turntable frame: ``count`` is then its length), or a fixed ``normal`` map (unit
    OpenGL normals) and optional ``albedo`` (linear) shown for ``count`` frames. The mesh
    (default: the bundled head) turns ``turn`` degrees over the sequence (0 holds it still),
    right-handed about +Y (the face turns towards the viewer's right first); or, with
    ``swing``, sways ``swing`` degrees to each side and back once, the face always in view
    (a take's expressions need not peak while the back of the head is shown). ``lights``:
    the studio rig by default, or :func:`~facerig.review.lights.environment_rig`.
    """
    sequence = check_output(output)
    if view not in VIEWS:
        raise InputError(f"unknown view {view!r}; expected one of {', '.join(VIEWS)}")
    if (stack is None) == (normal is None) or (stack is None) != (table is None):
        raise InputError("render_turntable takes a stack and its weight table, or fixed maps")
    if table is not None:
        count = len(table.frames)
        numbers = [int(f) for f in table.frames]
        rows = [{name: float(values[i]) for name, values in table.weights.items()}
                for i in range(count)]
    else:
        numbers, rows = list(range(1, count + 1)), [{}] * count
    if not 0 < count <= MAX_FRAMES:
        raise InputError(f"a turntable of {count} frames: expected 1 to {MAX_FRAMES}")
    if albedo is None and stack is None:
        albedo = np.full((1, 1, 3), _GREY, np.float32)
    mesh = load_mesh() if mesh is None else mesh
    maps = _Maps(stack, normal, albedo, methods, split)
    framing = frame_mesh(mesh.positions, frame)
    yaws = [turn * i / count if swing is None else swing * float(np.sin(2 * np.pi * i / count))
            for i in range(count)]
    every = max(1, -(-count // _SHEET_CARDS))  # every k-th frame on the contact sheet
    written, cards = [], []
    compose = render = 0.0
    mp4, gif = sequence.beside(".mp4"), sequence.beside(".gif")
    with Renderer(mesh, size, lights=lights) as renderer:  # no GL, no output folder
        ensure_folder(sequence.path(1).parent)
        with movies(mp4, gif, fps, count) as add_to_movies:
            for index, (yaw, weights) in enumerate(zip(yaws, rows)):
                started = time.perf_counter()
                panel_maps = maps(weights)
                composed = time.perf_counter()
                panels = _panels(renderer, framing, maps.labels, panel_maps, yaw, view)
                render += time.perf_counter() - composed
                compose += composed - started
                image = np.concatenate(panels, axis=1)
                written.append(write_image(sequence.path(index + 1), image, bits=8,
                                           colorspace="sRGB"))
                add_to_movies(image)
                if index % every == 0:
                    cards.append(Card(f"{index + 1:04d}  frame {numbers[index]}  yaw {yaw:.0f}",
                                      panels, weight_notes(weights) if stack is not None else ()))
                if progress is not None:
                    progress(f"frame {index + 1}/{count} (take frame {numbers[index]}, "
                             f"yaw {yaw:.0f})")
    sheet = write_image(sequence.beside(".sheet.png"),
                        contact_sheet(cards, columns=4 if len(maps.labels) == 1 else 2,
                                      tile=192), bits=8, colorspace="sRGB")
    return Turntable(
        frames=tuple(written), mp4=mp4, gif=gif, sheet=sheet, pattern=sequence.pattern(),
        yaws=tuple(yaws), numbers=tuple(numbers), weights=tuple(rows), panels=maps.labels,
        size=size, turn=turn if swing is None else 0.0,
        seconds={"compose": compose / count, "render": render / count},
    )
