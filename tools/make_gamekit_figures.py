"""Draw the README's game-asset pictures from the MetaHuman-style rig, prepared for Unreal.

docs/gamekit_masks.png: the packed mask textures (ten for the MetaHuman rig), each channel
shown with the layer the manifest says it holds. docs/gamekit_shader.png: the generated GLSL run on a quad
(pyrender's EGL context) with the exported textures, beside the engine's offline frame
for the same weights, and their difference in 8-bit steps. The textures are exported at
full size; the picture uses 16-bit ones, and the largest difference is printed for 16-bit
and for 8-bit (dithered) exports.

Usage: .venv/bin/python tools/make_gamekit_figures.py
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from facerig.engine import LayerStack, composite
from facerig.gamekit import plan_prepare, run_prepare
from facerig.gamekit.glrun import run_glsl
from facerig.gamekit.prepare import shader_plan
from facerig.gamekit.shader import identifier, shader_source
from facerig.io.images import read_image
from facerig.maps.normals import encode, to_convention

ROOT = Path(__file__).resolve().parents[1]
POSE = "joy"


def _prepare(folder: Path, bits: int):
    config = folder / "prepare.yaml"
    config.write_text(f"rig: {ROOT / 'configs/metahuman.yaml'}\npreset: unreal\n"
                      f"output: {folder / 'out'}\nbits: {bits}\nformat: png\n"
                      f"shaders: [glsl]\n")
    plan = plan_prepare(config)
    run_prepare(plan)
    return plan, folder / "out"


def _face_box(plan, out: Path) -> tuple[slice, slice]:
    """The square about every mask, a quarter wider: where the wrinkles are."""
    manifest = json.loads((out / plan.settings.name("manifest", plan.rig.name)).read_text())
    union = sum(read_image(out / entry["file"]).max(axis=-1)
                for entry in manifest["textures"].values())
    rows, cols = np.nonzero(union > 0)
    centre = np.array([rows.min() + rows.max(), cols.min() + cols.max()]) // 2
    half = int(max(np.ptp(rows), np.ptp(cols)) * 0.625) + 1
    low = np.clip(centre - half, 0, None)
    return slice(low[0], centre[0] + half), slice(low[1], centre[1] + half)


def _masks_figure(plan, out: Path, path: Path) -> None:
    manifest = json.loads((out / plan.settings.name("manifest", plan.rig.name)).read_text())
    textures = manifest["textures"]
    box = _face_box(plan, out)
    figure = Figure(figsize=(10, 2.3 * len(textures)), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(len(textures), 5)
    for row, (name, entry) in enumerate(textures.items()):
        pixels = read_image(out / entry["file"])[box]
        axes[row, 0].imshow(pixels[..., :3])
        axes[row, 0].set_title(f"{name} (RGB)", fontsize=8)
        for column, channel in enumerate("RGBA", start=1):
            axes[row, column].imshow(pixels[..., "RGBA".index(channel)], cmap="gray",
                                     vmin=0, vmax=1)
            axes[row, column].set_title(f"{channel}: {entry['channels'].get(channel, '-')}",
                                        fontsize=8)
    for ax in axes.flat:
        ax.set_axis_off()
    figure.savefig(path, dpi=80)


def _textures(plan, out: Path, snippet: str) -> dict[str, np.ndarray]:
    s, rig = plan.settings, plan.rig.name
    files = {"facerig_base_normal": s.name("base_normal", rig)}
    files |= {f"facerig_{g}_layer": s.name("wrinkle_layer", rig, group=g)
              for g in plan.layout.groups}
    files |= {f"facerig_masks_{t}": s.name("masks", rig, masks=t) for t in plan.layout.textures}
    return {uniform: read_image(out / f"{stem}.png") for uniform, stem in files.items()
            if uniform in snippet}


def _shader_figure(plan, out: Path, path: Path | None) -> tuple[float, float]:
    rig = plan.rig
    weights = rig.pose_weights(POSE)
    snippet = shader_source("glsl", shader_plan(rig, plan.layout, plan.settings))
    uniforms = {f"facerig_w_{identifier(name)}": w for name, w in weights.items()}
    shaded = to_convention(run_glsl(snippet, "facerig_wrinkle_normal",
                                    _textures(plan, out, snippet), uniforms), "dx")
    offline = composite(LayerStack.from_rig(rig), weights)["normal"]
    steps = np.abs(encode(shaded) - encode(offline)).max(axis=-1) * 255
    if path is None:
        return float(steps.max()), float(np.percentile(steps, 99.9))
    box = _face_box(plan, out)
    worst, p999 = float(steps.max()), float(np.percentile(steps, 99.9))
    shaded, offline, steps = shaded[box], offline[box], steps[box]
    figure = Figure(figsize=(12, 4.4), layout="constrained")
    FigureCanvasAgg(figure)
    left, middle, right = figure.subplots(1, 3)
    left.imshow(encode(offline))
    left.set_title(f"offline frame ({rig.method}, pose {POSE})", fontsize=9)
    middle.imshow(encode(shaded))
    middle.set_title(f"generated GLSL on the exported {plan.settings.bits}-bit textures",
                     fontsize=9)
    shown = right.imshow(steps, cmap="magma", vmin=0, vmax=max(1.0, float(steps.max())))
    right.set_title(f"difference, 8-bit steps (max {worst:.3f} over the map)", fontsize=9)
    figure.colorbar(shown, ax=right, shrink=0.8)
    for ax in (left, middle, right):
        ax.set_axis_off()
    figure.savefig(path, dpi=80)
    return worst, p999


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    for bits in (16, 8):
        with tempfile.TemporaryDirectory() as folder:
            plan, out = _prepare(Path(folder), bits)
            picture = ROOT / "docs/gamekit_shader.png" if bits == 16 else None
            if bits == 16:
                _masks_figure(plan, out, ROOT / "docs/gamekit_masks.png")
            worst, p999 = _shader_figure(plan, out, picture)
        print(f"shader vs offline, {bits}-bit exports ({plan.size}x{plan.size}, pose {POSE}): "
              f"max {worst:.3f} 8-bit steps, 99.9th percentile {p999:.3f}")


if __name__ == "__main__":
    main()
