"""A small rig to prepare for game engines, and its prepare config.

:func:`make_rig` writes the rig (64x64 maps through OpenImageIO): a brow group of two
layers sharing one wrinkle map with masks in R and G of one file, and a cheek group of two
layers with their own maps and masks in files of their own. :func:`make_config` writes the
rig and a prepare config (``prepare.yaml``, output ``out``) grouping the layers so.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from facerig.io.images import write_image
from facerig.io.mapfiles import write_normals
from facerig.maps.normals import from_heights

#: The rig's maps are SIZE x SIZE.
SIZE = 64
#: One level of an 8-bit code.
STEP = 1 / 255

RIG = """\
name: tiny
method: {method}
base: {{normal: base_normal.png, albedo: base_albedo.png}}
layers:
  - name: brow_L
    maps: &brow {{normal: brow_normal.png, albedo: brow_albedo.png}}
    mask: {{file: masks_brow.png, channel: R}}
    weight: browDownLeft
  - name: brow_R
    maps: *brow
    mask: {{file: masks_brow.png, channel: G}}
    weight: browDownRight
  - name: cheek_L
    maps: {{normal: cheek_L_normal.png, albedo: cheek_L_albedo.png}}
    mask: cheek_L_mask.png
    weight: cheekSquintLeft
  - name: cheek_R
    maps: {{normal: cheek_R_normal.png}}
    mask: cheek_R_mask.png
    weight: cheekSquintRight
poses:
  frown: {{browDownLeft: 1, browDownRight: 0.6}}
  squint: {{cheekSquintLeft: 0.7, cheekSquintRight: 1, browDownLeft: 0.3}}
"""

CONFIG = """\
rig: tiny.yaml
output: out
groups: {{brow: [brow_L, brow_R], cheek: [cheek_L, cheek_R]}}
{extra}"""


def blob(cx: float, cy: float, r: float) -> np.ndarray:
    """A SIZE x SIZE mask: a smooth bump of radius ``r`` at (``cx``, ``cy``), 0..1 units."""
    y, x = (np.mgrid[0:SIZE, 0:SIZE] + 0.5) / SIZE
    return np.clip(1 - ((x - cx) ** 2 + (y - cy) ** 2) / r**2, 0, 1) ** 2


def make_rig(folder: Path, method: str = "compound") -> Path:
    """Write the test rig's maps and YAML into ``folder``; return the rig's path."""
    y, x = (np.mgrid[0:SIZE, 0:SIZE] + 0.5) / SIZE
    write_normals(folder / "base_normal.png",
                  from_heights(0.03 * np.sin(9 * x) * np.cos(7 * y)), bits=16)
    write_normals(folder / "brow_normal.png", from_heights(0.012 * np.sin(60 * y)), bits=16)
    write_normals(folder / "cheek_L_normal.png", from_heights(0.012 * np.cos(50 * x)), bits=16)
    write_normals(folder / "cheek_R_normal.png",
                  from_heights(0.01 * np.sin(40 * (x + y))), bits=16)
    base_colour = np.stack([0.6 + 0.2 * x, 0.45 + 0.1 * y, 0.4 + 0 * x], -1)
    write_image(folder / "base_albedo.png", base_colour, bits=8, colorspace="sRGB")
    write_image(folder / "brow_albedo.png", np.stack([0.8 + 0.1 * np.sin(60 * y)] * 3, -1),
                bits=8, colorspace="sRGB")
    write_image(folder / "cheek_L_albedo.png", np.stack([0.7 + 0 * x, 0.75 + 0 * x,
                                                         0.9 + 0 * x], -1), bits=8,
                colorspace="sRGB")
    brow = np.stack([blob(0.3, 0.25, 0.2), blob(0.7, 0.25, 0.2), 0 * x, 0 * x], -1)
    write_image(folder / "masks_brow.png", np.rint(brow * 255) / 255, bits=8)
    write_image(folder / "cheek_L_mask.png", blob(0.3, 0.7, 0.18), bits=8)
    write_image(folder / "cheek_R_mask.png", blob(0.7, 0.7, 0.18), bits=8)
    rig = folder / "tiny.yaml"
    rig.write_text(RIG.format(method=method))
    return rig


def make_config(folder: Path, extra: str = "", method: str = "compound") -> Path:
    """Write the rig and ``prepare.yaml`` (CONFIG with ``extra`` appended); return its path."""
    make_rig(folder, method)
    path = folder / "prepare.yaml"
    path.write_text(CONFIG.format(extra=extra))
    return path
