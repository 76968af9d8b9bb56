"""The position-keeping YAML reader shared by rigs and keyframes."""

from __future__ import annotations

import pytest

from facerig.io.yamltree import (QUOTED, Mark, ProblemsError, TreeReader, compose, describe,
                                 mark_of)


def test_nodes_keep_their_line_and_column():
    root = compose("a: 1\nb:\n  - x\n  -   y\n", "f.yaml")
    (_, a), (_, b) = root.value
    assert mark_of(a) == Mark(1, 4)
    assert [mark_of(item) for item in b.value] == [Mark(3, 5), Mark(4, 7)]


@pytest.mark.parametrize("text, where, reason", [
    ("a: [1, 2\n", "f.yaml:2:1", "not valid YAML: expected ',' or ']'"),
    ("a: !!python/object:os.system x\n", "f.yaml:1:4", "tag 'tag:yaml.org,2002:python/object:os.system' is not allowed"),
    ("a:\n  b: !!int abc\n", "f.yaml:2:6", "'abc' is not a valid int"),
    ("a: 1\nb: \x07\n", "f.yaml:2:4", "not valid YAML: special characters are not allowed"),
])
def test_every_yaml_error_is_placed(text, where, reason):
    with pytest.raises(ProblemsError) as info:
        compose(text, "f.yaml")
    message = str(info.value)
    assert message.startswith(where + ": ") and reason in message


def test_an_empty_document_is_refused_with_the_callers_words():
    with pytest.raises(ProblemsError, match="^f.yaml:1:1: nothing here$"):
        compose("# only a comment\n", "f.yaml", empty="nothing here")


def _bomb(levels: int) -> str:
    lines = ["a0: &a0 [1, 1]"] + [f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def test_aliases_are_shared_not_expanded_up_to_the_limit():
    root = compose(_bomb(12), "ok.yaml")  # 2**13 values expanded: well inside the limit
    assert len(root.value) == 12


def test_an_alias_bomb_is_refused_quickly_at_the_value_that_passes_the_limit():
    # 2**40 values if expanded; sizes are summed over shared nodes, so this takes no time
    with pytest.raises(ProblemsError, match=r"^bomb.yaml:19:6: expands to more than 1000000 "
                                            r"values through its aliases"):
        compose(_bomb(41), "bomb.yaml")


def test_an_alias_inside_itself_is_refused():
    with pytest.raises(ProblemsError, match="an alias refers to a value that contains it"):
        compose("a: &a [1, *a]\n", "loop.yaml")


@pytest.mark.parametrize("depth", [65, 5000])
def test_deep_nesting_is_refused_with_the_limit(depth):
    with pytest.raises(ProblemsError, match="nested deeper than the 64-level limit"):
        compose("[" * depth + "]" * depth + "\n", "deep.yaml")


def test_reader_collects_every_problem_in_file_order():
    root = compose("gain: high\nrange: [2, 1]\nextra: 3\n", "r.yaml")
    reader = TreeReader("r.yaml")
    items = reader.mapping(root, "driver", ("gain", "range"))
    assert set(items) == {"gain", "range"}
    assert reader.number(items["gain"][1], "gain") is None
    assert reader.pair(items["range"][1], "range", ordered=True) is None
    with pytest.raises(ProblemsError) as info:
        reader.raise_problems()
    assert [(p.line, p.column) for p in info.value.problems] == [(1, 7), (2, 8), (3, 1)]
    assert "unknown key 'extra' (expected gain, range)" in info.value.problems[2].message
    assert str(info.value).startswith("3 problems in r.yaml:\n  r.yaml:1:7: gain must be a finite number")


@pytest.mark.parametrize("text", ["9" * 400, "-" + "9" * 400, "1.0e+400", ".nan", ".inf"])
def test_a_number_past_float_range_is_a_problem_not_a_crash(text):
    root = compose(f"gain: {text}\n", "r.yaml")
    reader = TreeReader("r.yaml")
    assert reader.number(root.value[0][1], "gain") is None
    shown = repr(text[:QUOTED]) + ("..." if len(text) > QUOTED else "")  # a long one is cut
    assert [(p.line, p.column, p.message) for p in reader.problems] == [
        (1, 7, f"gain must be a finite number, not {shown}")]


@pytest.mark.parametrize("text, shown", [
    ("short", "'short'"),
    ("x" * 100, "'" + "x" * 40 + "'..."),
    ("|\n  first line\n  second line\n", "'first line'..."),
])
def test_describe_quotes_at_most_the_start_of_one_line(text, shown):
    assert describe(compose(text, "f.yaml")) == shown
