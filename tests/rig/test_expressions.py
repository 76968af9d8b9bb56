"""The driver-expression grammar read straight from YAML nodes (ExpressionReader): each
form (number, name, source mapping with operations, combinations nested) into its tree,
operations' parameters normalised (true for the standard range, remap's default target),
names resolved against custom inputs and named drivers, and every malformed form placed
at its line and column while reading goes on with a zero."""

from __future__ import annotations

import pytest

from facerig.io.yamltree import Mark, compose
from facerig.rig.drivers import Chain, Combine, Const, Op, Ref
from facerig.rig.expressions import SOURCES, ExpressionReader


def _read(text: str, *, custom=(), named=()):
    reader = ExpressionReader("rig.yaml")
    reader.custom = {name: (0.0, 1.0) for name in custom}
    reader.named = set(named)
    expr = reader.expr(compose(text, "rig.yaml"), "weight")
    return expr, [(p.line, p.column, p.message) for p in reader.problems]


@pytest.mark.parametrize("text, expected", [
    ("0.25", Const(0.25)),
    ("3", Const(3.0)),
    ("browInnerUp", Ref("browInnerUp")),
    ("{value: -2}", Const(-2.0)),
    ("{input: jawOpen}", Ref("jawOpen")),
    ("{input: jawOpen, gain: 2, offset: -0.5}",
     Chain(Ref("jawOpen"), (Op("gain", (2.0,)), Op("offset", (-0.5,))))),
    # operations keep the order written, before or after the source
    ("{offset: 1, input: jawOpen, gain: 3}",
     Chain(Ref("jawOpen"), (Op("offset", (1.0,)), Op("gain", (3.0,))))),
    ("{input: jawOpen, clamp: true, ease: [0.2, 0.8]}",
     Chain(Ref("jawOpen"), (Op("clamp", (0.0, 1.0)), Op("ease", (0.2, 0.8))))),
    ("{input: jawOpen, clamp: false}", Ref("jawOpen")),  # switched off: no chain at all
    ("{input: jawOpen, remap: {from: [0.5, 1]}}",
     Chain(Ref("jawOpen"), (Op("remap", (0.5, 1.0, 0.0, 1.0)),))),
    ("{input: jawOpen, remap: {from: [1, 0], to: [2, 4]}}",
     Chain(Ref("jawOpen"), (Op("remap", (1.0, 0.0, 2.0, 4.0)),))),
    ("{input: jawOpen, ease: [1, 0], gamma: 0.5, side: negative}",
     Chain(Ref("jawOpen"), (Op("ease", (1.0, 0.0)), Op("gamma", (0.5,)),
                            Op("side", ("negative",))))),
    ("{input: jawOpen, curve: [[0, 0], [0.5, 1], [1, 0.25]]}",
     Chain(Ref("jawOpen"), (Op("curve", ((0.0, 0.5, 1.0), (0.0, 1.0, 0.25))),))),
    ("{max: [jawOpen, {sum: [0.5, mouthClose]}], gain: 2}",
     Chain(Combine("max", (Ref("jawOpen"), Combine("sum", (Const(0.5), Ref("mouthClose"))))),
           (Op("gain", (2.0,)),))),
    ("{product: [{input: jawOpen, side: positive}]}",
     Combine("product", (Chain(Ref("jawOpen"), (Op("side", ("positive",)),)),))),
])
def test_each_form_reads_into_its_tree(text, expected):
    expr, problems = _read(text)
    assert problems == []
    assert expr == expected


def test_names_resolve_to_named_values_custom_inputs_then_standard_inputs():
    expr, problems = _read("{min: [smile, blink_mix, jawOpen]}", custom=["blink_mix"],
                           named=["smile"])
    assert problems == []
    assert expr == Combine("min", (Ref("smile"), Ref("blink_mix"), Ref("jawOpen")))


def test_marks_place_each_node():
    expr, _ = _read("input: jawOpen\ngain:  2\n")
    assert expr.mark == Mark(1, 1)
    assert expr.source.mark == Mark(1, 8)
    assert expr.ops[0].mark == Mark(2, 1)  # an operation is placed at its key


@pytest.mark.parametrize("text, line, column, words", [
    ("[jawOpen, mouthClose]", 1, 1, "is a list; combine terms"),
    ("{gain: 2}", 1, 1, "has no source"),
    ("{input: jawOpen, value: 1}", 1, 18, "two sources ('input' and 'value')"),
    ("{input: jawOpen,\n gian: 2}", 2, 2, "unknown key 'gian'"),
    ("{input: 3}", 1, 9, "input must be a name"),
    ("{sum: []}", 1, 7, "sum takes a list of one or more terms"),
    ("{input: jawOpen, gamma: 0}", 1, 25, "gamma must be above 0"),
    ("{input: jawOpen, clamp: [1, 0]}", 1, 25, "is reversed"),
    ("{input: jawOpen, ease: [0.5, 0.5]}", 1, 24, "is empty"),
    ("{input: jawOpen, remap: {to: [0, 1]}}", 1, 25, "from"),
    ("{input: jawOpen, side: up}", 1, 24, "side must be positive or negative"),
    ("{input: jawOpen, curve: [[0, 0]]}", 1, 25, "two or more [x, y] points"),
    ("{input: jawOpen, curve: [[0, 0], [1, 1], [1, 2]]}", 1, 42, "must increase: 1 follows 1"),
    ("jawOpn", 1, 1, "unknown input 'jawOpn'"),
    ("null", 1, 1, "must be a number, an input name or a mapping"),
])
def test_malformed_forms_are_placed_and_read_as_zero_or_without_the_op(text, line, column, words):
    expr, problems = _read(text)
    assert len(problems) >= 1, expr
    got_line, got_column, message = problems[0]
    assert words in message
    assert (got_line, got_column) == (line, column)


def test_an_unknown_name_suggests_a_near_one_and_becomes_zero():
    expr, problems = _read("{sum: [jawOpen, blinkk]}", custom=["blink_mix"], named=["blink"])
    assert expr == Combine("sum", (Ref("jawOpen"), Const(0.0)))
    (_, _, message), = problems
    assert "'blinkk'" in message and "blink" in message.split("blinkk", 1)[1]


def test_every_error_is_collected_not_only_the_first():
    _, problems = _read("{sum: [jawOpn, {gain: 1}, {input: jawOpen, gamma: -1}]}")
    assert len(problems) == 3
    assert [column for _, column, _ in problems] == sorted(column for _, column, _ in problems)


def test_the_sources_are_input_value_and_the_combiners():
    assert SOURCES == ("input", "value", "sum", "max", "min", "product")
