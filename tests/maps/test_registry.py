"""The one list of blend methods and of colour modes: every form of every record held to
its numpy function (the fused kernels through the engine, the shader text evaluated as
the GLSL it is and found in the generated snippets), and a form without a check here fails
the walk. The registry itself: spellings, aliases, errors that list every name."""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import pytest

from facerig.engine import LayerStack, composite
from facerig.engine.composite import active_layers, fused_normals, reference_normals
from facerig.engine.regions import TILE
from facerig.errors import InputError
from facerig.gamekit.shader import ShaderLayer, ShaderPlan, shader_source
from facerig.maps.blend import METHODS, BlendMethod, blend_stack
from facerig.maps.modes import MODES, ColourMode, mode_stack
from facerig.maps.registry import Registry, forms

from support.engine import boxed_mask, colour_stack, tilted

SHAPE = (2 * TILE + 5, TILE + 3)


class Vec(np.ndarray):
    """float32 vectors along the last axis with GLSL's swizzles, a component keeping its
    axis (length 1) so that it broadcasts against vectors as a GLSL scalar does."""

    x = property(lambda v: v[..., 0:1])
    y = property(lambda v: v[..., 1:2])
    z = property(lambda v: v[..., 2:3])
    xy = property(lambda v: v[..., 0:2])


def _vec(*parts: object) -> Vec:
    arrays = [np.asarray(p, dtype=np.float32) for p in parts]
    lead = np.broadcast_shapes(*(a.shape[:-1] for a in arrays if a.ndim))
    return np.concatenate([np.full((*lead, 1), a) if a.ndim == 0
                           else np.broadcast_to(a, (*lead, a.shape[-1])) for a in arrays],
                          axis=-1).view(Vec)


#: The GLSL built-ins the shader forms call, in numpy.
GLSL = {
    "vec2": _vec, "vec3": _vec,
    "normalize": lambda v: v / np.sqrt(np.sum(v * v, axis=-1, keepdims=True)),
    "dot": lambda p, q: np.sum(p * q, axis=-1, keepdims=True),
    "cross": lambda p, q: np.cross(p, q).view(Vec),
    "step": lambda edge, v: (v >= edge).astype(np.float32).view(Vec),
    "floor": np.floor, "clamp": np.clip,
}


def run_glsl_body(body: str, **values: np.ndarray) -> np.ndarray:
    """A GLSL function body (declarations, then ``return``) run on numpy ``values``."""
    code = re.sub(r"\bvec[234] (\w+) =", r"\1 =", body).replace("return ", "result = ")
    scope = {**GLSL, **{k: np.asarray(v, np.float32).view(Vec) for k, v in values.items()}}
    exec("\n".join(s.strip() for s in code.split(";") if s.strip()), scope)
    return np.asarray(scope["result"])


def _pair(seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return tilted(rng, SHAPE, 0.9), tilted(rng, SHAPE, 0.9)


def _plan(method: str, albedo_mode: str | None = None) -> ShaderPlan:
    return ShaderPlan("face", method, "gl", (ShaderLayer("brow", "g", None, albedo_mode),),
                      ("g",), (), False, albedo_mode is not None)


# The checks of each form of a blend method, by the field's name.

def _method_function(method: BlendMethod) -> None:
    b, a = _pair(1)
    out = method.function(b, a)
    assert out.dtype == np.float32 and out.shape == b.shape
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-5)
    assert method.source and "\n" not in method.source


def _method_kernel(method: BlendMethod) -> None:
    rng = np.random.default_rng(2)
    base, layers = tilted(rng, SHAPE, 1.2), [tilted(rng, SHAPE, 1.5) for _ in range(3)]
    masks = [boxed_mask(rng, SHAPE, 255), None, boxed_mask(rng, SHAPE, 65535)]
    weights = [0.8, -0.6, 1.0]
    stack = LayerStack.from_maps(base, layers, method=method.name, masks=masks)
    frame = dict(zip(("1", "2", "3"), weights))
    expected = blend_stack(base, layers, method.name, weights=weights, masks=masks)
    if method.kernel is None:  # the engine runs the reference
        np.testing.assert_array_equal(composite(stack, frame)["normal"],
                                      reference_normals(stack, active_layers(stack, frame)))
    else:
        got = fused_normals(stack, active_layers(stack, frame))
        np.testing.assert_allclose(got, expected, atol=1e-5, rtol=0)
    np.testing.assert_allclose(composite(stack, frame)["normal"], expected, atol=1e-5, rtol=0)


def _method_shader(method: BlendMethod) -> None:
    if method.shader is None:
        with pytest.raises(InputError, match="no shader form; methods with one: "
                                             + ", ".join(METHODS.having("shader"))):
            shader_source("glsl", _plan(method.name))
        return
    b, a = _pair(3)
    got = run_glsl_body(method.shader, b=b, a=a)
    np.testing.assert_allclose(got, method.function(b, a), atol=1e-6, rtol=0)
    glsl = shader_source("glsl", _plan(method.name))
    assert f"vec3 facerig_method(vec3 b, vec3 a) {{\n    {method.shader}\n}}" in glsl
    hlsl = shader_source("hlsl", _plan(method.name))
    assert re.sub(r"\bvec([23])\b", r"float\1", method.shader) in hlsl and "vec3" not in hlsl


METHOD_CHECKS: dict[str, Callable[[BlendMethod], None]] = {
    "function": _method_function, "kernel": _method_kernel, "shader": _method_shader}


# The checks of each form of a colour mode, by the field's name.

def _colour(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return (rng.uniform(0, 1, (*SHAPE, 3)).astype(np.float32),
            rng.uniform(0, 1.5, (*SHAPE, 3)).astype(np.float32),
            rng.uniform(-0.5, 1.5, (*SHAPE, 1)).astype(np.float32))


def _mode_function(mode: ColourMode) -> None:
    base, layer, w = _colour(4)
    np.testing.assert_array_equal(mode.function(base, layer, np.float32(0)), base)
    assert mode.function(base, layer, w).shape == base.shape


def _mode_kernel(mode: ColourMode) -> None:
    base, layer, _ = _colour(5)
    rng = np.random.default_rng(6)
    masks = [boxed_mask(rng, SHAPE, 255), None]
    stack = colour_stack(base, "albedo", [layer, 1.2 - layer], [mode.name] * 2, masks)
    got = composite(stack, {"1": 0.7, "2": -0.4}, channels=["albedo"])["albedo"]
    expected = mode_stack(base, [layer, 1.2 - layer], [mode.name] * 2, weights=[0.7, -0.4],
                          masks=masks)
    np.testing.assert_allclose(got, expected, atol=1e-6, rtol=0)


def _mode_shader(mode: ColourMode) -> None:
    base, layer, w = _colour(7)
    got = run_glsl_body(f"return {mode.shader.format(l='l')};", c=base, l=layer, w=w)
    np.testing.assert_allclose(got, mode.function(base, layer, w), atol=1e-6, rtol=0)
    albedo = shader_source("glsl", _plan("compound", mode.name))
    assert f"c = {mode.shader.format(l='c_g')};" in albedo


MODE_CHECKS: dict[str, Callable[[ColourMode], None]] = {
    "function": _mode_function, "kernel": _mode_kernel, "shader": _mode_shader}


def test_every_form_has_a_check():
    assert forms(BlendMethod) == tuple(METHOD_CHECKS)
    assert forms(ColourMode) == tuple(MODE_CHECKS)


@pytest.mark.parametrize("form", forms(BlendMethod))
@pytest.mark.parametrize("name", list(METHODS))
def test_each_form_of_each_method_is_its_function(name, form):
    METHOD_CHECKS[form](METHODS[name])


@pytest.mark.parametrize("form", forms(ColourMode))
@pytest.mark.parametrize("name", list(MODES))
def test_each_form_of_each_mode_is_its_function(name, form):
    MODE_CHECKS[form](MODES[name])


def test_kernel_codes_are_distinct_and_dense():
    for registry in (METHODS, MODES):
        codes = [registry[name].kernel for name in registry.having("kernel")]
        assert sorted(codes) == list(range(len(codes)))


def test_the_glsl_evaluator_can_tell():
    """The check of a shader form fails on a wrong body: compound's without the ``- U``."""
    b, a = _pair(8)
    wrong = run_glsl_body("return normalize(b + a);", b=b, a=a)
    assert np.abs(wrong - METHODS["compound"].function(b, a)).max() > 0.1


def test_the_registry_resolves_every_spelling_and_lists_every_name():
    assert METHODS.resolve(" UDK ") == METHODS.resolve("Udn") == "udn"
    assert METHODS.aliases == {"udk": "udn"} and "udk" not in METHODS
    assert METHODS.lookup("UDK") is METHODS["udn"]
    with pytest.raises(InputError, match="unknown layer mode 'screen'; valid modes: "
                                         "multiply, lerp, overlay, add$"):
        MODES.resolve("screen")
    with pytest.raises(InputError, match=", surface, udk$"):
        METHODS.resolve("multiply")


@pytest.mark.parametrize("names", [("average", "average"), ("average", "Rnm"),
                                   ("average", "rnm", "average")])
def test_a_name_used_twice_is_refused(names):
    function = METHODS["average"].function
    records = [BlendMethod(names[0], function), BlendMethod(names[1], function,
                                                            aliases=names[2:])]
    with pytest.raises(ValueError, match="named twice or not in lower case"):
        Registry("blend method", "methods", records)
