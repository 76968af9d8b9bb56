"""The generated GLSL, compiled and run by glrun on a full-screen quad in the headless EGL
context with the exported textures, against the engine's offline frame: every method. The
snippets as text: test_shader.py."""

from __future__ import annotations


import numpy as np
import pytest

from facerig.engine import LayerStack, composite
from facerig.gamekit.glrun import run_glsl
from facerig.gamekit.prepare import shader_plan
from facerig.gamekit.shader import identifier, shader_source
from facerig.maps.blend import method_names
from facerig.maps.normals import encode

from support.exported import export, two_channel_dx_export
from support.gamekit import STEP

WEIGHTS = {"brow_L": 0.8, "brow_R": 0.35, "cheek_L": 1.0, "cheek_R": 0.55}


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    return export(tmp_path_factory.mktemp("shader"))


@pytest.mark.parametrize("method", method_names())
def test_the_glsl_snippet_reproduces_the_offline_frame(exported, method):
    plan, textures = exported
    rig = plan.rig.__class__(**{**plan.rig.__dict__, "method": method})
    snippet = shader_source("glsl", shader_plan(rig, plan.layout, plan.settings))
    uniforms = {f"facerig_w_{identifier(k)}": v for k, v in WEIGHTS.items()}
    used = {k: v for k, v in textures.items() if k in snippet}
    shaded = run_glsl(snippet, "facerig_wrinkle_normal", used, uniforms)
    frame = composite(LayerStack.from_rig(rig), WEIGHTS)
    # within one 8-bit step of the encoded normal, everywhere
    assert np.abs(encode(shaded) - encode(frame["normal"])).max() <= STEP
    # and the comparison can tell: a weight off by 0.05 is more than a step away
    nearby = composite(LayerStack.from_rig(rig), {**WEIGHTS, "cheek_R": 0.5})
    assert np.abs(encode(shaded) - encode(nearby["normal"])).max() > STEP
    if method == "compound":
        albedo = run_glsl(snippet, "facerig_wrinkle_albedo", used, uniforms)
        assert np.abs(albedo - frame["albedo"]).max() <= STEP


def test_two_channel_directx_exports_rebuild_z_in_the_shader(tmp_path):
    plan, textures = two_channel_dx_export(tmp_path)
    snippet = shader_source("glsl", shader_plan(plan.rig, plan.layout, plan.settings))
    uniforms = {f"facerig_w_{identifier(k)}": v for k, v in WEIGHTS.items()}
    shaded = run_glsl(snippet, "facerig_wrinkle_normal",
                      {k: v for k, v in textures.items() if k in snippet}, uniforms)
    frame = composite(LayerStack.from_rig(plan.rig), WEIGHTS)
    assert np.abs(encode(shaded) - encode(frame["normal"], convention="dx")).max() <= STEP
