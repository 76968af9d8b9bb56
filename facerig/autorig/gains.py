"""Each region's driver, fitted from the strain: the inputs that compress it, with gains
that bring the layer to 1 where its strongest input reaches its full strain.

For each input (the shapes it drives: one, or both halves of a split shape) the fit
measures ``C``, the region's mask-weighted, area-weighted mean compression with that
input at 1. The strongest input gets gain 1 and each other ``C / C_top``, so the weight
tracks the region's compression as a fraction of the strongest input's. Where both sides
fold one region (a left input and its right twin: the glabella, the nose), the twins count
as one input, measured together: where the pair is the strongest, ``C_top`` is theirs, so
the layer reaches 1 with both and one side alone folds its half. Where several
inputs fold the region, the combination is measured too, every input at 1: ``sum`` where
compression adds up (clamped to 1), ``max`` where it saturates, whichever predicts the
measured compression better. The response to the strongest input (or pair) at half
strength gives ``gamma`` (``C(0.5) / C_top = 0.5 ** gamma``), kept where it differs from 1
by more than 0.05. ``1 / C_top`` is the layer's tension gain.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.autorig.regions import FaceStrain, Region, twin_of
from facerig.curves.names import ARKIT_BLENDSHAPES
from facerig.heads.names import match_shapes

__all__ = ["Term", "Driver", "shape_inputs", "fit_driver"]

_GAMMA_TOLERANCE = 0.05


@dataclass(frozen=True)
class Term:
    """One input of a driver, the shapes of the head it moves, and its gain."""

    input: str
    shapes: tuple[str, ...]
    gain: float
    compression: float


@dataclass(frozen=True)
class Driver:
    """A layer's fitted driver: its terms (the strongest first), how they combine
    (``sum`` or ``max``), the response's ``gamma`` and the compression it reaches 1 at."""

    terms: tuple[Term, ...]
    combine: str
    gamma: float
    #: the compression of the pair of twins that sets the scale, where one does
    pair: float | None = None

    @property
    def compression(self) -> float:
        """The region's mean compression where the layer reaches 1: its strongest input
        (or pair of twins, where both sides fold the region) at full strength."""
        return self.terms[0].compression if self.pair is None else self.pair

    @property
    def tension_gain(self) -> float:
        """The gain that maps the region's measured compression to the layer's weight."""
        return 1.0 / self.compression

    def expression(self) -> object:
        """The driver as a rig writes it (a name, or a mapping of one source and its ops)."""
        items = [t.input if t.gain == 1 else {"input": t.input, "gain": t.gain}
                 for t in self.terms]
        expr: dict[str, object] = ({self.combine: items} if len(items) > 1
                                   else {"input": self.terms[0].input})
        if len(items) > 1 and self.combine == "sum":
            expr["clamp"] = [0, 1]
        if self.gamma != 1:
            expr["gamma"] = self.gamma
        return expr["input"] if list(expr) == ["input"] else expr


def shape_inputs(shapes: tuple[str, ...]) -> dict[str, str]:
    """The input each shape follows: its ARKit input (a split half takes the whole's), else
    an input of its own name (which a rig declares as a custom input)."""
    match = match_shapes(shapes, ARKIT_BLENDSHAPES)
    return {shape: driver or shape for shape, driver in zip(match.shapes, match.drivers)}


def _measure(strain: FaceStrain, region: Region, weights: dict[str, float]) -> float:
    return strain.mean(strain.combined(weights).compression, region.mask)


def fit_driver(strain: FaceStrain, region: Region, inputs: dict[str, str]) -> Driver:
    """The driver of ``region``, from the inputs (``inputs``: shape -> input) of the shapes
    that compress it."""
    grouped: dict[str, list[str]] = {}
    for shape in region.shapes:
        grouped.setdefault(inputs[shape], []).append(shape)
    halves = {name: tuple(s for s in strain.head.shapes.names if inputs[s] == name)
              for name in grouped}
    measured = {name: _measure(strain, region, dict.fromkeys(shapes, 1.0))
                for name, shapes in halves.items()}
    order = sorted(measured, key=lambda name: -measured[name])

    def unit(name: str) -> tuple[str, ...]:
        """An input, with its twin where both sides fold the region (the glabella)."""
        twin = twin_of(name) if region.side is None else None
        return tuple(sorted((name, twin))) if twin in measured else (name,)

    def at(names: tuple[str, ...], weight: float) -> float:
        return _measure(strain, region, {s: weight for name in names for s in halves[name]})

    full = max(dict.fromkeys(unit(name) for name in order), key=lambda u: at(u, 1.0))
    top = at(full, 1.0)
    terms = tuple(Term(name, halves[name], round(measured[name] / top, 3), measured[name])
                  for name in order if measured[name] > 0)
    combine = "sum"
    if len(terms) > 1:
        every = _measure(strain, region, {s: 1.0 for t in terms for s in t.shapes})
        total = sum(t.compression for t in terms)
        strongest = terms[0].compression
        combine = "sum" if abs(every - total) <= abs(every - strongest) else "max"
    half = at(full, 0.5) / top
    gamma = float(np.log(max(half, 1e-6)) / np.log(0.5))
    gamma = 1.0 if abs(gamma - 1.0) <= _GAMMA_TOLERANCE else round(gamma, 2)
    return Driver(terms, combine, gamma, top if len(full) > 1 else None)
