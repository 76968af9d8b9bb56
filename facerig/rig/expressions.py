"""The driver-expression grammar: a number, a name, or a mapping of one source and its
operations, read from YAML nodes into :mod:`facerig.rig.drivers` trees with positions.
"""

from __future__ import annotations

from pathlib import Path

from yaml.nodes import Node, ScalarNode, SequenceNode

from facerig.curves.names import ARKIT_BLENDSHAPES, canonical_input
from facerig.errors import did_you_mean
from facerig.io.yamltree import FLOAT, INT, STR, Mark, TreeReader, describe, mark_of
from facerig.rig.drivers import COMBINERS, OPS, SIDES, Chain, Combine, Const, Expr, Interval, Op, Ref
from facerig.rig.schema import STANDARD_RANGE

__all__ = ["SOURCES", "ExpressionReader"]

#: The keys that give an expression its value; every other key of its mapping is an operation.
SOURCES = ("input", "value", *COMBINERS)


class ExpressionReader(TreeReader):
    """Reads driver expressions; names resolve against the inputs and the named values.

    ``custom`` holds the rig's custom inputs and their ranges, ``named`` its driver and
    layer names, which an expression may refer to in any order.
    """

    def __init__(self, path: Path):
        super().__init__(path)
        self.custom: dict[str, Interval] = {}
        self.named: set[str] = set()

    def input_name(self, node: Node, what: str) -> str | None:
        """The canonical spelling of an input name, or None after an error."""
        name = self.string(node, what)
        if name is None:
            return None
        canonical = canonical_input(name, self.custom)
        if canonical is None:
            candidates = [*ARKIT_BLENDSHAPES, *self.custom, *self.named]
            self.error(
                node,
                f"unknown input {name!r} (expected an ARKit blendshape, a FACS action unit "
                f"such as AU4_L, or a name in custom_inputs){did_you_mean(name, candidates)}",
            )
        return canonical

    def reference(self, node: Node) -> Expr:
        name = node.value.strip() if isinstance(node, ScalarNode) else None
        if name in self.named:
            return Ref(name, mark_of(node))
        canonical = self.input_name(node, "an input")
        return Const(0.0, mark_of(node)) if canonical is None else Ref(canonical, mark_of(node))

    def expr(self, node: Node, what: str) -> Expr:
        """A driver expression; after an error, a zero constant so checking goes on."""
        zero = Const(0.0, mark_of(node))
        if isinstance(node, ScalarNode):
            if node.tag in (INT, FLOAT):
                value = self.number(node, what)
                return zero if value is None else Const(value, mark_of(node))
            if node.tag == STR:
                return self.reference(node)
            self.error(node, f"{what} must be a number, an input name or a mapping, "
                             f"not {describe(node)}")
            return zero
        if isinstance(node, SequenceNode):
            self.error(node, f"{what} is a list; combine terms with sum, max, min or product, "
                             f"e.g. {{max: [a, b]}}")
            return zero
        items = self.mapping(node, what, (*SOURCES, *OPS))
        if items is None:
            return zero
        sources = [key for key in items if key in SOURCES]
        if not sources:
            self.error(node, f"{what} has no source; give one of {', '.join(SOURCES)}")
            return zero
        for extra in sources[1:]:
            self.error(items[extra][0], f"{what} has two sources ({sources[0]!r} and "
                                        f"{extra!r}); nest one inside the other")
        source = self.source(sources[0], items[sources[0]][1], what)
        ops = []
        for key, (key_node, value_node) in items.items():
            if key in OPS:
                op = self.op(key, key_node, value_node)
                if op is not None:
                    ops.append(op)
        return Chain(source, tuple(ops), mark_of(node)) if ops else source

    def source(self, key: str, node: Node, what: str) -> Expr:
        if key == "input":
            if isinstance(node, ScalarNode) and node.tag == STR:
                return self.reference(node)
            self.error(node, f"input must be a name, not {describe(node)}")
            return Const(0.0, mark_of(node))
        if key == "value":
            value = self.number(node, "value")
            return Const(0.0 if value is None else value, mark_of(node))
        if not isinstance(node, SequenceNode) or not node.value:
            self.error(node, f"{key} takes a list of one or more terms, not {describe(node)}")
            return Const(0.0, mark_of(node))
        terms = tuple(self.expr(term, f"a {key} term") for term in node.value)
        return Combine(key, terms, mark_of(node))

    def op(self, key: str, key_node: Node, node: Node) -> Op | None:
        """One chain operation with normalised parameters, or None (error, or switched off)."""
        mark = mark_of(key_node)
        if key in ("gain", "offset"):
            value = self.number(node, key)
            return None if value is None else Op(key, (value,), mark)
        if key == "gamma":
            value = self.number(node, key)
            if value is not None and value <= 0:
                self.error(node, f"gamma must be above 0, not {value:g}")
                return None
            return None if value is None else Op(key, (value,), mark)
        if key in ("clamp", "ease"):
            flag = self.flag(node)
            if flag is not None:
                return Op(key, STANDARD_RANGE, mark) if flag else None
            ends = self.pair(node, key, ordered=key == "clamp", distinct=key == "ease")
            return None if ends is None else Op(key, ends, mark)
        if key == "remap":
            items = self.mapping(node, "remap", ("from", "to"), required=("from",))
            if not items or "from" not in items:
                return None
            source = self.pair(items["from"][1], "remap from", distinct=True)
            target = self.pair(items["to"][1], "remap to") if "to" in items else STANDARD_RANGE
            if source is None or target is None:
                return None
            return Op(key, (*source, *target), mark)
        if key == "side":
            if isinstance(node, ScalarNode) and node.value in SIDES:
                return Op(key, (node.value,), mark)
            self.error(node, f"side must be positive or negative, not {describe(node)}")
            return None
        return self.curve(node, mark)

    def curve(self, node: Node, mark: Mark) -> Op | None:
        if not isinstance(node, SequenceNode) or len(node.value) < 2:
            self.error(node, f"curve takes two or more [x, y] points, not {describe(node)}")
            return None
        points = [self.pair(point, "a curve point") for point in node.value]
        if any(p is None for p in points):
            return None
        xs = tuple(p[0] for p in points)
        for (x0, x1, point) in zip(xs, xs[1:], node.value[1:]):
            if x1 <= x0:
                self.error(point, f"curve x values must increase: {x1:g} follows {x0:g}")
                return None
        return Op("curve", (xs, tuple(p[1] for p in points)), mark)

