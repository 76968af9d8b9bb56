"""Every shader facerig writes, compiled by Slang (the compiler the slangpy wheel ships) on
the CPU, no GPU: the HLSL and GLSL snippets of every bundled rig under every preset with
two- and three-channel normals, of every blend method with a shader form and every colour
mode, and of the prepare configs, as pixel shaders to SPIR-V that spirv-val accepts, with
no warning; the snippets ``prepare`` wrote; the review renderer's two GLSL stages. A
snippet broken the ways a port from GLSL breaks fails, placed at its line. The Godot
``.gdshader`` is compiled by nothing here: its functions are held to be the GLSL's, text
for text. Where Slang is absent the tests skip, saying why. The snippets run against the
engine's frame: test_glrun.py (GLSL), test_hlslrun.py (HLSL)."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest

from facerig.errors import InputError, MissingBackend
from facerig.gamekit.config import load_config
from facerig.gamekit.layout import plan_layout
from facerig.gamekit.prepare import shader_plan
from facerig.gamekit.presets import preset_names, settings
from facerig.gamekit.shader import ShaderPlan, shader_source
from facerig.gamekit.slangc import SPIRV_MAGIC, compile_shader, pixel_shader
from facerig.maps.blend import METHODS
from facerig.maps.modes import MODES
from facerig.review.glsl import FRAGMENT, VERTEX
from facerig.rig import load_rig

from support.paths import ROOT

RIGS = sorted(p.name for p in (ROOT / "configs").glob("*.yaml"))
PREPARE_CONFIGS = sorted(p.name for p in (ROOT / "configs" / "prepare").glob("*.yaml"))
SHADER_METHODS = METHODS.having("shader")
#: Every bundled rig under every preset, normals in two channels and three by turns, so
#: that each rig and each preset is compiled with both (and both greens, by the presets).
BUNDLED = [(rig, preset, 2 + (i + j) % 2)
           for i, rig in enumerate(RIGS) for j, preset in enumerate(preset_names())]


@pytest.fixture(scope="module", autouse=True)
def slang() -> None:
    """Skip, saying why, where Slang's compiler cannot be loaded."""
    try:
        compile_shader("float4 main() : SV_Target { return 0.0; }", "fragment")
    except MissingBackend as exc:
        pytest.skip(str(exc))


def _plan(config: Path) -> ShaderPlan:
    """The shader plan ``prepare`` writes its snippets from, for ``config``."""
    loaded, problems = load_config(config)
    assert not problems and loaded is not None
    rig = load_rig(loaded.rig)
    layout_problems: list[str] = []
    layout = plan_layout(rig, loaded.settings.groups, loaded.settings.masks, layout_problems)
    assert not layout_problems
    return shader_plan(rig, layout, loaded.settings)


def _bundled(tmp_path: Path, rig: str, preset: str, channels: int) -> ShaderPlan:
    config = tmp_path / "prepare.yaml"
    config.write_text(f"rig: {ROOT / 'configs' / rig}\npreset: {preset}\noutput: out\n"
                      f"normal_channels: {channels}\n")
    return _plan(config)


def _spirv(code: bytes) -> None:
    """``code`` is a SPIR-V module whose entry point is ``main``."""
    assert int.from_bytes(code[:4], "little") == SPIRV_MAGIC
    assert len(code) % 4 == 0 and b"main\0" in code


def _compiles(plan: ShaderPlan) -> None:
    """Both snippets of ``plan`` compile to SPIR-V as pixel shaders writing both results."""
    for language in ("hlsl", "glsl"):
        source = pixel_shader(shader_source(language, plan), language, plan.albedo)
        _spirv(compile_shader(source, "fragment", language=language,
                              name=f"{plan.rig}.{language}"))


def test_the_bundled_cases_cover_both_channel_counts_and_greens():
    for rig in RIGS:
        assert {c for r, _, c in BUNDLED if r == rig} == {2, 3}
    for preset in preset_names():
        assert {c for _, p, c in BUNDLED if p == preset} == {2, 3}
    assert {settings(p).convention for p in preset_names()} == {"gl", "dx"}


@pytest.mark.parametrize("rig, preset, channels", BUNDLED)
def test_every_bundled_rig_compiles_under_every_preset(tmp_path, rig, preset, channels):
    plan = _bundled(tmp_path, rig, preset, channels)
    assert plan.layers and plan.two_channel == (channels == 2)
    _compiles(plan)


@pytest.mark.parametrize("config", PREPARE_CONFIGS)
def test_the_bundled_prepare_configs_compile(config):
    _compiles(_plan(ROOT / "configs" / "prepare" / config))


@pytest.mark.parametrize("method", SHADER_METHODS)
def test_every_method_and_colour_mode_compiles(tmp_path, method):
    """The ARKit rig for Unreal (DirectX green), its layers given the modes in turn."""
    plan = _bundled(tmp_path, "arkit52.yaml", "unreal", 3)
    modes = list(MODES)
    layers = tuple(dataclasses.replace(layer, albedo_mode=modes[k % len(modes)])
                   for k, layer in enumerate(plan.layers))
    plan = dataclasses.replace(plan, method=method, layers=layers)
    assert {layer.albedo_mode for layer in plan.layers} == set(modes)
    _compiles(plan)


def test_the_snippets_prepare_wrote_compile(prepared):
    plan, out = prepared
    for language in ("hlsl", "glsl"):
        text = (out / f"tiny_wrinkles.{language}").read_text()
        _spirv(compile_shader(pixel_shader(text, language, albedo=True), "fragment",
                              language=language))
    # Slang's HLSL also takes GLSL's fract (its core module defines both): held here
    assert "fract" not in (out / "tiny_wrinkles.hlsl").read_text()


def test_the_gdshader_functions_are_the_glsl_ones(prepared):
    """No Godot compiler is in reach: what makes the .gdshader GLSL is its functions, the
    compiled GLSL's to the character."""
    _, out = prepared
    glsl = (out / "tiny_wrinkles.glsl").read_text()
    gdshader = (out / "tiny_wrinkles.gdshader").read_text()
    functions = glsl[glsl.index("// Stored normal"):]
    assert len(functions) > 1000 and functions in gdshader


def test_the_review_shaders_compile():
    _spirv(compile_shader(VERTEX, "vertex", language="glsl", name="review.vert"))
    _spirv(compile_shader(FRAGMENT, "fragment", language="glsl", name="review.frag"))


def _hlsl(tmp_path: Path) -> str:
    return shader_source("hlsl", _bundled(tmp_path, "metahuman.yaml", "unreal", 3))


@pytest.mark.parametrize("glsl, hlsl, word", [
    ("vec3 facerig_method(", "float3 facerig_method(", "vec3"),  # a type left unported
    ("texture(facerig_base_normal, uv)", "facerig_base_normal.Sample(facerig_sampler, uv)",
     "texture"),  # a GLSL texture read
    ("return normalize(mix(b, a, 0.5));", "return normalize(b + a - float3(0.0, 0.0, 1.0));",
     "mix"),  # GLSL's mix for lerp
])
def test_a_snippet_broken_as_a_port_breaks_fails_at_its_line(tmp_path, glsl, hlsl, word):
    good = _hlsl(tmp_path)
    assert hlsl in good
    broken = good.replace(hlsl, glsl, 1)
    line = broken[:broken.index(glsl)].count("\n") + 1
    with pytest.raises(InputError) as caught:
        compile_shader(pixel_shader(broken, "hlsl", albedo=True), "fragment",
                       name="broken.hlsl")
    assert f"broken.hlsl:{line}:" in str(caught.value)
    assert f"undefined identifier '{word}'" in str(caught.value)


def test_broken_glsl_fails_and_a_warning_fails_when_strict():
    with pytest.raises(InputError, match="broken.frag:3:"):
        compile_shader("#version 330 core\nout vec4 o;\nvoid main() { o = vec4(1.0) }\n",
                       "fragment", language="glsl", name="broken.frag")
    implicit = "float w;\nfloat4 main() : SV_Target { return w; }\n"  # an unsaid uniform
    with pytest.raises(InputError, match="implicit global shader parameter"):
        compile_shader(implicit, "fragment")
    _spirv(compile_shader(implicit, "fragment", strict=False))


def test_direct3d_bytecode_needs_dxc_which_is_named():
    with pytest.raises(InputError, match="dxc"):
        compile_shader("float4 main() : SV_Target { return 0.0; }", "fragment", target="dxil")


def test_without_slangpy_compiling_is_a_missing_backend():
    code = ("import sys; sys.modules['slangpy'] = None\n"
            "from facerig.gamekit.slangc import compile_shader\n"
            "compile_shader('float4 main() : SV_Target { return 0.0; }', 'fragment')\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 1
    assert run.stderr.rstrip().endswith(
        "facerig.errors.MissingBackend: compiling shaders needs slangpy, which is not "
        "available (not installed); install it with `pip install slangpy`")
