"""The shader forms of the blend methods and colour modes as Blender node programs.

A *program* is a list of nodes, each ``[kind, operation, [argument, ...]]``, that the
script inside Blender builds one for one: ``vector`` a ShaderNodeVectorMath, ``math`` a
ShaderNodeMath, ``split`` a ShaderNodeSeparateXYZ, ``join`` a ShaderNodeCombineXYZ, ``mix``
a ShaderNodeMix of two vectors by a float factor (a vector ``SCALE`` takes its vector
and its scale), ``group`` a ShaderNodeGroup calling one of the program's groups (its
operation the group's name). An argument is a number, a constant vector ``{"v": [x, y, z]}``, a named input (a string) or ``[node, output]``, an earlier
node's output (a vector math node's first output is its vector, or its value for
``DOT_PRODUCT`` and ``LENGTH``; a split's are X, Y, Z).

:func:`translate` reads a method's or a mode's ``shader`` form, the GLSL subset the game
snippets are written in (:mod:`facerig.gamekit.shader`): declarations ``vec3 x = ...;``,
``return ...;``, ``+ - * /``, swizzles, numbers, and the built-ins in :data:`CALLS`. A
``vec2`` is a vector whose z is 0. A body outside the subset raises :class:`Inexpressible`,
and the method is said to have no node graph.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

__all__ = ["Inexpressible", "Program", "Value", "translate", "CALLS"]

Arg = float | str | dict | list


class Inexpressible(ValueError):
    """A shader form outside the subset a node graph is built from; says what is outside."""


@dataclass(frozen=True)
class Value:
    """A value in a program: how nodes refer to it and its size (1 float, 2 or 3 a vector)."""

    ref: Arg
    size: int


@dataclass
class Program:
    """Nodes in the order built, each a value of the ones before it or of named inputs;
    ``groups`` the node groups its ``group`` nodes call, by name, each defined before any
    group that calls it (a program of its own, its inputs named ``in0``, ``in1``, ...,
    its one output ``out``)."""

    nodes: list[list] = field(default_factory=list)
    groups: dict[str, dict] = field(default_factory=dict)
    _splits: dict[str, Value] = field(default_factory=dict)

    def node(self, kind: str, operation: str, *args: Value, size: int) -> Value:
        self.nodes.append([kind, operation, [a.ref for a in args]])
        return Value([len(self.nodes) - 1, 0], size)

    def call(self, name: str, build: Callable[..., Value], *args: Value) -> Value:
        """``build(program, *inputs)`` as the node group ``name`` (made at its first call),
        called on ``args``: a node tree stays small however many layers call it."""
        if name not in self.groups:
            inner = Program(groups=self.groups)
            out = build(inner, *(Value(f"in{i}", a.size) for i, a in enumerate(args)))
            self.groups[name] = {"inputs": [a.size for a in args], "nodes": inner.nodes,
                                 "outputs": {"out": out.ref}, "size": out.size}
        return self.node("group", name, *args, size=self.groups[name]["size"])

    def output(self, value: Value, index: int) -> Value:
        return Value([value.ref[0], index], 1)

    # -- the building blocks every translation and the fold use -------------------------

    @staticmethod
    def const(*components: float) -> Value:
        if len(components) == 1:
            return Value(float(components[0]), 1)
        return Value({"v": [float(c) for c in (*components, 0.0)[:3]]}, len(components))

    def components(self, v: Value) -> list[Value]:
        """The floats of a vector: a constant's numbers, else one split node's outputs."""
        if v.size == 1:
            return [v]
        if isinstance(v.ref, dict):
            return [self.const(c) for c in v.ref["v"][: v.size]]
        key = repr(v.ref)
        if key not in self._splits:
            self._splits[key] = self.node("split", "", v, size=3)
        split = self._splits[key]
        return [self.output(split, i) for i in range(v.size)]

    def join(self, parts: Sequence[Value]) -> Value:
        """A vector of floats (two: a vec2, z 0); constants make a constant."""
        if all(isinstance(p.ref, float) for p in parts):
            return self.const(*(p.ref for p in parts))
        padded = [*parts, *[self.const(0.0)] * (3 - len(parts))]
        return self.node("join", "", *padded, size=len(parts))

    def broadcast(self, f: Value, size: int) -> Value:
        """A float as a vector of ``size`` equal components (a vec2's z stays 0)."""
        return self.join([f] * size)

    def binary(self, operation: str, p: Value, q: Value) -> Value:
        """``p op q`` for ADD, SUBTRACT, MULTIPLY, DIVIDE, MAXIMUM, MINIMUM: float with
        float a math node, else a vector math node with a float broadcast."""
        if p.size == 1 and q.size == 1:
            return self.node("math", operation, p, q, size=1)
        size = max(p.size, q.size)
        if operation == "MULTIPLY" and 1 in (p.size, q.size) and not isinstance(
                (p if p.size == 1 else q).ref, float):
            vector, scale = (p, q) if q.size == 1 else (q, p)
            return self.node("vector", "SCALE", vector, scale, size=size)
        p = self.broadcast(p, size) if p.size == 1 else p
        q = self.broadcast(q, size) if q.size == 1 else q
        return self.node("vector", operation, p, q, size=size)

    def math(self, operation: str, *args: Value) -> Value:
        return self.node("math", operation, *args, size=1)

    def vector(self, operation: str, *args: Value, size: int = 3) -> Value:
        return self.node("vector", operation, *args, size=size)

    def each(self, v: Value, function: Callable[[Value], Value]) -> Value:
        """``function`` of each float of ``v`` (a float: of itself)."""
        if v.size == 1:
            return function(v)
        return self.join([function(c) for c in self.components(v)])

    def mix(self, factor: Value, p: Value, q: Value) -> Value:
        """``p`` where ``factor`` is 0, ``q`` where it is 1."""
        return self.node("mix", "", factor, p, q, size=max(p.size, q.size))


def _float_only(name: str, function: Callable[..., Value]) -> Callable[..., Value]:
    def call(program: Program, *args: Value) -> Value:
        if any(a.size != 1 for a in args):
            raise Inexpressible(f"{name}() of a vector")
        return function(program, *args)
    return call


def _vector_only(name: str, operation: str, size: Callable[..., int]) -> Callable[..., Value]:
    def call(program: Program, *args: Value) -> Value:
        if any(a.size == 1 for a in args):
            raise Inexpressible(f"{name}() of a float")
        return program.vector(operation, *args, size=size(*args))
    return call


def _step(program: Program, edge: Value, x: Value) -> Value:
    """GLSL's step, ``x >= edge ? 1 : 0``, one float at a time: 1 - (x < edge)."""
    edges = program.components(edge) if edge.size > 1 else [edge] * x.size
    parts = [program.math("SUBTRACT", program.const(1.0), program.math("LESS_THAN", c, e))
             for c, e in zip(program.components(x), edges)]
    return parts[0] if x.size == 1 else program.join(parts)


def _clamp(program: Program, x: Value, lo: Value, hi: Value) -> Value:
    return program.binary("MINIMUM", program.binary("MAXIMUM", x, lo), hi)


def _floor(program: Program, x: Value) -> Value:
    if x.size == 1:
        return program.math("FLOOR", x)
    return program.vector("FLOOR", x, size=x.size)


def _constructor(size: int) -> Callable[..., Value]:
    def call(program: Program, *args: Value) -> Value:
        parts = [c for a in args for c in program.components(a)]
        if len(parts) == 1:
            parts *= size
        if len(parts) != size:
            raise Inexpressible(f"vec{size}() of {len(parts)} components")
        return program.join(parts)
    return call


#: The GLSL built-ins a body may call, each as the nodes it becomes.
CALLS: dict[str, Callable[..., Value]] = {
    "normalize": _vector_only("normalize", "NORMALIZE", lambda v: v.size),
    "cross": _vector_only("cross", "CROSS_PRODUCT", lambda p, q: 3),
    "dot": _vector_only("dot", "DOT_PRODUCT", lambda p, q: 1),
    "length": _vector_only("length", "LENGTH", lambda v: 1),
    "sqrt": _float_only("sqrt", lambda program, x: program.math("SQRT", x)),
    "max": lambda program, p, q: program.binary("MAXIMUM", p, q),
    "min": lambda program, p, q: program.binary("MINIMUM", p, q),
    "clamp": _clamp,
    "floor": _floor,
    "step": _step,
    "vec2": _constructor(2),
    "vec3": _constructor(3),
}

_TYPES = {"float": 1, "vec2": 2, "vec3": 3}
_TOKEN = re.compile(r"\s*(?:(\d+\.\d*|\.\d+|\d+)|([A-Za-z_]\w*)|(.))")
_BINARY = {"+": "ADD", "-": "SUBTRACT", "*": "MULTIPLY", "/": "DIVIDE"}
_AXES = "xyz"


class _Parser:
    """Recursive descent over the tokens of one body, building nodes as it reads."""

    def __init__(self, text: str, program: Program, names: dict[str, Value]):
        self.tokens = [m.group(m.lastindex) for m in _TOKEN.finditer(text.strip())]
        self.kinds = [m.lastindex for m in _TOKEN.finditer(text.strip())]
        self.at = 0
        self.program = program
        self.names = dict(names)

    def peek(self) -> str | None:
        return self.tokens[self.at] if self.at < len(self.tokens) else None

    def take(self, expected: str | None = None) -> str:
        token = self.peek()
        if token is None or (expected is not None and token != expected):
            raise Inexpressible(f"expected {expected or 'more'} but found {token!r}")
        self.at += 1
        return token

    def body(self) -> Value:
        while self.peek() in _TYPES:
            size = _TYPES[self.take()]
            name = self.take()
            self.take("=")
            value = self.expression()
            self.take(";")
            if value.size != size:
                raise Inexpressible(f"{name} is declared of size {size} but is {value.size}")
            self.names[name] = value
        self.take("return")
        value = self.expression()
        self.take(";")
        if self.peek() is not None:
            raise Inexpressible(f"{self.peek()!r} after the return")
        return value

    def expression(self) -> Value:
        value = self.term()
        while self.peek() in ("+", "-"):
            value = self.program.binary(_BINARY[self.take()], value, self.term())
        return value

    def term(self) -> Value:
        value = self.unary()
        while self.peek() in ("*", "/"):
            value = self.program.binary(_BINARY[self.take()], value, self.unary())
        return value

    def unary(self) -> Value:
        if self.peek() == "-":
            self.take()
            value = self.unary()
            if isinstance(value.ref, float):
                return self.program.const(-value.ref)
            return self.program.binary("MULTIPLY", self.program.const(-1.0), value)
        value = self.primary()
        while self.peek() == ".":
            self.take()
            value = self.swizzle(value, self.take())
        return value

    def swizzle(self, value: Value, axes: str) -> Value:
        if value.size == 1 or any(a not in _AXES[: value.size] for a in axes) or len(axes) > 3:
            raise Inexpressible(f"swizzle .{axes} of a value of size {value.size}")
        parts = self.program.components(value)
        picked = [parts[_AXES.index(a)] for a in axes]
        return picked[0] if len(picked) == 1 else self.program.join(picked)

    def primary(self) -> Value:
        kind = self.kinds[self.at] if self.at < len(self.kinds) else None
        token = self.take()
        if kind == 1:
            return self.program.const(float(token))
        if token == "(":
            value = self.expression()
            self.take(")")
            return value
        if kind != 2:
            raise Inexpressible(f"unexpected {token!r}")
        if self.peek() == "(":
            if token not in CALLS:
                raise Inexpressible(f"{token}() has no node")
            self.take("(")
            args = [self.expression()]
            while self.peek() == ",":
                self.take()
                args.append(self.expression())
            self.take(")")
            return CALLS[token](self.program, *args)
        if token not in self.names:
            raise Inexpressible(f"unknown name {token!r}")
        return self.names[token]


def translate(body: str, program: Program, names: Mapping[str, Value]) -> Value:
    """The nodes of a shader body (statements ending in ``return``, or one expression)
    added to ``program``, ``names`` its inputs; the value it returns. Raises
    :class:`Inexpressible` for a body outside the subset."""
    text = body if "return" in body else f"return {body};"
    return _Parser(text, program, dict(names)).body()
