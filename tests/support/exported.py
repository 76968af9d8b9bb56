"""The textures ``prepare`` exported, as an engine samples them, for the tests that run a
generated snippet on them (the GLSL in a GL context, the HLSL on the CPU), and the
two-channel DirectX export both run."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from support.gamekit import make_config

from facerig.gamekit import plan_prepare, run_prepare
from facerig.io.images import read_image
from facerig.maps.colour import srgb_to_linear


def exported_textures(plan, out: Path) -> dict[str, np.ndarray]:
    """Every texture ``plan`` wrote into ``out`` under the name the snippets sample it by:
    normals and masks as stored, colour decoded from sRGB to linear light."""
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


def export(folder: Path, settings: str = ""):
    """``prepare`` run into ``folder`` at 16 bits without dither (and ``settings``, more
    config lines): the plan and the textures it wrote."""
    plan = plan_prepare(make_config(folder, f"bits: 16\ndither: false\n{settings}"))
    run_prepare(plan)
    return plan, exported_textures(plan, folder / "out")


def two_channel_dx_export(folder: Path):
    """:func:`export` with two-channel DirectX normals, whose stored blue is 0 (the snippet
    rebuilds z)."""
    plan, textures = export(folder, "normal_channels: 2\nconvention: dx\n")
    assert np.all(textures["facerig_base_normal"][..., 2] == 0)
    return plan, textures
