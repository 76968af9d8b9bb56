"""The rig's blend as one node program: every map decoded, the layers folded over the base
texel for texel as the engine folds them, colour in linear light.

The program's inputs are named for the nodes the script makes: ``rgb<i>`` and ``alpha<i>``
the colour and alpha of image ``i`` (normal maps, masks and roughness read as data,
albedo as sRGB, so Blender hands the program linear light), ``w<j>`` the weight of layer
``j``. Per layer it does what :func:`facerig.maps.blend.blend` does (docs/conventions.md,
"Weights", "The horizon rule"): the weight times the mask, the layer's slopes scaled by
it, the rig's method over the composite beneath, the result laid on the horizon where it
dips below, and the base kept where the weight is 0. The method and the colour modes are
their ``shader`` forms, translated (:mod:`facerig.blender.nodes`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from facerig.blender.nodes import Program, Value, translate
from facerig.maps.blend import METHODS
from facerig.maps.modes import MODES
from facerig.maps.normals import Z_FLOOR

__all__ = ["GroupLayer", "GroupPlan", "group_program"]

#: The colour channels the group outputs, each as its socket is named.
OUTPUTS = {"albedo": "Albedo", "roughness": "Roughness", "cavity": "Cavity"}


@dataclass(frozen=True)
class GroupLayer:
    """A layer as the group reads it: its name, normal map image, mask (image, channel
    index) and, per colour channel, its image and mode."""

    name: str
    normal: int
    mask: tuple[int, int] | None
    colour: dict[str, tuple[int, str]] = field(default_factory=dict)


@dataclass(frozen=True)
class GroupPlan:
    """The rig's method and convention, the base's images by channel, its layers in stack
    order."""

    method: str
    convention: str
    base: dict[str, int]
    layers: tuple[GroupLayer, ...]


def _decode(program: Program, rgb: Value, convention: str) -> Value:
    """A stored normal (0..1) as a unit OpenGL normal, as facerig.maps.normals.decode."""
    v = program.binary("SUBTRACT", program.binary("MULTIPLY", rgb, program.const(2.0, 2.0, 2.0)),
                       program.const(1.0, 1.0, 1.0))
    if convention == "dx":
        v = program.binary("MULTIPLY", v, program.const(1.0, -1.0, 1.0))
    return program.vector("NORMALIZE", v)


def _channel(program: Program, image: int, channel: int) -> Value:
    if channel == 3:
        return Value(f"alpha{image}", 1)
    return program.components(Value(f"rgb{image}", 3))[channel]


def _strength(program: Program, index: int, layer: GroupLayer) -> Value:
    """The layer's weight times its mask (clipped to 0..1, as masks are read)."""
    w = Value(f"w{index}", 1)
    if layer.mask is None:
        return w
    mask = _channel(program, *layer.mask)
    mask = program.math("MINIMUM", program.math("MAXIMUM", mask, program.const(0.0)),
                        program.const(1.0))
    return program.math("MULTIPLY", mask, w)


def _weighted(program: Program, a: Value, w: Value) -> Value:
    """``normalize(w a.x, w a.y, a.z)``: the layer's slopes scaled by ``w``."""
    x, y, z = program.components(a)
    return program.vector("NORMALIZE", program.join([program.math("MULTIPLY", x, w),
                                                     program.math("MULTIPLY", y, w), z]))


def _hemisphere(program: Program, n: Value) -> Value:
    """``n`` laid on the horizon where its z is below Z_FLOOR, as to_hemisphere does."""
    x, y, z = program.components(n)
    across = program.vector("LENGTH", program.join([x, y]), size=1)
    scale = program.math("DIVIDE", program.const((1.0 - Z_FLOOR**2) ** 0.5), across)
    lifted = program.join([program.math("MULTIPLY", x, scale),
                           program.math("MULTIPLY", y, scale), program.const(Z_FLOOR)])
    has_direction = program.math("GREATER_THAN", across, program.const(Z_FLOOR))
    lifted = program.mix(has_direction, program.const(0.0, 0.0, 1.0), lifted)
    return program.mix(program.math("LESS_THAN", z, program.const(Z_FLOOR)), n, lifted)


def _layer(body: str) -> Callable[[Program, Value, Value, Value], Value]:
    """One layer over ``b``: ``a`` weighted by ``w``, the method's ``body``, the horizon
    rule, and ``b`` itself where ``w`` is 0."""

    def build(program: Program, b: Value, a: Value, w: Value) -> Value:
        blended = translate(body, program, {"b": b, "a": _weighted(program, a, w)})
        nonzero = program.math("GREATER_THAN", program.math("ABSOLUTE", w), program.const(0.0))
        return program.mix(nonzero, b, _hemisphere(program, blended))
    return build


def _normal(program: Program, plan: GroupPlan, strengths: Sequence[Value]) -> Value:
    step = _layer(METHODS.lookup(plan.method).shader)
    decoded: dict[int, Value] = {}

    def normal_of(image: int) -> Value:
        if image not in decoded:
            decoded[image] = program.call(
                "decode", lambda inner, rgb: _decode(inner, rgb, plan.convention),
                Value(f"rgb{image}", 3))
        return decoded[image]

    n = normal_of(plan.base["normal"])
    for layer, w in zip(plan.layers, strengths):
        n = program.call(f"layer {plan.method}", step, n, normal_of(layer.normal), w)
    return program.binary("ADD", program.binary("MULTIPLY", n, program.const(0.5, 0.5, 0.5)),
                          program.const(0.5, 0.5, 0.5))


def _colour(program: Program, plan: GroupPlan, kind: str, strengths: Sequence[Value]) -> Value:
    c = Value(f"rgb{plan.base[kind]}", 3)
    if kind != "albedo":
        c = program.components(c)[0]
    for layer, w in zip(plan.layers, strengths):
        if kind not in layer.colour:
            continue
        image, mode = layer.colour[kind]
        value = Value(f"rgb{image}", 3)
        value = value if kind == "albedo" else program.components(value)[0]
        body = MODES.lookup(mode).shader.format(l="l")
        c = program.call(f"{mode} {kind}", lambda inner, c, w, l, body=body: translate(
            body, inner, {"c": c, "w": w, "l": l}), c, w, value)
    return c


def group_program(plan: GroupPlan) -> dict:
    """The node program of ``plan``'s group: its nodes, an output per socket (``Normal``
    encoded 0..1 for a Normal Map node, then each colour channel the base has) and the
    groups it calls (the decode, the layer step of the rig's method, each colour mode), as
    JSON-ready lists."""
    program = Program()
    strengths = [_strength(program, j, layer) for j, layer in enumerate(plan.layers)]
    outputs = {"Normal": _normal(program, plan, strengths).ref}
    for kind, socket in OUTPUTS.items():
        if kind in plan.base:
            outputs[socket] = _colour(program, plan, kind, strengths).ref
    return {"nodes": program.nodes, "outputs": outputs, "groups": program.groups}
