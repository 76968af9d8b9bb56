"""Keyframed animation curves with Maya's semantics: tangent rules, evaluation, infinity.

A curve is keys (time in seconds, value) with an in and an out tangent each. Tangents are
vectors ``(x, y)``, ``x`` in seconds and ``y`` in value units, as in Maya's animCurve and
Autodesk's open-source AnimX (``src/animx.cpp``, ``src/internal/interpolators.h``,
``src/internal/Tbezier.h``), which this module follows for evaluation:

* A span between key ``i`` and key ``i+1`` is a cubic Bezier through the control points
  ``P_i``, ``P_i + out_i / 3``, ``P_{i+1} - in_{i+1} / 3``, ``P_{i+1}``.
* **Non-weighted** curves use only each tangent's slope: the handles sit at 1/3 and 2/3 of
  the span in time, which makes the span the cubic Hermite with end slopes ``m_i``,
  ``m_{i+1}`` (AnimX ``hermite``).
* **Weighted** curves keep the tangents' lengths (their weights), so the span is a true
  Bezier in time and value; the time at which to evaluate is found by solving the cubic
  ``x(u) = t`` for ``u`` (AnimX ``Tbezier::evaluate``). Handles are limited to the span
  (``0 <= x <= span``), which keeps ``x(u)`` monotonic; AnimX admits a little more (an
  ellipse past the span's end) before it clamps.
* An out tangent of ``step`` holds the key's value over the span, ``stepnext`` takes the
  next key's value; a span whose two tangents are ``linear`` is a straight line.

Tangent types, and the rule each one follows (``s_in``, ``s_out`` are the slopes of the
spans before and after the key; at the first and last key the missing one is the other):

* ``fixed``: the angle (degrees, in the seconds-value plane) and weight given with the key.
* ``flat``: slope 0. ``step`` and ``stepnext`` as in tangents are flat too.
* ``linear``: the in tangent has slope ``s_in``, the out tangent ``s_out``.
* ``spline``: slope ``(v_{i+1} - v_{i-1}) / (t_{i+1} - t_{i-1})`` (Maya: "the tangents are
  co-linear"); at the end keys the slope of the one span there.
* ``clamped``: spline, except flat where a neighbouring key has the same value (within
  :data:`CLAMP_TOLERANCE`), so holds do not overshoot (Maya's Graph Editor reference).
* ``plateau``: spline, except flat at the first and last key and at local extremes
  (a key not strictly between its neighbours), Maya's "the curve does not go beyond key
  values at extremes".
* ``auto``: AnimX ``autoTangent``, Maya 2012's default: flat at the end keys and at
  extremes; elsewhere the spline slope limited to three times each adjacent span's slope,
  so neither Bezier handle leaves the value range of its span (no overshoot anywhere).

For weighted curves a computed (non-fixed) tangent has the length of its span in time,
``x = span``: the handle sits at 1/3 of the span, as Maya places it.

Infinity before the first and after the last key follows AnimX ``evaluateInfinity``:
``constant`` holds the end value, ``linear`` extends along the end key's tangent,
``cycle`` repeats, ``cycleRelative`` repeats offset by the change in value over one
cycle, ``oscillate`` repeats back and forth.

Limits no real curve comes near (:data:`MAX_KEYS`, :data:`MAX_FILE_KEYS`, :data:`MAX_VALUE`, :data:`MAX_TIME`,
:data:`MIN_SPACING`, :data:`MAX_WEIGHT`, :data:`MIN_WEIGHT`) bound every number a curve holds, so that no
tangent, span or polynomial overflows: a curve built within them evaluates to finite
values at any time a frame range can name, and :meth:`Curve.evaluate` refuses the rest.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from facerig.errors import InputError

__all__ = [
    "TANGENT_TYPES",
    "INFINITY_TYPES",
    "CLAMP_TOLERANCE",
    "MAX_KEYS",
    "MAX_FILE_KEYS",
    "MAX_VALUE",
    "MAX_TIME",
    "MIN_SPACING",
    "MAX_WEIGHT",
    "MIN_WEIGHT",
    "CurveError",
    "Key",
    "Curve",
    "slope_angle",
]

TANGENT_TYPES: tuple[str, ...] = (
    "step", "stepnext", "linear", "flat", "spline", "clamped", "plateau", "auto", "fixed",
)
_CODE = {kind: np.int8(i) for i, kind in enumerate(TANGENT_TYPES)}  # compared as numbers
INFINITY_TYPES: tuple[str, ...] = ("constant", "linear", "cycle", "cycleRelative", "oscillate")
#: Two key values closer than this count as equal for ``clamped`` tangents.
CLAMP_TOLERANCE = 1e-6
#: The most keys a curve (and a curve file) may hold.
MAX_KEYS = 1_000_000
#: The most keys all the curves of one file may hold together (readers check it before
#: building curves): 45 minutes of a 61-column Live Link take at 60 fps, 1.6 GB of curves.
MAX_FILE_KEYS = 10_000_000
#: The largest key value (either sign) a curve may hold.
MAX_VALUE = 1e6
#: The latest (and, negated, the earliest) key time, in seconds: about 116 days.
MAX_TIME = 1e7
#: The least time between two keys, in seconds.
MIN_SPACING = 1e-6
#: The longest tangent (a ``fixed`` tangent's weight) and the shortest.
MAX_WEIGHT = 1e6
MIN_WEIGHT = 1e-6

_THIRD = 1.0 / 3.0


class CurveError(InputError):
    """Bad curve data; ``index`` is the offending key's position, when one key is to blame.

    Readers catch it to name the file line of that key.
    """

    def __init__(self, message: str, index: int | None = None) -> None:
        super().__init__(message)
        self.index = index


@dataclass(frozen=True)
class Key:
    """One key: time in seconds, value, tangent types, and Maya's per-key flags.

    ``*_angle`` (degrees) and ``*_weight`` are the tangent of a ``fixed`` type; a curve
    sets them to 0 and 1 for the other types, which do not use them. The lock and breakdown flags do not change evaluation; they are
    kept so that a file read and written again says what it said.
    """

    time: float
    value: float
    in_type: str = "auto"
    out_type: str = "auto"
    in_angle: float = 0.0
    in_weight: float = 1.0
    out_angle: float = 0.0
    out_weight: float = 1.0
    tan_locked: bool = True
    weight_locked: bool = False
    breakdown: bool = False


def _types(name: str, what: str, given: str | Sequence[str], count: int) -> np.ndarray:
    types = np.array([given] * count if isinstance(given, str) else list(given), dtype=object)
    if types.shape != (count,):
        raise CurveError(f"{name}: {len(types)} {what} tangent types for {count} keys")
    try:
        known = set(types.tolist()) <= _CODE.keys()  # at C speed, for a million keys
    except TypeError:  # an unhashable type
        known = False
    for index, kind in enumerate(() if known else types):
        if kind not in TANGENT_TYPES:
            raise CurveError(
                f"{name}: key {index} has unknown {what} tangent type {kind!r}; "
                f"expected one of {', '.join(TANGENT_TYPES)}",
                index,
            )
    return types


def _floats(name: str, what: str, given: float | Sequence[float] | None, default: float,
            count: int, limit: float | None = None) -> np.ndarray:
    """One float per key, finite and, where ``limit`` is given, within ``±limit``."""
    try:
        given = np.asarray(default if given is None else given, np.float64)
    except (TypeError, ValueError):
        raise CurveError(f"{name}: the {what}s are not numbers") from None
    if given.ndim > 1 or given.size not in (1, count):
        raise CurveError(f"{name}: {given.size} {what}s for {count} keys")
    array = np.broadcast_to(given.reshape(-1), (count,)).copy()
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise CurveError(f"{name}: key {bad[0]} has a non-finite {what} {array[bad[0]]}",
                         int(bad[0]))
    if limit is not None:
        bad = np.flatnonzero(np.abs(array) > limit)
        if bad.size:
            raise CurveError(f"{name}: key {bad[0]} has a {what} of {array[bad[0]]:g}, past "
                             f"the limit of ±{limit:g}", int(bad[0]))
    return array


def _sign(x: np.ndarray) -> np.ndarray:
    """Sign with zero counted as positive (AnimX ``signNoZero``)."""
    return np.where(x >= 0, 1.0, -1.0)


class Curve:
    """One animation channel: keys, their resolved tangents, and vectorised evaluation.

    ``times`` are seconds, strictly increasing; types are one name for every key or one
    per key. ``in_angles`` / ``out_angles`` (degrees) and weights apply to ``fixed``
    tangents. ``name`` labels error messages.
    """

    def __init__(
        self,
        times: Sequence[float] | np.ndarray,
        values: Sequence[float] | np.ndarray,
        *,
        in_types: str | Sequence[str] = "auto",
        out_types: str | Sequence[str] = "auto",
        in_angles: float | Sequence[float] | None = None,
        in_weights: float | Sequence[float] | None = None,
        out_angles: float | Sequence[float] | None = None,
        out_weights: float | Sequence[float] | None = None,
        weighted: bool = False,
        pre_infinity: str = "constant",
        post_infinity: str = "constant",
        tan_locked: bool | Sequence[bool] = True,
        weight_locked: bool | Sequence[bool] = False,
        breakdown: bool | Sequence[bool] = False,
        name: str = "curve",
    ) -> None:
        self.name = name
        count = np.size(times)
        if count == 0:
            raise CurveError(f"{name}: the curve has no keys; expected at least one")
        if count > MAX_KEYS:
            raise CurveError(f"{name}: {count} keys, past the limit of {MAX_KEYS} keys a "
                             "curve may hold")
        self.times = _floats(name, "time", times, 0.0, count, MAX_TIME)
        if np.size(values) != count:
            raise CurveError(f"{name}: {np.size(values)} values for {count} key times")
        self.values = _floats(name, "value", values, 0.0, count, MAX_VALUE)
        for side, kind in (("pre", pre_infinity), ("post", post_infinity)):
            if kind not in INFINITY_TYPES:
                raise CurveError(f"{name}: unknown {side}-infinity {kind!r}; expected one of "
                                 f"{', '.join(INFINITY_TYPES)}")
        late = np.flatnonzero(np.diff(self.times) <= 0)
        if late.size:
            i = int(late[0]) + 1
            raise CurveError(
                f"{name}: key {i} at {self.times[i]:.6g} s does not come after key {i - 1} at "
                f"{self.times[i - 1]:.6g} s; keys must be in increasing time order", i)
        close = np.flatnonzero(np.diff(self.times) < MIN_SPACING)
        if close.size:
            i = int(close[0]) + 1
            raise CurveError(
                f"{name}: key {i} at {self.times[i]:.9g} s is {self.times[i] - self.times[i - 1]:g} s "
                f"after key {i - 1}, closer than the limit of {MIN_SPACING:g} s between keys", i)
        self.weighted = bool(weighted)
        self.pre_infinity = pre_infinity
        self.post_infinity = post_infinity
        self.in_types = _types(name, "in", in_types, count)
        self.out_types = _types(name, "out", out_types, count)
        self._in_codes, self._out_codes = (  # the types as numbers, to compare fast
            np.fromiter(map(_CODE.__getitem__, t.tolist()), np.int8, count)
            for t in (self.in_types, self.out_types))
        self.in_angles = _floats(name, "in angle", in_angles, 0.0, count)
        self.out_angles = _floats(name, "out angle", out_angles, 0.0, count)
        self.in_weights = _floats(name, "in weight", in_weights, 1.0, count, MAX_WEIGHT)
        self.out_weights = _floats(name, "out weight", out_weights, 1.0, count, MAX_WEIGHT)
        for what, codes, angles, weights in (("in", self._in_codes, self.in_angles,
                                              self.in_weights),
                                             ("out", self._out_codes, self.out_angles,
                                              self.out_weights)):
            fixed = codes == _CODE["fixed"]
            angles[~fixed], weights[~fixed] = 0.0, 1.0  # only fixed tangents carry them
            bad = np.flatnonzero(fixed & (np.abs(angles) >= 90.0))
            if bad.size:
                raise CurveError(f"{name}: key {bad[0]} has a fixed {what} angle of "
                                 f"{angles[bad[0]]:g} degrees; expected between -90 and 90",
                                 int(bad[0]))
            bad = np.flatnonzero(fixed & (weights < MIN_WEIGHT))
            if bad.size:
                raise CurveError(f"{name}: key {bad[0]} has a fixed {what} weight of "
                                 f"{weights[bad[0]]:g}; expected a positive weight of at "
                                 f"least the limit of {MIN_WEIGHT:g}", int(bad[0]))
        self.tan_locked = np.broadcast_to(np.asarray(tan_locked, bool), (count,)).copy()
        self.weight_locked = np.broadcast_to(np.asarray(weight_locked, bool), (count,)).copy()
        self.breakdown = np.broadcast_to(np.asarray(breakdown, bool), (count,)).copy()
        self.in_tangents, self.out_tangents = self._resolve_tangents()
        self._build_segments()
        for array in (self.times, self.values, self.in_types, self.out_types, self.in_angles,
                      self.out_angles, self.in_weights, self.out_weights, self.tan_locked,
                      self.weight_locked, self.breakdown, self.in_tangents, self.out_tangents):
            array.flags.writeable = False  # the spans are built from them once

    # -- construction -------------------------------------------------------------------

    @classmethod
    def from_keys(cls, keys: Sequence[Key], **options: object) -> Curve:
        """A curve from :class:`Key` records; ``options`` as for the constructor."""
        fields = ("time", "value", "in_type", "out_type", "in_angle", "in_weight",
                  "out_angle", "out_weight", "tan_locked", "weight_locked", "breakdown")
        columns = {f: [getattr(k, f) for k in keys] for f in fields}
        return cls(columns["time"], columns["value"],
                   in_types=columns["in_type"], out_types=columns["out_type"],
                   in_angles=columns["in_angle"], in_weights=columns["in_weight"],
                   out_angles=columns["out_angle"], out_weights=columns["out_weight"],
                   tan_locked=columns["tan_locked"], weight_locked=columns["weight_locked"],
                   breakdown=columns["breakdown"], **options)

    @property
    def keys(self) -> tuple[Key, ...]:
        """The keys as :class:`Key` records."""
        return tuple(
            Key(float(t), float(v), str(it), str(ot), float(ia), float(iw), float(oa),
                float(ow), bool(tl), bool(wl), bool(bd))
            for t, v, it, ot, ia, iw, oa, ow, tl, wl, bd in zip(
                self.times, self.values, self.in_types, self.out_types, self.in_angles,
                self.in_weights, self.out_angles, self.out_weights, self.tan_locked,
                self.weight_locked, self.breakdown)
        )

    @property
    def start(self) -> float:
        """Seconds of the first key."""
        return float(self.times[0])

    @property
    def end(self) -> float:
        """Seconds of the last key."""
        return float(self.times[-1])

    def __len__(self) -> int:
        return int(self.times.size)

    def __repr__(self) -> str:
        return (f"Curve({self.name!r}, {len(self)} keys, {self.start:g}..{self.end:g} s, "
                f"weighted={self.weighted})")

    # -- tangents -----------------------------------------------------------------------

    def _slopes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per key: the slope and duration of the span before and after it."""
        t, v = self.times, self.values
        if t.size == 1:
            zero, one = np.zeros(1), np.ones(1)
            return zero, zero, one, one
        span = np.diff(t)
        secant = np.diff(v) / span
        s_in = np.concatenate([secant[:1], secant])
        s_out = np.concatenate([secant, secant[-1:]])
        d_in = np.concatenate([span[:1], span])
        d_out = np.concatenate([span, span[-1:]])
        return s_in, s_out, d_in, d_out

    def rule_slopes(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """In and out slopes every key would have with tangent type ``kind`` (not fixed)."""
        t, v = self.times, self.values
        s_in, s_out, _, _ = self._slopes()
        n = t.size
        spline = np.zeros(1) if n == 1 else np.concatenate(
            [s_out[:1], (v[2:] - v[:-2]) / (t[2:] - t[:-2]), s_in[-1:]])
        ends = np.zeros(n, dtype=bool)
        ends[[0, -1]] = True
        dv_in = np.concatenate([[np.nan], np.diff(v)])
        dv_out = np.concatenate([np.diff(v), [np.nan]])
        if kind in ("flat", "step", "stepnext"):
            both = np.zeros(n)
        elif kind == "linear":
            return s_in.copy(), s_out.copy()
        elif kind == "spline":
            both = spline
        elif kind == "clamped":
            hold = (np.abs(dv_in) <= CLAMP_TOLERANCE) | (np.abs(dv_out) <= CLAMP_TOLERANCE)
            both = np.where(hold, 0.0, spline)
        elif kind == "plateau":
            extreme = ~(dv_in * dv_out > 0)  # NaN at the ends counts as an extreme
            both = np.where(extreme | ends, 0.0, spline)
        elif kind == "auto":
            prev3, next3 = 3.0 * s_in, 3.0 * s_out
            limited = np.where(next3 >= 0, np.minimum(np.minimum(spline, next3), prev3),
                               np.maximum(np.maximum(spline, next3), prev3))
            mixed = (_sign(prev3) != _sign(next3)) | (_sign(spline) != _sign(next3))
            both = np.where(mixed | ends, 0.0, limited)
        else:
            raise CurveError(f"{self.name}: tangent type {kind!r} has no rule")
        return both, both.copy()

    def _resolve_tangents(self) -> tuple[np.ndarray, np.ndarray]:
        """Tangent vectors ``(x, y)`` per key, shape (n, 2): x in seconds, y in value units."""
        _, _, d_in, d_out = self._slopes()
        kinds = (set(self.in_types.tolist()) | set(self.out_types.tolist())) - {"fixed"}
        rules = {kind: self.rule_slopes(kind) for kind in kinds}  # each gives in and out
        result = []
        for codes, angles, weights, span, side in (
            (self._in_codes, self.in_angles, self.in_weights, d_in, 0),
            (self._out_codes, self.out_angles, self.out_weights, d_out, 1),
        ):
            slope = np.zeros(codes.size)
            for code in np.unique(codes).tolist():
                if code != _CODE["fixed"]:
                    mask = codes == code
                    slope[mask] = rules[TANGENT_TYPES[code]][side][mask]
            x = span.copy()
            fixed = codes == _CODE["fixed"]
            radians = np.radians(angles[fixed])
            slope[fixed] = np.tan(radians)
            if self.weighted:
                x[fixed] = weights[fixed] * np.cos(radians)
            result.append(np.stack([x, slope * x], axis=1))
        return result[0], result[1]

    @property
    def in_slopes(self) -> np.ndarray:
        """Slope (value per second) of every key's in tangent."""
        return self.in_tangents[:, 1] / self.in_tangents[:, 0]

    @property
    def out_slopes(self) -> np.ndarray:
        """Slope (value per second) of every key's out tangent."""
        return self.out_tangents[:, 1] / self.out_tangents[:, 0]

    # -- segments -----------------------------------------------------------------------

    def _build_segments(self) -> None:
        """Power-basis cubics per span: ``x(u)`` normalised to 0..1, and ``y(u)``."""
        t, v = self.times, self.values
        if t.size == 1:
            self._span = np.ones(0)
            return
        span = np.diff(t)
        y0, y3 = v[:-1], v[1:]
        if self.weighted:
            nx1 = self.out_tangents[:-1, 0] * _THIRD / span
            nx2 = 1.0 - self.in_tangents[1:, 0] * _THIRD / span
            dy1 = self.out_tangents[:-1, 1] * _THIRD
            dy2 = self.in_tangents[1:, 1] * _THIRD
            # Handles past the span are shortened along their own direction (Tbezier).
            over1, over2 = nx1 > 1.0, nx2 < 0.0
            dy1 = np.where(over1, dy1 / np.where(over1, nx1, 1.0), dy1)
            dy2 = np.where(over2, dy2 / np.where(over2, 1.0 - nx2, 1.0), dy2)
            nx1, nx2 = np.minimum(nx1, 1.0), np.maximum(nx2, 0.0)
        else:
            nx1 = np.full(span.size, _THIRD)
            nx2 = np.full(span.size, 2.0 * _THIRD)
            dy1 = self.out_slopes[:-1] * span * _THIRD
            dy2 = self.in_slopes[1:] * span * _THIRD
        y1, y2 = y0 + dy1, y3 - dy2
        out, into = self._out_codes[:-1], self._in_codes[1:]
        step, step_next = out == _CODE["step"], out == _CODE["stepnext"]
        linear = (out == _CODE["linear"]) & (into == _CODE["linear"])
        # Bezier -> power basis: c0 + c1 u + c2 u^2 + c3 u^3.
        ycoef = np.stack([y0, 3 * (y1 - y0), 3 * (y0 - 2 * y1 + y2),
                          y3 - y0 + 3 * (y1 - y2)], axis=1)
        ycoef[linear] = np.stack([y0, y3 - y0, 0 * y0, 0 * y0], axis=1)[linear]
        flat = step | step_next
        ycoef[flat] = 0.0
        ycoef[step, 0] = y0[step]
        ycoef[step_next, 0] = y3[step_next]
        xcoef = np.stack([3 * nx1, 3 * (nx2 - 2 * nx1), 1 + 3 * (nx1 - nx2)], axis=1)
        self._span = span
        self._ycoef = ycoef
        self._xcoef = xcoef
        self._xcurved = ~(np.isclose(nx1, _THIRD, rtol=0, atol=1e-12)
                          & np.isclose(nx2, 2 * _THIRD, rtol=0, atol=1e-12)) & ~flat & ~linear

    # -- evaluation ---------------------------------------------------------------------

    def evaluate(self, seconds: np.ndarray | float) -> np.ndarray:
        """Values at ``seconds`` (any shape), float64, with the curve's infinities outside.

        Times so far outside the keys that an infinity would overflow are refused.
        """
        seconds = np.asarray(seconds, dtype=np.float64)
        t = seconds.reshape(-1)
        if not np.all(np.isfinite(t)):
            raise InputError(f"{self.name}: cannot evaluate at non-finite times")
        first, last = self.times[0], self.times[-1]
        length = last - first
        inside = t.copy()
        offset = np.zeros_like(t)
        extend = np.zeros_like(t)
        with np.errstate(over="ignore", invalid="ignore"):  # overflow is refused below
            for side, kind in (("pre", self.pre_infinity), ("post", self.post_infinity)):
                mask = t < first if side == "pre" else t > last
                if not mask.any():
                    continue
                if kind == "constant" or length == 0:
                    inside[mask] = first if side == "pre" else last
                elif kind == "linear":
                    inside[mask] = first if side == "pre" else last
                    slope = self.in_slopes[0] if side == "pre" else self.out_slopes[-1]
                    extend[mask] = (t[mask] - inside[mask]) * slope
                else:
                    inside[mask], offset[mask] = self._fold(t[mask], side, kind)
            result = self._evaluate_inside(inside) + offset + extend
        bad = np.flatnonzero(~np.isfinite(result))
        if bad.size:
            raise InputError(f"{self.name}: evaluating at {t[bad[0]]:g} s overflows "
                             f"({self.pre_infinity}/{self.post_infinity} infinity)")
        return result.reshape(seconds.shape)

    def _fold(self, t: np.ndarray, side: str, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """Times inside the keys and value offsets for cycle, cycleRelative and oscillate."""
        first, last = self.times[0], self.times[-1]
        length = last - first
        ratio = (first - t if side == "pre" else t - last) / length
        whole = np.floor(ratio)
        within = (ratio - whole) * length
        cycles = whole + 1.0
        odd = np.mod(cycles, 2.0) == 1.0
        if kind == "oscillate":
            toward_start = odd if side == "post" else ~odd
            folded = np.where(toward_start, last - within, first + within)
        else:
            folded = last - within if side == "pre" else first + within
        offset = np.zeros_like(t)
        if kind == "cycleRelative":
            change = self.values[-1] - self.values[0]
            offset = cycles * change * (-1.0 if side == "pre" else 1.0)
        return folded, offset

    def _evaluate_inside(self, t: np.ndarray) -> np.ndarray:
        times, values = self.times, self.values
        if times.size == 1:
            return np.full(t.shape, values[0])
        index = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
        s = np.clip((t - times[index]) / self._span[index], 0.0, 1.0)
        u = s.copy()
        curved = self._xcurved[index]
        if curved.any():
            u[curved] = _solve_monotone_cubic(self._xcoef[index[curved]], s[curved])
        c = self._ycoef[index]
        result = ((c[:, 3] * u + c[:, 2]) * u + c[:, 1]) * u + c[:, 0]
        result = np.where(s == 0.0, values[index], result)
        return np.where(t >= times[-1], values[-1], result)


def _solve_monotone_cubic(coef: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``u`` in 0..1 with ``a1 u + a2 u^2 + a3 u^3 = s`` for increasing cubics (per row).

    Newton's method kept inside a shrinking bracket, bisecting when a step would leave
    it; each pass works only on the rows not yet within 1e-14 of their target, so the
    few slow ones (a handle at the far end of its span) cost little.
    """
    u = s.copy()
    active = np.arange(s.size)
    a1, a2, a3 = coef[:, 0], coef[:, 1], coef[:, 2]
    lo, hi = np.zeros(s.size), np.ones(s.size)
    for _ in range(200):
        x = u[active]
        b1, b2, b3 = a1[active], a2[active], a3[active]
        f = ((b3 * x + b2) * x + b1) * x - s[active]
        low = np.where(f < 0, x, lo[active])
        high = np.where(f > 0, x, hi[active])
        keep = (np.abs(f) > 1e-14) & (high - low > 1e-15)
        if not keep.any():
            break
        active, x, f, low, high = active[keep], x[keep], f[keep], low[keep], high[keep]
        d = (3 * b3[keep] * x + 2 * b2[keep]) * x + b1[keep]
        with np.errstate(divide="ignore", invalid="ignore"):
            step = x - f / d
        u[active] = np.where((step > low) & (step < high), step, 0.5 * (low + high))
        lo[active], hi[active] = low, high
    return u


def slope_angle(slope: float | np.ndarray) -> float | np.ndarray:
    """The tangent angle in degrees (seconds-value plane) of a slope in value per second.

    Element-wise for arrays.
    """
    return np.degrees(np.arctan(slope))
