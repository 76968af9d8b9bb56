"""Run-time wrinkle shaders (GLSL, HLSL, Godot ``.gdshader``) generated from a rig.

The snippet does per texel what the offline engine does per map: the base normal, then
each layer in stack order over the composite beneath it, with the rig's method, the
layer scaled by its weight (a uniform) times its mask (a channel of a packed texture),
weight 0 changing nothing and composites laid on the horizon where they dip below it
(docs/conventions.md, "Normal maps"). Each layer reads its group's layer map, which
holds the layer's normal and
colour wherever its mask is above 0. Colour follows each layer's mode in linear light.

The method bodies and mode expressions are the ``shader`` forms of
:data:`facerig.maps.blend.METHODS` and :data:`facerig.maps.modes.MODES`, written once in the
subset of GLSL that HLSL shares once ``vec`` is spelt ``float``; Godot's shading language
is GLSL's. A method without a shader form is refused, naming those with one.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from facerig.errors import InputError
from facerig.maps.blend import METHODS
from facerig.maps.channels import CHANNEL_NAMES
from facerig.maps.modes import MODES
from facerig.maps.normals import Z_FLOOR

__all__ = ["SUFFIXES", "ShaderLayer", "ShaderPlan", "shader_source", "identifier"]

SUFFIXES = {"glsl": ".glsl", "hlsl": ".hlsl", "gdshader": ".gdshader"}


@dataclass(frozen=True)
class ShaderLayer:
    """One layer as the shader sees it: its weight uniform, group, mask and colour mode."""

    name: str
    group: str
    mask: tuple[str, int] | None  # packed texture, channel index
    albedo_mode: str | None  # None: the layer has no colour map


@dataclass(frozen=True)
class ShaderPlan:
    """What a snippet is generated from: the rig's method and convention, its layers in
    stack order, the groups, mask textures, and whether normals are stored in two channels."""

    rig: str
    method: str
    convention: str
    layers: tuple[ShaderLayer, ...]
    groups: tuple[str, ...]
    textures: tuple[str, ...]
    two_channel: bool
    albedo: bool


def identifier(name: str) -> str:
    """``name`` as a shader identifier: other characters become ``_``."""
    text = re.sub(r"\W", "_", name)
    return text if re.match(r"[A-Za-z_]", text) else f"_{text}"


def _functions(plan: ShaderPlan, method: str) -> str:
    """The shared functions, ``method`` the body of the rig's method."""
    flip = "    n.y = -n.y;\n" if plan.convention == "dx" else ""
    z = ("    n.z = sqrt(max(0.0, 1.0 - dot(n.xy, n.xy)));\n" if plan.two_channel
         else "    n.z = t.z * 2.0 - 1.0;\n")
    across = (1.0 - Z_FLOOR**2) ** 0.5
    return f"""\
// Stored normal (0..1, {plan.convention.upper()} green) -> unit OpenGL tangent-space normal.
vec3 facerig_decode(vec4 t) {{
    vec3 n;
    n.xy = t.xy * 2.0 - 1.0;
{z}{flip}    return normalize(n);
}}

// The preset's convention again, for the engine's normal input.
vec3 facerig_output(vec3 n) {{
{flip}    return n;
}}

// The rig's method: {plan.method}.
vec3 facerig_method(vec3 b, vec3 a) {{
    {method}
}}

// A layer over b at weight w: its slopes scaled by w, the composite kept facing out.
vec3 facerig_layer(vec3 b, vec3 a, float w) {{
    if (w == 0.0) return b;
    vec3 n = facerig_method(b, normalize(vec3(w * a.xy, a.z)));
    if (n.z >= {Z_FLOOR:.6g}) return n;
    float across = length(n.xy);
    if (across <= {Z_FLOOR:.6g}) return vec3(0.0, 0.0, 1.0);
    return vec3(n.xy * ({across:.9g} / across), {Z_FLOOR:.6g});
}}
"""


def _mask_terms(layer: ShaderLayer) -> str:
    weight = f"facerig_w_{identifier(layer.name)}"
    if layer.mask is None:
        return weight
    texture, channel = layer.mask
    return f"{weight} * m_{identifier(texture)}.{CHANNEL_NAMES[channel].lower()}"


def _body(plan: ShaderPlan, sample) -> str:
    """The two entry points; ``sample(texture)`` spells a texture read at ``uv``."""
    lines = ["// The wrinkled normal at uv, in the preset's convention (unit, tangent space).",
             "vec3 facerig_wrinkle_normal(vec2 uv) {",
             f"    vec3 n = facerig_decode({sample('facerig_base_normal')});"]
    for texture in plan.textures:
        lines.append(f"    vec4 m_{identifier(texture)} = {sample('facerig_masks_' + identifier(texture))};")
    for group in plan.groups:
        lines.append(f"    vec3 g_{identifier(group)} = "
                     f"facerig_decode({sample('facerig_' + identifier(group) + '_layer')});")
    for layer in plan.layers:
        lines.append(f"    n = facerig_layer(n, g_{identifier(layer.group)}, "
                     f"{_mask_terms(layer)});")
    lines += ["    return facerig_output(n);", "}"]
    if plan.albedo:
        lines += ["", "// The wrinkled albedo at uv in linear light (sample colour maps as sRGB).",
                  "vec3 facerig_wrinkle_albedo(vec2 uv) {",
                  f"    vec3 c = {sample('facerig_base_albedo')}.xyz;"]
        for texture in plan.textures:
            lines.append(f"    vec4 m_{identifier(texture)} = "
                         f"{sample('facerig_masks_' + identifier(texture))};")
        coloured = sorted({layer.group for layer in plan.layers if layer.albedo_mode})
        for group in coloured:
            lines.append(f"    vec3 c_{identifier(group)} = "
                         f"{sample('facerig_' + identifier(group) + '_albedo')}.xyz;")
        for layer in plan.layers:
            if layer.albedo_mode is None:
                continue
            body = MODES[layer.albedo_mode].shader.format(l=f"c_{identifier(layer.group)}")
            lines.append(f"    {{ float w = {_mask_terms(layer)}; c = {body}; }}")
        lines += ["    return c;", "}"]
    return "\n".join(lines) + "\n"


def _uniform_names(plan: ShaderPlan) -> tuple[list[str], list[str]]:
    textures = ["facerig_base_normal"]
    textures += [f"facerig_masks_{identifier(t)}" for t in plan.textures]
    textures += [f"facerig_{identifier(g)}_layer" for g in plan.groups]
    if plan.albedo:
        textures.append("facerig_base_albedo")
        textures += sorted({f"facerig_{identifier(layer.group)}_albedo"
                            for layer in plan.layers if layer.albedo_mode})
    weights = [f"facerig_w_{identifier(layer.name)}" for layer in plan.layers]
    return textures, weights


def _banner(plan: ShaderPlan, language: str) -> str:
    return (f"// facerig prepare: run-time wrinkles of rig {plan.rig!r} ({language}).\n"
            f"// Method {plan.method}; normals stored {plan.convention.upper()} green, "
            f"{'2' if plan.two_channel else '3'} channels; {len(plan.layers)} layers in stack "
            f"order.\n// Normal and mask textures are data (not sRGB); weights are the "
            f"layers' curves.\n")


def _hlsl(text: str) -> str:
    text = re.sub(r"\bvec([234])\b", r"float\1", text)
    return text


def shader_source(language: str, plan: ShaderPlan) -> str:
    """The snippet for ``language`` (glsl, hlsl, gdshader)."""
    if language not in SUFFIXES:
        raise InputError(f"unknown shader language {language!r}; languages: {', '.join(SUFFIXES)}")
    method = METHODS.lookup(plan.method)
    if method.shader is None:
        raise InputError(f"blend method {method.name!r} has no shader form; methods with one: "
                         f"{', '.join(METHODS.having('shader'))}")
    textures, weights = _uniform_names(plan)
    functions = _functions(plan, method.shader)
    if language == "glsl":
        uniforms = [f"uniform sampler2D {t};" for t in textures]
        uniforms += [f"uniform float {w};" for w in weights]
        body = _body(plan, lambda t: f"texture({t}, uv)")
        return _banner(plan, language) + "\n".join(uniforms) + "\n\n" + functions + "\n" + body
    if language == "hlsl":
        uniforms = [f"Texture2D {t};" for t in textures] + ["SamplerState facerig_sampler;"]
        # said uniform: a bare global is one too, which compilers warn is easily misread
        uniforms += [f"uniform float {w};" for w in weights]
        body = _body(plan, lambda t: f"{t}.Sample(facerig_sampler, uv)")
        return _banner(plan, language) + _hlsl("\n".join(uniforms) + "\n\n" + functions
                                               + "\n" + body)
    uniforms = ["shader_type spatial;", ""]
    for t in textures:
        hint = "source_color" if t.endswith("albedo") else "hint_default_black"
        uniforms.append(f"uniform sampler2D {t} : {hint};")
    uniforms += [f"uniform float {w} : hint_range(0.0, 1.0) = 0.0;" for w in weights]
    body = _body(plan, lambda t: f"texture({t}, uv)")
    fragment = ["", "void fragment() {",
                "    NORMAL_MAP = facerig_wrinkle_normal(UV) * 0.5 + 0.5;"]
    if plan.albedo:
        fragment.append("    ALBEDO = facerig_wrinkle_albedo(UV);")
    fragment.append("}")
    return (_banner(plan, language) + "\n".join(uniforms) + "\n\n" + functions + "\n" + body
            + "\n".join(fragment) + "\n")
