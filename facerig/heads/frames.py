"""Each frame's shape weights, on the layer weights' clock: frame ``f`` at ``fps`` is the
time ``f / fps`` seconds, where every curve is evaluated (as
:func:`facerig.rig.weights.rig_weights` does for the layers), so the face moves on the
frame its wrinkles come."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from facerig.curves.curve import Curve
from facerig.errors import InputError
from facerig.heads.names import ShapeMatch, match_shapes, shape_key

__all__ = ["ShapeRig", "ShapeTable", "shape_weights"]


class ShapeRig(Protocol):
    """What of a rig the shape weights read (:class:`facerig.rig.Rig` is one): the shapes
    it drives itself, its custom inputs, and their evaluation."""

    shapes: Mapping[str, Any]
    custom_inputs: Mapping[str, Any]

    def evaluate_shapes(self, inputs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]: ...


@dataclass(frozen=True)
class ShapeTable:
    """Frames, their times, each frame's weight of every head shape (FxS float32, in the
    head's shape order) and which input drove each shape."""

    frames: np.ndarray
    seconds: np.ndarray
    weights: np.ndarray
    match: ShapeMatch


def shape_weights(shapes: Sequence[str], curves: Mapping[str, Curve], fps: float,
                  frames: np.ndarray, *, rig: ShapeRig | None = None,
                  source: str = "the curves") -> ShapeTable:
    """The weight of each of ``shapes`` (a head's shape names) at each of ``frames``.

    A shape takes the curve of its input (:func:`~facerig.heads.names.match_shapes`), or
    the rig's expression where ``rig.shapes`` names it; a shape nothing drives is 0.
    ``source`` names the curves' file in errors.
    """
    frames = np.asarray(frames, dtype=np.int64)
    seconds = frames / fps
    custom = tuple(rig.custom_inputs) if rig is not None else ()
    by_rig = tuple(rig.shapes) if rig is not None else ()
    overridden = tuple(name for name in by_rig if name in shapes)
    unknown = [name for name in by_rig if name not in shapes]
    if unknown:
        raise InputError(f"the rig's shapes section names {unknown[0]!r}, which the head does "
                         f"not have (it has {', '.join(shapes[:8])}"
                         f"{', ...' if len(shapes) > 8 else ''})")
    seen: dict[str, str] = {}
    for name in curves:
        earlier = seen.setdefault(shape_key(name, custom), name)
        if earlier != name:
            raise InputError(f"{source}: two curves are the input {earlier!r} (one is {name!r})")
    match = match_shapes(shapes, curves, overridden=overridden, custom=custom)
    weights = np.zeros((len(frames), len(shapes)), np.float32)
    sampled: dict[str, np.ndarray] = {}
    for s, driver in enumerate(match.drivers):
        if driver is None:
            continue
        if driver not in sampled:
            sampled[driver] = np.asarray(curves[driver].evaluate(seconds), np.float64)
        weights[:, s] = sampled[driver]
    if match.by_rig and rig is not None:
        inputs = {name: np.asarray(curve.evaluate(seconds), np.float64)
                  for name, curve in curves.items()}
        driven = rig.evaluate_shapes(inputs)
        for name in match.by_rig:
            weights[:, shapes.index(name)] = np.broadcast_to(driven[name], len(frames))
    return ShapeTable(frames, seconds, weights, match)
