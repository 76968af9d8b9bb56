"""YAML read as a tree that keeps where each value was written, for rigs and keyframes.

:func:`compose` parses text into PyYAML nodes (each with its line and column) and turns
every YAML error into one placed :class:`~facerig.errors.InputError`. A :class:`TreeReader`
then reads shapes out of the nodes — mappings with known keys, numbers, names, pairs —
and collects each problem with its position instead of stopping at the first, so one
error lists everything wrong with a file.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from facerig.errors import InputError, did_you_mean, located

__all__ = [
    "BOOL",
    "FLOAT",
    "INT",
    "MAX_DEPTH",
    "MAX_NODES",
    "Mark",
    "NULL",
    "Problem",
    "ProblemsError",
    "QUOTED",
    "STR",
    "TreeReader",
    "compose",
    "describe",
    "mark_of",
]

INT = "tag:yaml.org,2002:int"
FLOAT = "tag:yaml.org,2002:float"
STR = "tag:yaml.org,2002:str"
BOOL = "tag:yaml.org,2002:bool"
NULL = "tag:yaml.org,2002:null"
_CONSTRUCT = yaml.constructor.SafeConstructor()
#: The deepest nesting and the most values (aliases expanded) a file may hold.
MAX_DEPTH = 64
MAX_NODES = 1_000_000


@dataclass(frozen=True)
class Mark:
    """A 1-based line and column in a source file."""

    line: int
    column: int


def mark_of(node: Node) -> Mark:
    """Where ``node`` starts."""
    return Mark(node.start_mark.line + 1, node.start_mark.column + 1)


@dataclass(frozen=True)
class Problem:
    """One error in a file, at a 1-based line and column."""

    path: Path
    line: int
    column: int
    message: str

    def __str__(self) -> str:
        return f"{located(self.path, self.line, self.column)}: {self.message}"


class ProblemsError(InputError):
    """A file with problems; ``problems`` lists every one, in file order."""

    def __init__(self, problems: list[Problem]):
        self.problems = sorted(problems, key=lambda p: (str(p.path), p.line, p.column))
        if len(self.problems) == 1:
            text = str(self.problems[0])
        else:
            lines = "\n".join(f"  {p}" for p in self.problems)
            text = f"{len(self.problems)} problems in {self.problems[0].path}:\n{lines}"
        super().__init__(text)


#: The most of a scalar's text a message quotes: a file that is no YAML (a PNG, a log)
#: composes as one long scalar, and a message quotes only the start of its first line.
QUOTED = 40


def describe(node: Node) -> str:
    """How a message shows a node it did not expect: a scalar's text (its first line, at
    most :data:`QUOTED` characters, ``...`` marking the cut), or its kind."""
    if isinstance(node, ScalarNode):
        first = node.value.split("\n", 1)[0][:QUOTED]
        return repr(first) + ("..." if first != node.value else "")
    return "a list" if isinstance(node, SequenceNode) else "a mapping"


def compose(text: str, path: str | os.PathLike, *, error: type[ProblemsError] = ProblemsError,
            empty: str = "the file is empty") -> Node:
    """The node tree of YAML (or JSON) ``text``; every YAML error is raised as ``error``
    placed at its line and column, an empty document as ``empty``."""
    path = Path(path)
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except RecursionError:
        raise error([Problem(path, 1, 1, f"nested deeper than the {MAX_DEPTH}-level limit; "
                                         f"no real file comes near it")]) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        raise error([Problem(path, line, column, f"not valid YAML: {exc.problem}")]) from None
    except yaml.reader.ReaderError as exc:  # a character YAML does not allow
        before = text[: exc.position]
        line, column = before.count("\n") + 1, len(before) - before.rfind("\n")
        raise error([Problem(path, line, column, f"not valid YAML: {exc.reason} "
                                                 f"(character {exc.character!r})")]) from None
    if root is None:
        raise error([Problem(path, 1, 1, empty)])
    bad = _first_bad_scalar(root) or _past_limits(root)
    if bad is not None:
        node, reason = bad
        mark = mark_of(node)
        raise error([Problem(path, mark.line, mark.column, reason)])
    return root


def _children(node: Node) -> list[Node]:
    if isinstance(node, SequenceNode):
        return list(node.value)
    if isinstance(node, MappingNode):
        return [item for pair in node.value for item in pair]
    return []


def _past_limits(root: Node) -> tuple[Node, str] | None:
    """The first node whose tree, aliases expanded, is deeper than :data:`MAX_DEPTH` or
    larger than :data:`MAX_NODES` (a "billion laughs" alias bomb), with why; else None.

    Sizes are summed over the shared nodes, never expanded, so the check is linear.
    """
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    open_: set[int] = set()  # the nodes on the path being walked
    stack: list[tuple[Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        children = _children(node)
        if done:
            open_.discard(key)
            size[key] = 1 + sum(size[id(child)] for child in children)
            depth[key] = 1 + max((depth[id(child)] for child in children), default=0)
            if depth[key] > MAX_DEPTH:
                return node, (f"nested deeper than the {MAX_DEPTH}-level limit; no real file "
                              f"comes near it")
            if size[key] > MAX_NODES:
                return node, (f"expands to more than {MAX_NODES} values through its aliases "
                              f"(the limit; no real file comes near it)")
            continue
        if key in size:
            continue
        open_.add(key)
        stack.append((node, True))
        for child in children:
            if id(child) in open_:
                return child, "an alias refers to a value that contains it"
            if id(child) not in size:
                stack.append((child, False))
    return None


_KNOWN_TAGS = {INT, FLOAT, STR, BOOL, NULL, "tag:yaml.org,2002:map",
               "tag:yaml.org,2002:seq"}


def _first_bad_scalar(root: Node) -> tuple[Node, str] | None:
    """The first node whose tag is not plain data (``!!python/object``) or whose scalar its
    tag cannot hold (``!!int abc``), with why; None when every node is plain data.

    Walks without recursion and visits an aliased node once, however often it is used.
    """
    seen: set[int] = set()
    stack = [root]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if node.tag not in _KNOWN_TAGS:
            return node, f"not valid YAML (tag {node.tag!r} is not allowed here; only plain data is read)"
        if isinstance(node, ScalarNode):
            try:
                _CONSTRUCT.construct_object(node)
            except (ValueError, TypeError, yaml.YAMLError) as exc:
                return node, (f"not valid YAML ({node.value!r} is not a valid "
                              f"{node.tag.rsplit(':', 1)[-1]}: {exc})")
        elif isinstance(node, SequenceNode):
            stack.extend(reversed(node.value))
        else:
            stack.extend(item for pair in reversed(node.value) for item in reversed(pair))
    return None


class TreeReader:
    """Reads values of expected shapes out of a composed tree, collecting placed problems.

    Each reading method returns the value, or None after recording why it could not.
    """

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        self.problems: list[Problem] = []

    def error(self, where: Node | Mark, message: str) -> None:
        """Record a problem at a node or a mark."""
        mark = where if isinstance(where, Mark) else mark_of(where)
        self.problems.append(Problem(self.path, mark.line, mark.column, message))

    def raise_problems(self, error: type[ProblemsError] = ProblemsError) -> None:
        """Raise every recorded problem at once, if there is any."""
        if self.problems:
            raise error(self.problems)

    def mapping(
        self, node: Node, what: str, keys: tuple[str, ...], required: tuple[str, ...] = ()
    ) -> dict[str, tuple[Node, Node]] | None:
        """The items of a mapping, by key, in the order written; unknown keys are problems
        (``keys`` empty: any key)."""
        if not isinstance(node, MappingNode):
            self.error(node, f"{what} must be a mapping, not {describe(node)}")
            return None
        items: dict[str, tuple[Node, Node]] = {}
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, ScalarNode) else None
            if not isinstance(key, str):
                self.error(key_node, f"{what}: keys must be names, not {describe(key_node)}")
            elif key in items:
                self.error(key_node, f"{what}: key {key!r} is given twice")
            elif keys and key not in keys:
                self.error(key_node, f"{what}: unknown key {key!r} (expected {', '.join(keys)})"
                                     f"{did_you_mean(key, keys)}")
            else:
                items[key] = (key_node, value_node)
        for key in required:
            if key not in items:
                self.error(node, f"{what} has no {key!r}")
        return items

    def sequence(self, node: Node, what: str) -> list[Node] | None:
        """The items of a list of one or more items."""
        if isinstance(node, SequenceNode) and node.value:
            return list(node.value)
        self.error(node, f"{what} must be a list of one or more items, not {describe(node)}")
        return None

    @staticmethod
    def value(node: ScalarNode) -> Any:
        """A scalar's value as its tag reads (:func:`compose` has checked that it does)."""
        return _CONSTRUCT.construct_object(node)

    def number(self, node: Node, what: str) -> float | None:
        """A finite number."""
        if isinstance(node, ScalarNode) and node.tag in (INT, FLOAT):
            try:
                value = float(self.value(node))
            except (OverflowError, ValueError):  # an integer of hundreds of digits
                value = math.inf
            if math.isfinite(value):
                return value
        self.error(node, f"{what} must be a finite number, not {describe(node)}")
        return None

    def string(self, node: Node, what: str) -> str | None:
        """A non-empty name or path, stripped."""
        if isinstance(node, ScalarNode) and node.tag == STR and node.value.strip():
            return node.value.strip()
        self.error(node, f"{what} must be a name or path, not {describe(node)}")
        return None

    def flag(self, node: Node) -> bool | None:
        """``true`` or ``false``, or None (no problem recorded: the caller says what else fits)."""
        if isinstance(node, ScalarNode) and node.tag == BOOL:
            return bool(self.value(node))
        return None

    def boolean(self, node: Node, what: str) -> bool | None:
        """``true`` or ``false``."""
        flag = self.flag(node)
        if flag is None:
            self.error(node, f"{what} must be true or false, not {describe(node)}")
        return flag

    def pair(self, node: Node, what: str, *, ordered: bool = False,
             distinct: bool = False) -> tuple[float, float] | None:
        """``[a, b]``; ``ordered`` asks a <= b, ``distinct`` asks a != b."""
        if not isinstance(node, SequenceNode) or len(node.value) != 2:
            self.error(node, f"{what} must be a pair [a, b], not {describe(node)}")
            return None
        a, b = (self.number(item, what) for item in node.value)
        if a is None or b is None:
            return None
        if ordered and a > b:
            self.error(node, f"{what} [{a:g}, {b:g}] is reversed; expected [low, high]")
            return None
        if distinct and a == b:
            self.error(node, f"{what} [{a:g}, {b:g}] is empty; its ends must differ")
            return None
        return a, b
