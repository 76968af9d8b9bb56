"""A rig's driver expressions as Blender drivers: one per named value, each a *simple
expression* that Blender evaluates without running Python (so a .blend needs no script
auto-run).

Every named driver and every layer weight of the rig (:attr:`facerig.rig.schema.Rig.graph`)
becomes a driven custom property of the head, in the rig's evaluation order; a
driver's variables read the shape keys standing for the inputs and the properties of the
values it names. Blender's simple expressions take numbers, variables, ``+ - * /``,
comparisons, ``min``, ``max``, ``clamp``, ``smoothstep`` and ``pow``, and at most 255
characters (see :data:`SCALE` for the rest): a chain operation that reads its operand twice (``curve``, ``gamma`` of a
value that can be negative) reads it as a value of its own, and a layer weight is
clipped to the layer's range as the rig clips it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from facerig.errors import InputError
from facerig.rig.drivers import Chain, Combine, Const, Expr, Interval, Ref, bounds
from facerig.rig.schema import Rig

__all__ = ["Driver", "MAX_EXPRESSION", "SCALE", "rig_drivers"]

#: The longest expression a Blender driver holds.
MAX_EXPRESSION = 255
#: Each expression is written ``SCALE * (...)`` and its F-curve's generator multiplies by
#: ``1 / SCALE`` (exact, a power of two): Blender 5.0 sets a scripted driver's result
#: below 1e-4 in magnitude to 0 (measured), which would switch a faint layer off.
SCALE = 8192


@dataclass(frozen=True)
class Driver:
    """One driven property: the value it holds, its expression, and each variable's source
    (``{"input": name}`` a shape key's value, ``{"value": name}`` another driven value)."""

    name: str
    expression: str
    variables: dict[str, dict[str, str]]


def _number(value: float) -> str:
    return repr(float(value))


@dataclass
class _Writer:
    """Spells one expression, making variables as it meets names and values of their own
    for operands read twice."""

    rig: Rig
    name: str
    ranges: dict[str, Interval]
    extra: list[Driver]
    variables: dict[str, dict[str, str]] = field(default_factory=dict)

    def variable(self, source: dict[str, str]) -> str:
        for var, known in self.variables.items():
            if known == source:
                return var
        var = f"v{len(self.variables)}"
        self.variables[var] = source
        return var

    def reference(self, name: str) -> str:
        kind = "value" if name in self.rig.graph else "input"
        return self.variable({kind: name})

    def once(self, expr: Expr) -> str:
        """``expr`` as a name or number, a value of its own where it is neither."""
        if isinstance(expr, Ref):
            return self.reference(expr.name)
        if isinstance(expr, Const):
            return _number(expr.value)
        name = f"{self.name}~{len(self.extra)}"
        self.extra.append(_driver(self.rig, name, expr, self.ranges, self.extra))
        self.ranges[name] = bounds(expr, self.ranges)
        return self.variable({"value": name})

    def text(self, expr: Expr) -> str:
        if isinstance(expr, (Const, Ref)):
            return self.once(expr)
        if isinstance(expr, Combine):
            terms = [self.text(t) for t in expr.terms]
            if len(terms) == 1:
                return terms[0]
            if expr.kind in ("max", "min"):
                return f"{expr.kind}({', '.join(terms)})"
            return "(" + (" + " if expr.kind == "sum" else " * ").join(terms) + ")"
        twice = [i for i, op in enumerate(expr.ops) if self.reads_twice(op.name, Chain(
            expr.source, expr.ops[:i]))]
        start = twice[-1] if twice else 0
        x = self.once(Chain(expr.source, expr.ops[:start])) if twice else self.text(expr.source)
        for i, op in enumerate(expr.ops[start:], start):
            x = self.op(op.name, op.params, x, signed=bool(twice) and i == start)
        return x

    def reads_twice(self, name: str, operand: Chain) -> bool:
        """Whether the op ``name`` spells its operand twice: a curve, and the gamma of a
        value that may be negative (its sign is taken apart)."""
        return name == "curve" or (name == "gamma" and bounds(operand, self.ranges)[0] < 0)

    def op(self, name: str, params: tuple, x: str, *, signed: bool = False) -> str:
        """The op ``name`` of ``x``, a name or number where the op reads it twice
        (``signed``: a gamma of a value that may be negative)."""
        if name == "gain":
            return f"({x} * {_number(params[0])})"
        if name == "offset":
            return f"({x} + {_number(params[0])})"
        if name == "clamp":
            return f"clamp({x}, {_number(params[0])}, {_number(params[1])})"
        if name == "remap":
            a, b, c, d = params
            t = f"clamp(({x} - {_number(a)}) / {_number(b - a)}, 0.0, 1.0)"
            return t if (c, d) == (0.0, 1.0) else f"({_number(c)} + {t} * {_number(d - c)})"
        if name == "ease":
            e0, e1 = params
            if e0 < e1:
                return f"smoothstep({_number(e0)}, {_number(e1)}, {x})"
            return f"(1.0 - smoothstep({_number(e1)}, {_number(e0)}, {x}))"
        if name == "side":
            return f"max({x if params[0] == 'positive' else f'-({x})'}, 0.0)"
        if name == "gamma" and signed:
            return f"(pow(abs({x}), {_number(params[0])}) * (({x} > 0) - ({x} < 0)))"
        if name == "gamma":
            return f"pow({x}, {_number(params[0])})"
        # curve: piecewise linear, constant beyond its ends, as numpy's interp
        xs, ys = params
        v = x
        terms = [_number(ys[0])]
        for x0, x1, y0, y1 in zip(xs, xs[1:], ys, ys[1:]):
            terms.append(f"(clamp({v}, {_number(x0)}, {_number(x1)}) - {_number(x0)})"
                         f" * {_number((y1 - y0) / (x1 - x0))}")
        return "(" + " + ".join(terms) + ")"


def _driver(rig: Rig, name: str, expr: Expr, ranges: dict[str, Interval],
            extra: list[Driver]) -> Driver:
    writer = _Writer(rig, name, ranges, extra)
    text = writer.text(expr)
    layer = next((layer for layer in rig.layers if layer.name == name), None)
    if layer is not None:
        text = f"clamp({text}, {_number(layer.range[0])}, {_number(layer.range[1])})"
    text = f"{SCALE} * ({text})"
    if len(text) > MAX_EXPRESSION:
        raise InputError(f"{rig.path}: the driver of {name!r} is {len(text)} characters as a "
                         f"Blender expression, past Blender's {MAX_EXPRESSION}; give part of "
                         f"it a name of its own under drivers:")
    return Driver(name, text, writer.variables)


def rig_drivers(rig: Rig) -> list[Driver]:
    """A driver per named value of ``rig``, each after the values it reads."""
    ranges: dict[str, Interval] = {name: rig.input_range(name) for name in rig.inputs}
    limits = {layer.name: layer.range for layer in rig.layers}
    drivers: list[Driver] = []
    graph = rig.graph
    for name in rig.order:
        extra: list[Driver] = []
        driver = _driver(rig, name, graph[name], ranges, extra)
        drivers += [*extra, driver]
        lo, hi = bounds(graph[name], ranges)
        if name in limits:
            lo, hi = max(lo, limits[name][0]), min(hi, limits[name][1])
        ranges[name] = (lo, hi)
    return drivers
