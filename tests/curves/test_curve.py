"""Curve evaluation against Hermite and Bezier spans and tangent rules worked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.curves.curve import TANGENT_TYPES, Curve, CurveError, Key
from facerig.errors import InputError

TOL = 1e-6


def hermite(s, v0, v1, m0, m1, span):
    """The cubic Hermite basis, written out (s in 0..1, slopes per second)."""
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    return h00 * v0 + h10 * span * m0 + h01 * v1 + h11 * span * m1


def de_casteljau(points, u):
    """A point of the Bezier curve through control points ``points`` (4x2) at ``u``."""
    p = np.array(points, dtype=float)
    while len(p) > 1:
        p = (1 - u) * p[:-1] + u * p[1:]
    return p[0]


def test_non_weighted_fixed_span_is_the_hermite():
    m0, m1 = math.tan(math.radians(30)), math.tan(math.radians(-20))
    curve = Curve([0.0, 2.0], [0.25, 1.0], in_types="fixed", out_types="fixed",
                  in_angles=[0, -20], out_angles=[30, 0], in_weights=[5, 7])
    s = np.linspace(0, 1, 11)
    expected = hermite(s, 0.25, 1.0, m0, m1, 2.0)
    assert np.max(np.abs(curve.evaluate(2.0 * s) - expected)) < TOL
    # Worked at s = 0.5: (0.25 + 1) / 2 + 2 * (m0 - m1) / 8.
    assert curve.evaluate(1.0) == pytest.approx(0.625 + (m0 - m1) / 4, abs=1e-12)


def test_weighted_span_is_the_bezier_through_its_handles():
    # Out handle: 60 degrees, weight 1.2 -> P1 = P0 + 1.2 (cos 60, sin 60) / 3.
    # In handle of the next key: 10 degrees, weight 0.9 -> P2 = P3 - 0.9 (cos 10, sin 10) / 3.
    curve = Curve([0.0, 1.0], [0.0, 1.0], in_types="fixed", out_types="fixed",
                  out_angles=[60, 0], out_weights=[1.2, 1], in_angles=[0, 10],
                  in_weights=[1, 0.9], weighted=True)
    a60, a10 = math.radians(60), math.radians(10)
    points = [(0, 0), (0.4 * math.cos(a60), 0.4 * math.sin(a60)),
              (1 - 0.3 * math.cos(a10), 1 - 0.3 * math.sin(a10)), (1, 1)]
    for u in np.linspace(0, 1, 21):
        x, y = de_casteljau(points, u)
        assert curve.evaluate(x) == pytest.approx(y, abs=TOL)


def test_weighted_with_default_weights_matches_non_weighted_thirds():
    # A weighted tangent whose x is a third of the span is the Hermite again.
    angle = 25.0
    slope = math.tan(math.radians(angle))
    weight = 1.5 / math.cos(math.radians(angle))  # x = 1.5 = the span
    weighted = Curve([0, 1.5], [0, 1], in_types=["flat", "fixed"],
                     out_types=["fixed", "flat"], out_angles=[angle, 0],
                     out_weights=[weight, 1], in_angles=[0, angle], in_weights=[1, weight],
                     weighted=True)
    t = np.linspace(0, 1.5, 31)
    expected = hermite(t / 1.5, 0, 1, slope, slope, 1.5)
    assert np.max(np.abs(weighted.evaluate(t) - expected)) < TOL


# Keys for the rule tests: t = 0, 1, 3, 4 and v = 0, 2, 3, 0.
T, V = [0.0, 1.0, 3.0, 4.0], [0.0, 2.0, 3.0, 0.0]


@pytest.mark.parametrize("kind, in_slopes, out_slopes", [
    # spline: neighbours' slope; ends: the slope of the one span (2 and -3).
    ("spline", [2, 1, -2 / 3, -3], [2, 1, -2 / 3, -3]),
    ("linear", [2, 2, 0.5, -3], [2, 0.5, -3, -3]),
    ("flat", [0, 0, 0, 0], [0, 0, 0, 0]),
    # plateau: ends flat, key 2 (v = 3) is a peak; key 1 keeps the spline slope.
    ("plateau", [0, 1, 0, 0], [0, 1, 0, 0]),
    # auto: key 1 spline 1 is within 3 x 2 and 3 x 0.5 -> 1; key 2 a peak -> 0.
    ("auto", [0, 1, 0, 0], [0, 1, 0, 0]),
    # clamped: no neighbour values equal, so spline.
    ("clamped", [2, 1, -2 / 3, -3], [2, 1, -2 / 3, -3]),
])
def test_tangent_rules(kind, in_slopes, out_slopes):
    curve = Curve(T, V, in_types=kind, out_types=kind)
    np.testing.assert_allclose(curve.in_slopes, in_slopes, atol=1e-12)
    np.testing.assert_allclose(curve.out_slopes, out_slopes, atol=1e-12)


def test_auto_limits_the_slope_and_plateau_does_not():
    # Key 1: spline slope 1.1 / 2 = 0.55; 3 x the slope after it, 3 x 0.1 = 0.3, limits auto.
    t, v = [0.0, 1.0, 2.0], [0.0, 1.0, 1.1]
    assert Curve(t, v, in_types="auto", out_types="auto").out_slopes[1] == pytest.approx(0.3)
    assert Curve(t, v, in_types="plateau", out_types="plateau").out_slopes[1] == \
        pytest.approx(0.55)


def test_clamped_flattens_beside_an_equal_neighbour():
    curve = Curve([0, 1, 2, 3], [0, 1, 1, 0], in_types="clamped", out_types="clamped")
    np.testing.assert_allclose(curve.out_slopes, [1, 0, 0, -1], atol=1e-12)
    # Flat tangents at equal keys make the hold exactly flat.
    np.testing.assert_allclose(curve.evaluate(np.linspace(1, 2, 9)), 1.0, atol=1e-12)


def test_span_values_by_hand():
    curve = Curve(T, V, in_types="spline", out_types="spline")
    # Span 1..3, s = 0.5: (2 + 3) / 2 + 2 * (1 - (-2/3)) / 8.
    assert curve.evaluate(2.0) == pytest.approx(2.5 + (1 + 2 / 3) / 4, abs=1e-12)
    linear = Curve(T, V, in_types="linear", out_types="linear")
    np.testing.assert_allclose(linear.evaluate([0.5, 2.0, 3.5]), [1.0, 2.5, 1.5], atol=1e-12)


def test_step_and_stepnext():
    t, v = [0.0, 1.0, 2.0], [0.0, 1.0, 0.5]
    step = Curve(t, v, in_types="flat", out_types="step")
    np.testing.assert_allclose(step.evaluate([0, 0.99, 1, 1.5, 2, 3]), [0, 0, 1, 1, 0.5, 0.5])
    following = Curve(t, v, in_types="flat", out_types="stepnext")
    np.testing.assert_allclose(following.evaluate([0, 0.01, 1, 1.5, 2]), [0, 1, 1, 0.5, 0.5])


# Infinity on the linear curve (0, 0) (1, 1) (2, 0.5): one cycle is 2 s, changing by 0.5.
@pytest.mark.parametrize("kind, times, values", [
    ("constant", [-1, 3], [0, 0.5]),
    ("linear", [-1, 3], [-1, 0]),  # slopes 1 before, -0.5 after
    ("cycle", [-0.5, 2.5, 4.5], [0.75, 0.5, 0.5]),
    ("cycleRelative", [-0.5, 2.5, 4.5, -2.5], [0.25, 1.0, 1.5, -0.25]),
    ("oscillate", [-0.5, 2.5, 4.5, -2.5], [0.5, 0.75, 0.5, 0.75]),
])
def test_infinity(kind, times, values):
    curve = Curve([0, 1, 2], [0, 1, 0.5], in_types="linear", out_types="linear",
                  pre_infinity=kind, post_infinity=kind)
    np.testing.assert_allclose(curve.evaluate(times), values, atol=1e-12)


def test_single_key_curve_is_constant_even_when_cycling():
    curve = Curve([1.0], [0.3], pre_infinity="cycle", post_infinity="oscillate")
    np.testing.assert_allclose(curve.evaluate([-5, 1, 9]), 0.3)


def test_evaluate_keeps_shape_and_dtype():
    curve = Curve(T, V)
    grid = np.linspace(-1, 5, 12).reshape(3, 4)
    result = curve.evaluate(grid)
    assert result.shape == (3, 4) and result.dtype == np.float64
    assert curve.evaluate(2.0).shape == ()
    np.testing.assert_array_equal(result.ravel(), [curve.evaluate(t) for t in grid.ravel()])


def test_keys_round_trip_through_records():
    curve = Curve(T, V, in_types=["linear", "fixed", "auto", "flat"],
                  out_types=["step", "spline", "fixed", "clamped"], in_angles=[0, 12, 0, 0],
                  out_angles=[0, 0, -40, 0], breakdown=[False, True, False, False])
    again = Curve.from_keys(curve.keys)
    assert again.keys == curve.keys
    assert isinstance(curve.keys[0], Key)
    assert (curve.start, curve.end, len(curve)) == (0.0, 4.0, 4)


@pytest.mark.parametrize("build, message", [
    (lambda: Curve([], []), "no keys"),
    (lambda: Curve([0, 2, 1], [0, 1, 2]), "key 2 at 1 s does not come after key 1"),
    (lambda: Curve([0, 0], [0, 1]), "increasing time order"),
    (lambda: Curve([0, 1], [0, 1], in_types="smooth"), "unknown in tangent type 'smooth'"),
    (lambda: Curve([0, 1], [0, 1], out_types=["auto", "bouncy"]), "key 1 has unknown out"),
    (lambda: Curve([0, 1], [0, 1], pre_infinity="mirror"), "unknown pre-infinity"),
    (lambda: Curve([0, 1], [0, 1, 2]), "3 values for 2 key times"),
    (lambda: Curve([0, 1], [0, np.nan]), "non-finite value"),
    (lambda: Curve([0, 1], [0, 1], out_types="fixed", out_angles=90), "between -90 and 90"),
    (lambda: Curve([0, 1], [0, 1], out_types="fixed", out_weights=0, weighted=True),
     "positive weight"),
])
def test_bad_curves(build, message):
    with pytest.raises(CurveError, match=message) as info:
        build()
    assert isinstance(info.value, InputError) and info.value.exit_code == 2


def test_error_names_the_key():
    with pytest.raises(CurveError) as info:
        Curve([0, 1, 2, 1.5], [0, 0, 0, 0], name="jawOpen")
    assert info.value.index == 3 and str(info.value).startswith("jawOpen:")


# -- invariants ------------------------------------------------------------------------

computed = st.sampled_from([t for t in TANGENT_TYPES if t != "fixed"])


@st.composite
def curves(draw, kinds=computed, weighted=st.booleans()):
    n = draw(st.integers(1, 8))
    gaps = draw(st.lists(st.floats(0.05, 3.0), min_size=n, max_size=n))
    times = np.cumsum(gaps) - gaps[0]
    values = draw(st.lists(st.floats(-2, 2), min_size=n, max_size=n))
    ins = draw(st.lists(kinds, min_size=n, max_size=n))
    outs = draw(st.lists(kinds, min_size=n, max_size=n))
    angles = st.lists(st.floats(-85, 85), min_size=n, max_size=n)
    weights = st.lists(st.floats(0.05, 4.0), min_size=n, max_size=n)
    return Curve(times, values, in_types=ins, out_types=outs, in_angles=draw(angles),
                 out_angles=draw(angles), in_weights=draw(weights), out_weights=draw(weights),
                 weighted=draw(weighted))


@settings(max_examples=60, deadline=None)
@given(curves(kinds=st.sampled_from(TANGENT_TYPES)))
def test_curves_pass_through_their_keys(curve):
    np.testing.assert_allclose(curve.evaluate(curve.times), curve.values, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(curves(kinds=st.sampled_from(TANGENT_TYPES)))
def test_spans_meet_at_their_keys(curve):
    # Approaching each key from the left lands on its value (no jumps unless stepping).
    eps = 1e-9
    inner = curve.times[1:]
    left = curve.evaluate(inner - eps)
    stepping = np.isin(curve.out_types[:-1], ["step", "stepnext"])
    np.testing.assert_allclose(left[~stepping], curve.values[1:][~stepping], atol=1e-6)


@settings(max_examples=60, deadline=None)
@given(curves(kinds=st.just("auto")))
def test_auto_tangents_never_overshoot(curve):
    t = np.linspace(curve.start, curve.end, 400)
    index = np.clip(np.searchsorted(curve.times, t, side="right") - 1, 0, len(curve) - 1)
    nxt = np.minimum(index + 1, len(curve) - 1)
    low = np.minimum(curve.values[index], curve.values[nxt]) - 1e-9
    high = np.maximum(curve.values[index], curve.values[nxt]) + 1e-9
    y = curve.evaluate(t)
    assert np.all((y >= low) & (y <= high))


def test_many_times_at_once():
    rng = np.random.default_rng(7)
    times = np.cumsum(rng.uniform(0.02, 0.2, 400))
    curve = Curve(times, rng.random(400), in_types="auto", out_types="auto", weighted=True)
    t = np.linspace(times[0], times[-1], 100_000)
    y = curve.evaluate(t)
    assert y.shape == (100_000,) and np.all(np.isfinite(y))
    sample = rng.choice(100_000, 50, replace=False)
    np.testing.assert_allclose(y[sample], [curve.evaluate(t[i]) for i in sample], atol=1e-12)


@pytest.mark.parametrize("build, message", [
    (lambda: Curve([0, 1], [0, 1e6 + 1]), "key 1 has a value of 1e\\+06, past the limit of ±1e\\+06"),
    (lambda: Curve([-1e7 - 1, 0], [0, 1]), "key 0 has a time of -1e\\+07, past the limit"),
    (lambda: Curve([0, 5e-7], [0, 1]), "closer than the limit of 1e-06 s"),
    (lambda: Curve([0, 1], [0, 1], in_types="fixed", in_weights=2e6, weighted=True),
     "in weight of 2e\\+06, past the limit of ±1e\\+06"),
    (lambda: Curve([0, 1], ["a", "b"]), "the values are not numbers"),
])
def test_keys_past_the_limits(build, message) -> None:
    with pytest.raises(CurveError, match=message):
        build()


def test_keys_at_the_limits_are_kept() -> None:
    times, values = np.array([-1e7, -1e7 + 1e-6, 1e7]), np.array([1e6, -1e6, 1e6])
    curve = Curve(times, values, in_types="linear", out_types="linear")
    probe = np.array([-1e7, -1e7 + 5e-7, 0.0, 5e6, 1e7, 2e7])
    assert curve.evaluate(probe) == pytest.approx(np.interp(probe, times, values), abs=1e-3)
