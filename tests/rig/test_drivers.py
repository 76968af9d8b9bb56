"""Driver expressions: hand-computed values of every operation and combiner, the order of
a chain, interval bounds that hold every value, and the evaluation order with its cycles."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.rig.drivers import (
    Chain,
    Combine,
    Const,
    Op,
    Ref,
    bounds,
    evaluate,
    evaluate_graph,
    evaluation_order,
)

X = np.array([-0.5, 0.0, 0.25, 0.5, 1.0, 1.5])


def chain(*ops: Op, name: str = "x") -> Chain:
    return Chain(Ref(name), ops)


def run(expr, **values) -> np.ndarray:
    frames = len(next(iter(values.values()))) if values else 1
    return evaluate(expr, {k: np.asarray(v, dtype=np.float64) for k, v in values.items()}, frames)


@pytest.mark.parametrize(
    "op, expected",
    [
        (Op("gain", (2.0,)), [-1.0, 0.0, 0.5, 1.0, 2.0, 3.0]),
        (Op("offset", (-0.25,)), [-0.75, -0.25, 0.0, 0.25, 0.75, 1.25]),
        # (x - 0.25) / 0.5, clamped to 0..1, onto 0..1
        (Op("remap", (0.25, 0.75, 0.0, 1.0)), [0.0, 0.0, 0.0, 0.5, 1.0, 1.0]),
        # onto a reversed range: 1 - that
        (Op("remap", (0.25, 0.75, 1.0, 0.0)), [1.0, 1.0, 1.0, 0.5, 0.0, 0.0]),
        (Op("clamp", (0.0, 1.0)), [0.0, 0.0, 0.25, 0.5, 1.0, 1.0]),
        # smoothstep 3t^2 - 2t^3: t = 0.25 -> 0.15625, t = 0.5 -> 0.5
        (Op("ease", (0.0, 1.0)), [0.0, 0.0, 0.15625, 0.5, 1.0, 1.0]),
        # edges 0..2: t = x / 2
        (Op("ease", (0.0, 2.0)), [0.0, 0.0, 0.04296875, 0.15625, 0.5, 0.84375]),
        # sign-preserving power
        (Op("gamma", (2.0,)), [-0.25, 0.0, 0.0625, 0.25, 1.0, 2.25]),
        # through (0, 0), (0.5, 0.1), (1, 1); constant beyond the ends
        (Op("curve", ((0.0, 0.5, 1.0), (0.0, 0.1, 1.0))), [0.0, 0.0, 0.05, 0.1, 1.0, 1.0]),
        (Op("side", ("positive",)), [0.0, 0.0, 0.25, 0.5, 1.0, 1.5]),
        (Op("side", ("negative",)), [0.5, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ],
    ids=lambda v: v.name if isinstance(v, Op) else None,
)
def test_operation_values(op: Op, expected: list[float]) -> None:
    np.testing.assert_allclose(run(chain(op), x=X), expected, atol=1e-12)


def test_chain_applies_in_written_order() -> None:
    gain_then_clamp = chain(Op("gain", (2.0,)), Op("clamp", (0.0, 1.0)))
    clamp_then_gain = chain(Op("clamp", (0.0, 1.0)), Op("gain", (2.0,)))
    np.testing.assert_allclose(run(gain_then_clamp, x=[0.75]), [1.0])
    np.testing.assert_allclose(run(clamp_then_gain, x=[0.75]), [1.5])


@pytest.mark.parametrize(
    "kind, expected",
    [("sum", [0.9, 1.9]), ("max", [0.6, 0.8]), ("min", [0.1, 0.5]), ("product", [0.012, 0.24])],
)
def test_combiners(kind: str, expected: list[float]) -> None:
    # a = 0.2, 0.5 and b = 0.1, 0.8 with the constant 0.6 as a third term
    expr = Combine(kind, (Ref("a"), Ref("b"), Const(0.6)))
    np.testing.assert_allclose(run(expr, a=[0.2, 0.5], b=[0.1, 0.8]), expected, atol=1e-12)


def test_missing_input_reads_zero() -> None:
    expr = Combine("sum", (Ref("present"), Chain(Ref("absent"), (Op("offset", (0.5,)),))))
    np.testing.assert_allclose(run(expr, present=[0.25, 0.5]), [0.75, 1.0])


def test_signed_driver_picks_one_side() -> None:
    axis = Combine("sum", (Ref("raise"), Chain(Ref("lower"), (Op("gain", (-1.0,)),))))
    graph = {
        "axis": axis,
        "stretch": Chain(Ref("axis"), (Op("side", ("positive",)),)),
        "compress": Chain(Ref("axis"), (Op("side", ("negative",)),)),
    }
    order, cycles = evaluation_order(graph)
    assert not cycles
    inputs = {"raise": np.array([0.8, 0.2, 0.5]), "lower": np.array([0.2, 0.7, 0.5])}
    out = evaluate_graph(graph, order, inputs, 3)
    np.testing.assert_allclose(out["stretch"], [0.6, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(out["compress"], [0.0, 0.5, 0.0], atol=1e-12)


def test_evaluation_order_and_limits() -> None:
    graph = {"layer": Chain(Ref("mid"), (Op("gain", (3.0,)),)), "mid": Ref("x"),
             "top": Chain(Ref("layer"), (Op("gain", (0.5,)),))}
    order, cycles = evaluation_order(graph)
    assert not cycles
    assert order.index("mid") < order.index("layer") < order.index("top")
    out = evaluate_graph(graph, order, {"x": np.array([0.1, 0.5])}, 2, {"layer": (0.0, 1.0)})
    np.testing.assert_allclose(out["layer"], [0.3, 1.0])
    np.testing.assert_allclose(out["top"], [0.15, 0.5])  # sees the clipped weight


def test_cycles_are_found_with_their_path() -> None:
    graph = {"a": Ref("b"), "b": Combine("max", (Ref("x"), Ref("c"))), "c": Ref("a"),
             "d": Ref("d"), "e": Ref("a")}
    _, cycles = evaluation_order(graph)
    paths = sorted(names for _, names in cycles)
    assert paths == [["a", "b", "c", "a"], ["d", "d"]]
    closing = {tuple(names): ref.name for ref, names in cycles}
    assert closing[("a", "b", "c", "a")] == "a"


def test_bounds_by_hand() -> None:
    unit = {"x": (0.0, 1.0), "y": (0.0, 1.0), "s": (-1.0, 1.0)}
    assert bounds(Combine("sum", (Ref("x"), Ref("y"))), unit) == (0.0, 2.0)
    assert bounds(chain(Op("gain", (-2.0,))), unit) == (-2.0, 0.0)
    assert bounds(Combine("product", (Ref("s"), Const(3.0))), unit) == (-3.0, 3.0)
    assert bounds(chain(Op("side", ("negative",)), name="s"), unit) == (0.0, 1.0)
    # the curve's peak inside the input range counts, not only its ends
    peak = Op("curve", ((0.0, 0.5, 1.0), (0.0, 2.0, 0.0)))
    assert bounds(chain(peak), unit) == (0.0, 2.0)
    assert bounds(chain(Op("gain", (4.0,)), Op("clamp", (0.0, 1.0))), unit) == (0.0, 1.0)


# --- properties ----------------------------------------------------------------------

values = st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=20).map(np.array)
ends = st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0))


@settings(max_examples=60, deadline=None)
@given(values, ends)
def test_clamp_stays_in_range(x: np.ndarray, pair: tuple[float, float]) -> None:
    lo, hi = sorted(pair)
    out = run(chain(Op("clamp", (lo, hi))), x=x)
    assert np.all((out >= lo) & (out <= hi))


@settings(max_examples=60, deadline=None)
@given(values, ends, ends)
def test_remap_stays_in_target(x: np.ndarray, source: tuple, target: tuple) -> None:
    if source[0] == source[1]:
        source = (source[0], source[0] + 1.0)
    out = run(chain(Op("remap", (*source, *target))), x=x)
    lo, hi = sorted(target)
    assert np.all((out >= lo - 1e-12) & (out <= hi + 1e-12))


@settings(max_examples=60, deadline=None)
@given(st.lists(values, min_size=1, max_size=4).filter(lambda t: len({len(a) for a in t}) == 1))
def test_max_and_min_bound_each_term(terms: list[np.ndarray]) -> None:
    names = [f"t{i}" for i in range(len(terms))]
    given_values = dict(zip(names, terms))
    top = run(Combine("max", tuple(Ref(n) for n in names)), **given_values)
    bottom = run(Combine("min", tuple(Ref(n) for n in names)), **given_values)
    for term in terms:
        assert np.all(top >= term) and np.all(bottom <= term)


exprs = st.recursive(
    st.one_of(st.sampled_from([Ref("x"), Ref("y")]), st.floats(-2, 2).map(Const)),
    lambda inner: st.one_of(
        st.builds(lambda k, ts: Combine(k, tuple(ts)),
                  st.sampled_from(["sum", "max", "min", "product"]),
                  st.lists(inner, min_size=1, max_size=3)),
        st.builds(lambda e, op: Chain(e, (op,)), inner, st.sampled_from([
            Op("gain", (-1.5,)), Op("offset", (0.3,)), Op("remap", (0.2, 0.8, 1.0, -1.0)),
            Op("clamp", (0.0, 1.0)), Op("ease", (0.0, 1.0)), Op("gamma", (2.2,)),
            Op("curve", ((-1.0, 0.0, 1.0), (1.0, -0.5, 2.0))), Op("side", ("negative",)),
        ])),
    ),
    max_leaves=8,
)


@settings(max_examples=80, deadline=None)
@given(exprs, st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=1, max_size=16))
def test_bounds_hold_every_value(expr, samples) -> None:
    x, y = (np.array(column) for column in zip(*samples))
    out = run(expr, x=x, y=y)
    lo, hi = bounds(expr, {"x": (0.0, 1.0), "y": (0.0, 1.0)})
    slack = 1e-9 * max(1.0, abs(lo), abs(hi))
    assert np.all(out >= lo - slack) and np.all(out <= hi + slack)
