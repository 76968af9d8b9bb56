"""Turntable frames: how they are shot (:class:`Shot`), where their maps come from (a take
through the engine, or fixed maps: the two :class:`FrameSource` kinds), and :func:`shoot`,
which draws each one through an open renderer.

A frame is one or more panels side by side: the expression, or neutral beside it
(``split``), or the same weights through several blend methods (``methods``), each
labelled. What becomes of the frames (files, movies, a contact sheet) is the sinks'
business (:mod:`facerig.review.sinks`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from facerig.errors import InputError
from facerig.heads.surface import SurfaceMesh
from facerig.maps.blend import resolve
from facerig.review.contactsheet import labelled
from facerig.review.framing import FRAMES, Framing
from facerig.review.renderer import VIEWS, Renderer

if TYPE_CHECKING:  # the engine and rig are loaded when a take is made, not on import
    from facerig.curves.curve import Curve
    from facerig.engine import LayerStack
    from facerig.review.motion import Motion
    from facerig.rig import Rig
    from facerig.rig.weights import WeightTable

__all__ = [
    "MAX_FRAMES", "Shot", "Take", "FrameSource", "TakeSource", "FixedSource", "Panels",
    "Frame", "pick_frames", "weight_notes", "render_panels", "draw_frame", "shoot",
]

MAX_FRAMES = 100_000
_GREY = 0.45  # linear albedo where the maps hold none


@dataclass(frozen=True)
class Shot:
    """How each frame is shot: ``size`` pixels square per panel, the ``frame`` of the mesh's
    bounds (``face`` or ``head``), the renderer's ``view``; the head turns ``turn`` degrees
    over the sequence (0 holds it still), right-handed about +Y (the face turns towards the
    viewer's right first), or with ``swing`` sways that far to each side and back once, the
    face always in view (a take's expressions need not peak while the back of the head is
    shown)."""

    size: int = 512
    frame: str = "face"
    view: str = "shaded"
    turn: float = 360.0
    swing: float | None = None

    def __post_init__(self) -> None:
        if self.view not in VIEWS:
            raise InputError(f"unknown view {self.view!r}; expected one of {', '.join(VIEWS)}")
        if self.frame not in FRAMES:
            raise InputError(f"unknown framing {self.frame!r}; expected one of "
                             f"{', '.join(FRAMES)}")
        for name, degrees in (("turn", self.turn), ("swing", self.swing)):
            if degrees is not None and not math.isfinite(degrees):
                raise InputError(f"{name} {degrees}: expected a finite number of degrees")

    def yaw(self, index: int, count: int) -> float:
        """The head's yaw at frame ``index`` of ``count``."""
        if self.swing is None:
            return self.turn * index / count
        return self.swing * float(np.sin(2 * np.pi * index / count))

    def yaws(self, count: int) -> list[float]:
        """The head's yaw at each of ``count`` frames."""
        return [self.yaw(i, count) for i in range(count)]


@dataclass(frozen=True)
class Take:
    """A take through a rig: the rig's layer stack, the weight table of the frames shown,
    the take's name (its file, for titles), its rate, and its curves (every one, not only
    the rig's inputs: they drive a head's shapes on the table's clock)."""

    stack: LayerStack
    table: WeightTable
    name: str = ""
    fps: float = 24.0
    curves: Mapping[str, Curve] | None = None

    @property
    def rig(self) -> Rig:
        return self.stack.rig

    @classmethod
    def from_rig(cls, rig: Rig, table: WeightTable, name: str = "", fps: float = 24.0,
                 curves: Mapping[str, Curve] | None = None) -> Take:
        """The take with ``rig``'s maps loaded: normal, and albedo where the rig has one."""
        from facerig.engine import LayerStack

        channels = ("normal", "albedo") if "albedo" in rig.base else ("normal",)
        return cls(LayerStack.from_rig(rig, channels=channels), table, name, fps, curves)


def pick_frames(frames: np.ndarray, count: int | None) -> np.ndarray:
    """``count`` of ``frames`` spread evenly from first to last (all of them when None)."""
    frames = np.asarray(frames)
    if count is None:
        return frames
    if count < 1:
        raise InputError(f"a count of {count} frames: expected at least 1")
    return frames[np.rint(np.linspace(0, len(frames) - 1, count)).astype(int)]


def weight_notes(weights: Mapping[str, float], *, limit: int = 4) -> list[str]:
    """The strongest non-zero weights, one ``name 0.00`` line each."""
    shown = sorted(((w, n) for n, w in weights.items() if abs(w) > 5e-3), reverse=True)
    return [f"{name} {weight:.2f}" for weight, name in shown[:limit]] or ["neutral"]


def _check_count(count: int) -> int:
    if not 0 < count <= MAX_FRAMES:
        raise InputError(f"a turntable of {count} frames: expected 1 to {MAX_FRAMES}")
    return count


class Panels:
    """Each panel's maps for one set of weights, through the engine: ``stack`` alone, its
    neutral beside it (``split``), or the stack through each of ``methods``."""

    def __init__(self, stack: LayerStack, methods: Sequence[str] = (), split: bool = False
                 ) -> None:
        from facerig.engine import Compositor, LayerStack

        channels = ("normal", "albedo") if "albedo" in stack.channels else ("normal",)
        if methods:
            stacks = {resolve(m): LayerStack(stack.base, stack.layers, method=m, rig=stack.rig)
                      for m in methods}
            self.labels: tuple[str, ...] = tuple(stacks)
        else:
            stacks = {stack.method: stack}
            self.labels = ("neutral", "expression") if split else (stack.method,)
        self._split = split and not methods
        self._compositors = [Compositor(s, channels=channels) for s in stacks.values()]

    def __call__(self, weights: Mapping[str, float]) -> list[dict[str, np.ndarray]]:
        if self._split:
            compositor = self._compositors[0]
            return [compositor({}), compositor(weights)]
        return [compositor(weights) for compositor in self._compositors]


class FrameSource(Protocol):
    """Where each frame's maps come from: one label per panel and whether it shows the
    neutral pose (``still``), and per frame the take's frame number shown, its weights,
    its panels' maps and the notes a contact sheet shows."""

    labels: tuple[str, ...]
    still: tuple[bool, ...]
    numbers: tuple[int, ...]
    weights: tuple[dict[str, float], ...]

    def __len__(self) -> int: ...

    def maps(self, index: int) -> list[dict[str, np.ndarray]]: ...

    def notes(self, index: int) -> Sequence[str]: ...


class TakeSource:
    """A take played through the engine, one frame per row of its weight table."""

    def __init__(self, take: Take, *, methods: Sequence[str] = (), split: bool = False) -> None:
        table = take.table
        self._panels = Panels(take.stack, methods, split)
        self.labels = self._panels.labels
        self.still = (True, False) if self._panels._split else (False,) * len(self.labels)
        self.numbers = tuple(int(f) for f in table.frames)
        count = _check_count(len(self.numbers))
        self.weights = tuple({name: float(values[i]) for name, values in table.weights.items()}
                             for i in range(count))

    def __len__(self) -> int:
        return len(self.numbers)

    def maps(self, index: int) -> list[dict[str, np.ndarray]]:
        return self._panels(self.weights[index])

    def notes(self, index: int) -> Sequence[str]:
        return weight_notes(self.weights[index])


class FixedSource:
    """A fixed ``normal`` map (unit OpenGL normals) and optional ``albedo`` (linear; grey
    when None) shown for ``count`` frames."""

    labels = ("maps",)
    still = (False,)

    def __init__(self, normal: np.ndarray, albedo: np.ndarray | None = None, *,
                 count: int = 48) -> None:
        _check_count(count)
        if albedo is None:
            albedo = np.full((1, 1, 3), _GREY, np.float32)
        self._maps = {"normal": normal, "albedo": albedo}
        self.numbers = tuple(range(1, count + 1))
        self.weights = ({},) * count

    def __len__(self) -> int:
        return len(self.numbers)

    def maps(self, index: int) -> list[dict[str, np.ndarray]]:
        return [self._maps]

    def notes(self, index: int) -> Sequence[str]:
        return ()


@dataclass(frozen=True)
class Frame:
    """One drawn frame: its index (from 0), the take's frame it shows, the yaw, its panels
    (labelled where there are several) side by side as ``image``, the notes of its weights,
    and the seconds spent composing its maps and rendering them."""

    index: int
    number: int
    yaw: float
    panels: list[np.ndarray]
    image: np.ndarray
    notes: Sequence[str]
    compose: float
    render: float


def render_panels(renderer: Renderer, framing: Framing, labels: Sequence[str],
                  panel_maps: Sequence[Mapping[str, np.ndarray]], yaw: float, view: str,
                  surfaces: Sequence[SurfaceMesh] = ()) -> list[np.ndarray]:
    """Each panel's maps drawn at ``yaw``, on its surface where ``surfaces`` gives one per
    panel (the renderer's own otherwise); labelled where there are several."""
    panels = []
    for i, (label, frame_maps) in enumerate(zip(labels, panel_maps)):
        if surfaces:
            renderer.set_surface(surfaces[i])
        renderer.set_maps(normal=frame_maps["normal"],
                          albedo=frame_maps.get("albedo", np.full((1, 1, 3), _GREY)))
        image = renderer.render(framing, yaw=yaw, view=view)
        panels.append(labelled(image, label) if len(labels) > 1 else image)
    return panels


def draw_frame(source: FrameSource, renderer: Renderer, framing: Framing, shot: Shot,
               index: int, motion: Motion | None = None) -> Frame:
    """Frame ``index`` of ``source`` drawn by ``renderer`` as ``shot`` shoots it, on the
    surface ``motion`` gives that frame (the renderer's own where None). Its compose time
    holds the deformation's."""
    yaw = shot.yaw(index, len(source))
    started = time.perf_counter()
    panel_maps = source.maps(index)
    surfaces = [] if motion is None or not motion.moving else [
        motion.surface(index, neutral) for neutral in source.still]
    composed = time.perf_counter()
    panels = render_panels(renderer, framing, source.labels, panel_maps, yaw, shot.view,
                           surfaces)
    return Frame(index, source.numbers[index], yaw, panels, np.concatenate(panels, axis=1),
                 source.notes(index), composed - started, time.perf_counter() - composed)


def shoot(source: FrameSource, renderer: Renderer, framing: Framing, shot: Shot,
          motion: Motion | None = None) -> Iterator[Frame]:
    """Every frame of ``source`` drawn by ``renderer``, as ``shot`` shoots it (see
    :func:`draw_frame`)."""
    for index in range(len(source)):
        yield draw_frame(source, renderer, framing, shot, index, motion)
