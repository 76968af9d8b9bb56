"""The generated GLSL, compiled and run by glrun on a full-screen quad in the headless EGL
context with the exported textures, against the engine's offline frame: every method. The
snippets as text: test_shader.py."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from facerig.engine import LayerStack, composite
from facerig.gamekit import plan_prepare, run_prepare
from facerig.gamekit.glrun import run_glsl
from facerig.gamekit.prepare import shader_plan
from facerig.gamekit.shader import identifier, shader_source
from facerig.io.images import read_image
from facerig.maps.blend import method_names
from facerig.maps.colour import srgb_to_linear
from facerig.maps.normals import encode

from support.gamekit import STEP, make_config

WEIGHTS = {"brow_L": 0.8, "brow_R": 0.35, "cheek_L": 1.0, "cheek_R": 0.55}


def _textures(plan, out: Path) -> dict[str, np.ndarray]:
    """Every exported texture the snippet samples, as an engine samples it (colour as sRGB)."""
    s, rig = plan.settings, plan.rig.name
    textures = {"facerig_base_normal": read_image(out / f"{s.name('base_normal', rig)}.png"),
                "facerig_base_albedo": srgb_to_linear(
                    read_image(out / f"{s.name('base_albedo', rig)}.png"))}
    for group in plan.layout.groups:
        textures[f"facerig_{group}_layer"] = read_image(
            out / f"{s.name('wrinkle_layer', rig, group=group)}.png")
        textures[f"facerig_{group}_albedo"] = srgb_to_linear(
            read_image(out / f"{s.name('wrinkle_albedo', rig, group=group)}.png"))
    manifest = json.loads((out / s.name("manifest", rig)).read_text())
    for name, entry in manifest["textures"].items():
        textures[f"facerig_masks_{name}"] = read_image(out / entry["file"])
    return textures


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("shader")
    plan = plan_prepare(make_config(folder, "bits: 16\ndither: false\n"))
    run_prepare(plan)
    return plan, _textures(plan, folder / "out")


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
    plan = plan_prepare(make_config(tmp_path, "bits: 16\ndither: false\nnormal_channels: 2\n"
                                              "convention: dx\n"))
    run_prepare(plan)
    textures = _textures(plan, tmp_path / "out")
    assert np.all(textures["facerig_base_normal"][..., 2] == 0)
    snippet = shader_source("glsl", shader_plan(plan.rig, plan.layout, plan.settings))
    uniforms = {f"facerig_w_{identifier(k)}": v for k, v in WEIGHTS.items()}
    shaded = run_glsl(snippet, "facerig_wrinkle_normal",
                      {k: v for k, v in textures.items() if k in snippet}, uniforms)
    frame = composite(LayerStack.from_rig(plan.rig), WEIGHTS)
    assert np.abs(encode(shaded) - encode(frame["normal"], convention="dx")).max() <= STEP
