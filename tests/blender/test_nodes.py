"""The shader forms translated to node programs compute what the numpy references do, for
every blend method and colour mode; a body outside the subset is refused, saying what."""

from __future__ import annotations

import re

import numpy as np
import pytest

from facerig.blender.nodes import Inexpressible, Program, Value, translate
from facerig.maps.blend import METHODS
from facerig.maps.modes import MODES

from support.engine import tilted
from support.nodeprogram import run_program

SHAPE = (37, 23)


def _run(body: str, values: dict[str, np.ndarray], sizes: dict[str, int]) -> np.ndarray:
    program = Program()
    out = translate(body, program, {name: Value(name, size) for name, size in sizes.items()})
    return run_program({"nodes": program.nodes, "outputs": {"out": out.ref}}, values, SHAPE)["out"]


@pytest.mark.parametrize("name", list(METHODS))
def test_each_method_as_nodes_is_its_numpy_function(name: str) -> None:
    rng = np.random.default_rng(7)
    b, a = tilted(rng, SHAPE, 1.2), tilted(rng, SHAPE, 1.5)
    got = _run(METHODS[name].shader, {"b": b, "a": a}, {"b": 3, "a": 3})
    np.testing.assert_allclose(got, METHODS[name].function(b, a), atol=2e-6, rtol=0)


@pytest.mark.parametrize("name", list(MODES))
@pytest.mark.parametrize("channels", [3, 1])
def test_each_mode_as_nodes_is_its_numpy_function(name: str, channels: int) -> None:
    rng = np.random.default_rng(8)
    shape = (*SHAPE, 3) if channels == 3 else SHAPE
    c, layer = rng.random(shape, np.float32), rng.random(shape, np.float32)
    c[0, 0], layer[0, 0] = 0.5, 0.25  # overlay's edge: 0.5 takes the upper branch
    w = rng.uniform(-0.5, 1.5, SHAPE).astype(np.float32)
    got = _run(MODES[name].shader.format(l="l"), {"c": c, "l": layer, "w": w},
               {"c": channels, "l": channels, "w": 1})
    wide = w[..., None] if channels == 3 else w
    np.testing.assert_allclose(got, MODES[name].function(c, layer, wide), atol=1e-6, rtol=0)


def test_swizzles_constructors_and_calls() -> None:
    rng = np.random.default_rng(9)
    v = rng.normal(size=(*SHAPE, 3)).astype(np.float32)
    s = rng.uniform(1, 2, SHAPE).astype(np.float32)
    body = ("vec2 p = v.yx * 2.0 - s; float d = dot(p, p) + length(v);\n"
            "    return vec3(max(p, vec2(0.5)), sqrt(d)) / -s + floor(v) * step(0.0, v.z);")
    got = _run(body, {"v": v, "s": s}, {"v": 3, "s": 1})
    p = v[..., [1, 0]] * 2 - s[..., None]
    d = np.sum(p * p, -1) + np.linalg.norm(v, axis=-1)
    want = (np.concatenate([np.maximum(p, 0.5), np.sqrt(d)[..., None]], -1) / -s[..., None]
            + np.floor(v) * (v[..., 2:] >= 0))
    np.testing.assert_allclose(got, want, atol=1e-5, rtol=1e-6)


@pytest.mark.parametrize("body, reason", [
    ("return mix(b, a, 0.5);", "mix() has no node"),
    ("if (b.z > 0.0) return b; return a;", "expected return but found 'if'"),
    ("return b.w;", "swizzle .w"),
    ("vec2 t = b; return a;", "declared of size 2 but is 3"),
    ("return sqrt(b);", "sqrt() of a vector"),
    ("return b; return a;", "after the return"),
])
def test_a_body_outside_the_subset_is_inexpressible(body: str, reason: str) -> None:
    with pytest.raises(Inexpressible, match=re.escape(reason)):
        translate(body, Program(), {"b": Value("b", 3), "a": Value("a", 3)})
