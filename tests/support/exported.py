"""The textures ``prepare`` exported, as an engine samples them, for the tests that run a
generated snippet on them (the GLSL in a GL context, the HLSL on the CPU)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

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
