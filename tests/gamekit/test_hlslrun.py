"""The generated HLSL, built by Slang for the CPU and run by hlslrun on the exported
textures, against the engine's offline frame: every method with a shader form, the albedo
in every colour mode, DirectX green with two-channel normals. Where slangpy's CPU device
or a C++ compiler is absent the tests skip, saying why; without slangpy, running is a
MissingBackend. The same for the GLSL: test_glrun.py; the HLSL compiled to SPIR-V:
test_slangc.py."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from facerig.engine import LayerStack, composite
from facerig.errors import FacerigError, InputError
from facerig.gamekit.hlslrun import run_hlsl
from facerig.gamekit.prepare import shader_plan
from facerig.gamekit.shader import identifier, shader_source
from facerig.maps.blend import METHODS
from facerig.maps.modes import MODES
from facerig.maps.normals import encode

from support.exported import export, two_channel_dx_export
from support.gamekit import STEP

WEIGHTS = {"brow_L": 0.8, "brow_R": 0.35, "cheek_L": 1.0, "cheek_R": 0.55}
UNIFORMS = {f"facerig_w_{identifier(k)}": v for k, v in WEIGHTS.items()}
ENTRIES = ("facerig_wrinkle_normal", "facerig_wrinkle_albedo")
#: Each method's run also holds the albedo to the engine's, the layers in one mode, the
#: modes taken in turn so that every one is run.
RUNS = [(method, list(MODES)[k % len(MODES)])
        for k, method in enumerate(METHODS.having("shader"))]


@pytest.fixture(scope="module", autouse=True)
def cpu() -> None:
    """Skip, saying why, where the CPU device or its C++ compiler cannot run a kernel."""
    snippet = "float3 one(float2 uv) { return float3(uv, 1.0); }\n"
    try:
        [out] = run_hlsl(snippet, ["one"], {"unused": np.zeros((2, 2))}, {})
    except FacerigError as exc:
        pytest.skip(str(exc))
    assert np.allclose(out[1, 0], [0.25, 0.75, 1.0])  # uv at texel centres, row 0 first


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    return export(tmp_path_factory.mktemp("hlsl"))


def test_every_mode_is_run():
    assert {mode for _, mode in RUNS} == set(MODES)


@pytest.mark.parametrize("method, mode", RUNS)
def test_the_hlsl_snippet_reproduces_the_offline_frame(exported, method, mode):
    plan, textures = exported
    layers = [layer.__class__(**{**layer.__dict__, "modes": {"albedo": mode}})
              for layer in plan.rig.layers]
    rig = plan.rig.__class__(**{**plan.rig.__dict__, "method": method, "layers": layers})
    snippet = shader_source("hlsl", shader_plan(rig, plan.layout, plan.settings))
    assert "Texture2D facerig_base_normal;" in snippet  # the declaration hlslrun replaces
    normal, albedo = run_hlsl(snippet, ENTRIES, textures, UNIFORMS)
    frame = composite(LayerStack.from_rig(rig), WEIGHTS)
    # within one 8-bit step of the encoded normal, everywhere
    assert np.abs(encode(normal) - encode(frame["normal"])).max() <= STEP
    # and the comparison can tell: a weight off by 0.05 is more than a step away
    nearby = composite(LayerStack.from_rig(rig), {**WEIGHTS, "cheek_R": 0.5})
    assert np.abs(encode(normal) - encode(nearby["normal"])).max() > STEP
    assert np.abs(albedo - frame["albedo"]).max() <= STEP
    if mode != "add":  # the layer colours are near white: brow_L at 0.75 is more than a step off
        brow = composite(LayerStack.from_rig(rig), {**WEIGHTS, "brow_L": 0.75})
        assert np.abs(albedo - brow["albedo"]).max() > STEP


def test_two_channel_directx_exports_rebuild_z_in_the_hlsl(tmp_path):
    plan, textures = two_channel_dx_export(tmp_path)
    snippet = shader_source("hlsl", shader_plan(plan.rig, plan.layout, plan.settings))
    [shaded] = run_hlsl(snippet, ENTRIES[:1], textures, UNIFORMS)
    frame = composite(LayerStack.from_rig(plan.rig), WEIGHTS)
    assert np.abs(encode(shaded) - encode(frame["normal"], convention="dx")).max() <= STEP
    # the green flip is the snippet's: read as OpenGL green it is far off
    assert np.abs(encode(shaded) - encode(frame["normal"])).max() > 10 * STEP


def test_a_texture_the_snippet_declares_must_be_given(exported):
    plan, textures = exported
    snippet = shader_source("hlsl", shader_plan(plan.rig, plan.layout, plan.settings))
    lacking = {k: v for k, v in textures.items() if k != "facerig_masks_masks1"}
    with pytest.raises(InputError, match="samples facerig_masks_masks1, which textures lacks"):
        run_hlsl(snippet, ENTRIES, lacking, UNIFORMS)


def test_without_slangpy_running_is_a_missing_backend():
    code = ("import sys; sys.modules['slangpy'] = None\n"
            "import numpy as np\n"
            "from facerig.gamekit.hlslrun import run_hlsl\n"
            "run_hlsl('float3 one(float2 uv) { return 1.0; }', ['one'], "
            "{'t': np.zeros((2, 2))}, {})\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 1
    assert "facerig.errors.MissingBackend: running HLSL on the CPU needs slangpy" in run.stderr
    assert run.stderr.rstrip().endswith("install it with `pip install slangpy`")
