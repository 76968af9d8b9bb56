"""Driver expressions: how a rig turns input channels into layer weights.

An expression is a small tree: a constant, a reference to a named value (an input, a
named driver or another layer's weight), or a combination (sum, max, min, product) of
sub-expressions, each optionally followed by a chain of operations (gain, offset, remap,
clamp, ease, gamma, curve, side). Evaluation is vectorised: every value is a float64
array over frames, so a whole performance is one pass over the tree. :func:`bounds` runs
the same tree on intervals, which is how a rig proves its weights stay in range.

The tree knows nothing of YAML; :mod:`facerig.rig.parse` builds it and records where each node
came from (``mark``), so errors can name the line and column.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import reduce

import numpy as np

from facerig.io.yamltree import Mark
from facerig.maps.ramps import smoothstep

__all__ = [
    "Mark",
    "Const",
    "Ref",
    "Combine",
    "Chain",
    "Op",
    "Expr",
    "OPS",
    "COMBINERS",
    "SIDES",
    "evaluate",
    "bounds",
    "references",
    "evaluation_order",
    "evaluate_graph",
]

Interval = tuple[float, float]



@dataclass(frozen=True)
class Const:
    """A constant value."""

    value: float
    mark: Mark | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Ref:
    """The value of a named input, named driver or layer."""

    name: str
    mark: Mark | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Combine:
    """``sum``, ``max``, ``min`` or ``product`` of one or more terms."""

    kind: str
    terms: tuple[Expr, ...]
    mark: Mark | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Op:
    """One operation of a chain: its name and its normalised parameters."""

    name: str
    params: tuple = ()
    mark: Mark | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Chain:
    """A source expression followed by operations, applied in the order written."""

    source: Expr
    ops: tuple[Op, ...]
    mark: Mark | None = field(default=None, compare=False)


Expr = Const | Ref | Combine | Chain


# --- operations: each an array function and its image of an interval -----------------

def _remap(x: np.ndarray, a: float, b: float, c: float, d: float) -> np.ndarray:
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return c + t * (d - c)


def _gamma(x: np.ndarray, g: float) -> np.ndarray:
    return np.sign(x) * np.abs(x) ** g


def _curve(x: np.ndarray, xs: tuple[float, ...], ys: tuple[float, ...]) -> np.ndarray:
    return np.interp(x, xs, ys)


def _side(x: np.ndarray, side: str) -> np.ndarray:
    return np.maximum(x if side == "positive" else -x, 0.0)


def _monotone(function: Callable) -> Callable[..., Interval]:
    """The interval image of a monotone function: its values at the two ends, sorted."""

    def image(lo: float, hi: float, *params) -> Interval:
        ends = function(np.array([lo, hi], dtype=np.float64), *params)
        return float(ends.min()), float(ends.max())

    return image


def _curve_bounds(lo: float, hi: float, xs: tuple, ys: tuple) -> Interval:
    inside = [y for x, y in zip(xs, ys) if lo < x < hi]
    ends = _curve(np.array([lo, hi]), xs, ys).tolist()
    values = ends + inside
    return min(values), max(values)


@dataclass(frozen=True)
class OpSpec:
    """An operation's array function and its interval image (both take the params)."""

    apply: Callable[..., np.ndarray]
    image: Callable[..., Interval]


def _op(function: Callable, image: Callable | None = None) -> OpSpec:
    return OpSpec(function, image or _monotone(function))


#: The chain operations by name, in the order the README documents them.
OPS: dict[str, OpSpec] = {
    "gain": _op(lambda x, k: x * k),  # multiply by k
    "offset": _op(lambda x, c: x + c),  # add c
    "remap": _op(_remap),  # [a, b] linearly onto [c, d], clamped at the ends
    "clamp": _op(lambda x, lo, hi: np.clip(x, lo, hi)),  # limit to [lo, hi]
    "ease": _op(smoothstep),  # smoothstep from edge e0 (0) to edge e1 (1)
    "gamma": _op(_gamma),  # sign(x) |x|^g
    "curve": _op(_curve, _curve_bounds),  # piecewise linear through [x, y], constant beyond
    "side": _op(_side),  # positive part, or the magnitude of the negative part
}

SIDES = ("positive", "negative")


def _interval_product(a: Interval, b: Interval) -> Interval:
    corners = [a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]]
    return min(corners), max(corners)


@dataclass(frozen=True)
class Combiner:
    """A combination of terms: its array reduction and its interval reduction."""

    apply: Callable[[np.ndarray, np.ndarray], np.ndarray]
    image: Callable[[Interval, Interval], Interval]


COMBINERS: dict[str, Combiner] = {
    "sum": Combiner(np.add, lambda a, b: (a[0] + b[0], a[1] + b[1])),
    "max": Combiner(np.maximum, lambda a, b: (max(a[0], b[0]), max(a[1], b[1]))),
    "min": Combiner(np.minimum, lambda a, b: (min(a[0], b[0]), min(a[1], b[1]))),
    "product": Combiner(np.multiply, _interval_product),
}


# --- walking the tree -------------------------------------------------------------------

def evaluate(expr: Expr, values: Mapping[str, np.ndarray], frames: int) -> np.ndarray:
    """The expression over ``frames`` frames; ``values`` maps names to float arrays.

    A name absent from ``values`` reads as 0 (an input the performance does not animate).
    """
    if isinstance(expr, Const):
        return np.full(frames, expr.value, dtype=np.float64)
    if isinstance(expr, Ref):
        found = values.get(expr.name)
        return np.zeros(frames) if found is None else found
    if isinstance(expr, Combine):
        combiner = COMBINERS[expr.kind]
        return reduce(combiner.apply, (evaluate(t, values, frames) for t in expr.terms))
    x = evaluate(expr.source, values, frames)
    for op in expr.ops:
        x = OPS[op.name].apply(x, *op.params)
    return x


def bounds(expr: Expr, ranges: Mapping[str, Interval]) -> Interval:
    """An interval that holds every value of ``expr`` when each name stays in its range.

    Names absent from ``ranges`` are taken as [0, 0]. The interval is exact for trees in
    which each name occurs once and may be wider otherwise (``x - x`` gives [-1, 1]).
    """
    if isinstance(expr, Const):
        return expr.value, expr.value
    if isinstance(expr, Ref):
        return ranges.get(expr.name, (0.0, 0.0))
    if isinstance(expr, Combine):
        combiner = COMBINERS[expr.kind]
        return reduce(combiner.image, (bounds(t, ranges) for t in expr.terms))
    lo, hi = bounds(expr.source, ranges)
    for op in expr.ops:
        lo, hi = OPS[op.name].image(lo, hi, *op.params)
    return lo, hi


def references(expr: Expr) -> Iterator[Ref]:
    """Every name reference in the tree, in the order written."""
    if isinstance(expr, Ref):
        yield expr
    elif isinstance(expr, Combine):
        for term in expr.terms:
            yield from references(term)
    elif isinstance(expr, Chain):
        yield from references(expr.source)


def evaluation_order(
    graph: Mapping[str, Expr],
) -> tuple[list[str], list[tuple[Ref, list[str]]]]:
    """An order in which each named expression comes after those it refers to, and the cycles.

    Each cycle is reported once, as the reference that closes it and the names around it
    (``[a, b, a]`` for ``a`` referring to ``b`` referring to ``a``). Names outside ``graph``
    (inputs) are leaves.
    """
    order: list[str] = []
    cycles: list[tuple[Ref, list[str]]] = []
    state: dict[str, str] = {}  # "open" while on the path, "done" once ordered
    path: list[str] = []

    def visit(name: str) -> None:
        state[name] = "open"
        path.append(name)
        for ref in references(graph[name]):
            if ref.name not in graph:
                continue
            if state.get(ref.name) == "open":
                cycles.append((ref, path[path.index(ref.name):] + [ref.name]))
            elif ref.name not in state:
                visit(ref.name)
        path.pop()
        state[name] = "done"
        order.append(name)

    for name in graph:
        if name not in state:
            visit(name)
    return order, cycles


def evaluate_graph(
    graph: Mapping[str, Expr],
    order: list[str],
    inputs: Mapping[str, np.ndarray],
    frames: int,
    limits: Mapping[str, Interval] | None = None,
) -> dict[str, np.ndarray]:
    """Every named expression over ``frames`` frames, in ``order``.

    ``limits`` clips a name's values to its interval as soon as it is computed (a layer's
    weight range), so whatever refers to it sees the clipped weight.
    """
    values: dict[str, np.ndarray] = dict(inputs)
    limits = limits or {}
    for name in order:
        value = evaluate(graph[name], values, frames)
        if name in limits:
            value = np.clip(value, *limits[name])
        values[name] = value
    return {name: values[name] for name in order}
