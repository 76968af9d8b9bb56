"""A rig of two UDIM tiles, and beside it one plain rig per tile naming that tile's files,
so a test can hold each tile of the UDIM rig to the plain rig of its maps.

:func:`write_udim_rig` writes (32x32 maps): a base with normal and albedo in tiles 1001
and 1002; a layer ``raise`` (normal, albedo, mask) in tile 1001 only; a layer ``squint``
whose normal map has no ``<UDIM>`` (the same file in both tiles) under a mask per tile.
``tile1001.yaml`` and ``tile1002.yaml`` are the plain rigs (tile 1002's without
``raise``); the keyframes are :data:`support.bake.KEYS`.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from facerig.io.images import write_image
from facerig.io.mapfiles import write_normals

from support.bake import KEYS, tilted_normals

SIZE = 32
TILES = (1001, 1002)

RIG = """
method: compound
base: {normal: base.<UDIM>.png, albedo: base_albedo.<UDIM>.png}
layers:
  - name: raise
    maps: {normal: raise.<UDIM>.png, albedo: raise_albedo.<UDIM>.png}
    mask: masks.<UDIM>.png:G
    weight: browInnerUp
  - name: squint
    maps: {normal: squint.png}
    mask: squint_mask.<UDIM>.png
    weight: {input: EyeSquintLeft, gain: 0.5}
poses:
  raised: {browInnerUp: 1.0, eyeSquintLeft: 0.4}
"""

RAISE = """
  - name: raise
    maps: {normal: raise.TILE.png, albedo: raise_albedo.TILE.png}
    mask: masks.TILE.png:G
    weight: browInnerUp"""

PLAIN = """
method: compound
base: {normal: base.TILE.png, albedo: base_albedo.TILE.png}
layers:RAISE
  - name: squint
    maps: {normal: squint.png}
    mask: squint_mask.TILE.png
    weight: {input: EyeSquintLeft, gain: 0.5}
poses:
  raised: {browInnerUp: 1.0, eyeSquintLeft: 0.4}
"""


def write_udim_rig(folder: Path) -> tuple[Path, Path]:
    """The UDIM rig, its maps and the plain rig of each tile in ``folder``; returns the
    UDIM rig and the keyframes."""
    rng = np.random.default_rng(5)
    write_normals(folder / "squint.png", tilted_normals(rng, SIZE, 0.6))
    for tile in TILES:
        write_normals(folder / f"base.{tile}.png", tilted_normals(rng, SIZE, 0.6))
        write_image(folder / f"base_albedo.{tile}.png", 0.2 + 0.6 * rng.random((SIZE, SIZE, 3)),
                    bits=8, colorspace="sRGB")
        mask = np.zeros((SIZE, SIZE))
        mask[tile - 1000: SIZE // 2 + tile - 1000, 4:24] = 1.0  # another box in each tile
        write_image(folder / f"squint_mask.{tile}.png", mask, bits=8)
        plain = PLAIN.replace("RAISE", RAISE if tile == 1001 else "").replace("TILE", str(tile))
        (folder / f"tile{tile}.yaml").write_text(textwrap.dedent(plain).lstrip("\n"))
    write_normals(folder / "raise.1001.png", tilted_normals(rng, SIZE, 0.6))
    write_image(folder / "raise_albedo.1001.png", 0.5 + 0.5 * rng.random((SIZE, SIZE, 3)), bits=8,
                colorspace="sRGB")
    masks = np.zeros((SIZE, SIZE, 3))
    masks[4:20, 8:28, 1] = 1.0
    masks[20:23, 8:28, 1] = 0.5  # a soft edge
    write_image(folder / "masks.1001.png", masks, bits=8)
    (folder / "rig.yaml").write_text(textwrap.dedent(RIG).lstrip("\n"))
    (folder / "keys.yaml").write_text(textwrap.dedent(KEYS).lstrip("\n"))
    return folder / "rig.yaml", folder / "keys.yaml"
