"""Draw docs/images/blender.png: Blender (Cycles, CPU) rendering the bundled head playing the
bundled take through ``facerig blender``'s export of configs/arkit52.yaml, at frame 0 and
at the frames where the forehead lines, the brow furrow and the crow's feet weigh most.

Usage: .venv/bin/python tools/make_blender_figure.py [--blender .venv-blender/bin/python]
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from facerig.cli import main
from facerig.io.images import read_image, write_image
from facerig.rig.parse import load_rig
from facerig.rig.weights import load_curves, rig_weights

ROOT = Path(__file__).resolve().parents[1]
RIG = ROOT / "configs" / "arkit52.yaml"
TAKE = ROOT / "configs" / "performances" / "demo.csv"
LAYERS = ("forehead_raise", "brow_furrow", "crows_feet_L")
SIZE, CROP = 300, (20, 0, 280, 260)  # each render, and the part of it shown

RENDER = """
import sys, bpy
blend, out, frames = sys.argv[1], sys.argv[2], [int(f) for f in sys.argv[3].split(",")]
bpy.ops.wm.open_mainfile(filepath=blend)
scene = bpy.context.scene
scene.camera.data.lens = 85
scene.world = bpy.data.worlds.new("facerig world")
scene.world.color = (0.05, 0.05, 0.06)
scene.render.engine, scene.cycles.device, scene.cycles.samples = "CYCLES", "CPU", 12
scene.render.resolution_x = scene.render.resolution_y = %d
for frame in frames:
    scene.frame_set(frame)
    scene.render.filepath = f"{out}/frame{frame}.png"
    bpy.ops.render.render(write_still=True)
""" % SIZE


def frames() -> list[int]:
    """Frame 0, then the frame where each of LAYERS weighs most."""
    table = rig_weights(load_rig(RIG), load_curves(TAKE, 24.0), 24.0)
    return [0] + [int(table.frames[np.argmax(table.weights[name])]) for name in LAYERS]


def draw(blender: Path, output: Path) -> None:
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        assert main(["blender", str(RIG), "-o", str(work / "export"), "--mkdir", "--head",
                     str(ROOT / "maps" / "head.glb"), "--take", str(TAKE), "--blend",
                     "--blender", str(blender)]) == 0
        script = work / "render.py"
        script.write_text(RENDER)
        shown = frames()
        subprocess.run([str(blender), str(script), str(work / "export" / "arkit52.blend"),
                        str(work), ",".join(map(str, shown))], check=True, capture_output=True)
        left, top, right, bottom = CROP
        panels = [read_image(work / f"frame{f}.png")[top:bottom, left:right, :3] for f in shown]
        write_image(output, np.concatenate(panels, axis=1), bits=8, colorspace="sRGB")
    print(f"wrote {output}: frames {', '.join(map(str, shown))}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blender", type=Path, default=ROOT / ".venv-blender" / "bin" / "python")
    parser.add_argument("-o", "--output", type=Path, default=ROOT / "docs" / "images" / "blender.png")
    args = parser.parse_args()
    draw(args.blender, args.output)
