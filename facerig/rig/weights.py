"""Per-frame layer weights of a rig driven by animation curves: sampling.

Frame ``f`` at ``fps`` frames per second is the time ``f / fps`` seconds; every curve is
evaluated there (interpolated, whatever rate it was recorded at), so a 60 fps capture
sampled at 24 fps reads between its samples rather than dropping any.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from facerig.curves.curve import Curve
from facerig.curves.timing import MAX_FRAMES
from facerig.errors import InputError
from facerig.rig.schema import Rig

__all__ = [
    "WeightTable",
    "Weigh",
    "load_curves",
    "curve_frames",
    "rig_weights",
]

# Frames within this many frames of a curve's ends count as inside it (float time).
_FRAME_SLACK = 1e-6


@dataclass(frozen=True)
class WeightTable:
    """Frames, their times, the rig inputs the curves animate, and each layer's weight."""

    frames: np.ndarray
    seconds: np.ndarray
    inputs: dict[str, np.ndarray]
    weights: dict[str, np.ndarray]


#: What weighs a take: a function of :func:`rig_weights`' arguments that gives its table
#: (``rig_weights`` itself, or tension mode's, which measures layers from a head).
Weigh = Callable[..., WeightTable]


def load_curves(path: str | os.PathLike, fps: float, *, take_fps: float | None = None,
                gaps: str | None = None, animation: int | str | None = None,
                report: Callable[[str], None] | None = None) -> dict[str, Curve]:
    """The curves of a file to be sampled at ``fps`` frames per second.

    ``fps`` is also the rate of a file in frames that states none; which rate applies
    to which format is the reader registry's to say
    (:data:`facerig.curves.readers.READERS`): a Live Link Face take keeps its own
    timecode rate, or ``take_fps``, since the rate the weights are sampled at is not the
    rate of the capture. The other options are :func:`~facerig.curves.readers.read_curves`'s.
    """
    from facerig.curves.readers import read_curves

    return read_curves(path, fps=fps, take_fps=take_fps, gaps=gaps, animation=animation,
                       report=report)


def curve_frames(curves: Mapping[str, Curve], fps: float, *,
                 source: str = "the curves") -> np.ndarray:
    """The whole frames from the earliest curve start to the latest curve end at ``fps``.

    A span of more than :data:`~facerig.curves.timing.MAX_FRAMES` frames (a take whose
    timecode jumps by days) is refused before any frame is made; ``source`` names the
    curves' file in that message.
    """
    if not curves:
        raise InputError(f"{source}: no curves to take a frame range from")
    first_curve = min(curves.values(), key=lambda curve: curve.start)
    last_curve = max(curves.values(), key=lambda curve: curve.end)
    first = math.ceil(first_curve.start * fps - _FRAME_SLACK)
    last = max(first, math.floor(last_curve.end * fps + _FRAME_SLACK))
    if last - first + 1 > MAX_FRAMES:
        raise InputError(
            f"{source}: the curves span frames {first} ({first_curve.name}) to {last} "
            f"({last_curve.name}) at {fps:g} fps, {last - first + 1:,} frames, past the limit "
            f"of {MAX_FRAMES:,} frames; give a frame range within it")
    return np.arange(first, last + 1, dtype=np.int64)


def rig_weights(
    rig: Rig,
    curves: Mapping[str, Curve],
    fps: float,
    *,
    frames: np.ndarray | None = None,
    source: str = "the curves",
) -> WeightTable:
    """Sample the curves at each frame and evaluate the rig's layer weights there.

    Curve names may be in any spelling of an input (``EyeBlinkLeft``, ``eyeBlink_L``);
    curves that are not inputs of the rig are ignored and rig inputs with no curve read
    0, but curves sharing none of the rig's inputs are refused (the wrong rig, most likely).
    """
    frames = (curve_frames(curves, fps, source=source) if frames is None
              else np.asarray(frames, dtype=np.int64))
    seconds = frames / fps
    wanted = set(rig.inputs)
    inputs: dict[str, np.ndarray] = {}
    for name, curve in curves.items():
        key = rig.canonical(name)
        if key not in wanted:
            continue
        if key in inputs:
            raise InputError(f"{source}: two curves are the input {key!r} (one is {name!r})")
        inputs[key] = np.asarray(curve.evaluate(seconds), dtype=np.float64)
    if not inputs:
        shown = ", ".join(list(curves)[:6]) + (", ..." if len(curves) > 6 else "")
        raise InputError(
            f"{source}: none of its curves ({shown}) is an input of the rig {rig.path}, "
            f"which reads {', '.join(rig.inputs[:6])}{', ...' if len(rig.inputs) > 6 else ''}"
        )
    ordered = {name: inputs[name] for name in rig.inputs if name in inputs}
    return WeightTable(frames, seconds, ordered, rig.evaluate(ordered))
