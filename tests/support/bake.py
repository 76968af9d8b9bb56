"""A small rig to bake, and the ways the bake tests run it and read what it wrote.

:func:`write_rig` writes the rig (64x64): a base with normal and albedo maps, a masked
layer with both, an unmasked normal-only layer; keyframes drive both layers.
"""

from __future__ import annotations

import hashlib
import textwrap
from pathlib import Path

import numpy as np
import pytest

from facerig.batch import bake as batch_bake
from facerig.cli import main
from facerig.io.images import write_image
from facerig.io.mapfiles import write_normals


SIZE = 64

RIG = """
method: compound
base: {normal: base.png, albedo: base_albedo.png}
layers:
  - name: raise
    maps: {normal: raise.png, albedo: raise_albedo.png}
    mask: masks.png:G
    weight: browInnerUp
  - name: squint
    maps: {normal: squint.png}
    weight: {input: EyeSquintLeft, gain: 0.5}
poses:
  raised: {browInnerUp: 1.0, eyeSquintLeft: 0.4}
"""

KEYS = """
tangent: linear
channels:
  browInnerUp:
    keys: [{frame: 1, value: 0}, {frame: 12, value: 1}]
  eyeSquint_L:
    keys: [{frame: 1, value: 1}, {frame: 12, value: 0.2}]
"""


def tilted_normals(rng: np.random.Generator, size: int, tilt: float) -> np.ndarray:
    theta = rng.random((size, size)) * tilt
    phi = rng.random((size, size)) * 2 * np.pi
    return np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                     np.cos(theta)], -1).astype(np.float32)


def write_rig(folder: Path, size: int = SIZE, keys: str = KEYS) -> tuple[Path, Path]:
    """The rig above and its maps in ``folder``; returns (rig, keyframes)."""
    rng = np.random.default_rng(7)
    for name in ("base", "raise", "squint"):
        write_normals(folder / f"{name}.png", tilted_normals(rng, size, 0.6))
    write_image(folder / "base_albedo.png", 0.2 + 0.6 * rng.random((size, size, 3)), bits=8,
                colorspace="sRGB")
    write_image(folder / "raise_albedo.png", 0.5 + 0.5 * rng.random((size, size, 3)), bits=8,
                colorspace="sRGB")
    masks = np.zeros((size, size, 3))
    masks[size // 8: size // 2, size // 4: size * 3 // 4, 1] = 1.0
    masks[size // 2: size // 2 + 4, size // 4: size * 3 // 4, 1] = 0.5  # a soft edge
    write_image(folder / "masks.png", masks, bits=8)
    (folder / "rig.yaml").write_text(textwrap.dedent(RIG).lstrip("\n"))
    (folder / "keys.yaml").write_text(textwrap.dedent(keys).lstrip("\n"))
    return folder / "rig.yaml", folder / "keys.yaml"


def bake(*args, **options):
    """A bake in this process (worker processes are the subject of batch/test_processes.py)."""
    options.setdefault("workers", 1)
    options.setdefault("progress", False)
    return batch_bake(*args, **options)


def run(capsys: pytest.CaptureFixture, *argv: object) -> tuple[int, str, str]:
    """``facerig ARGV``; a bake in this process unless ARGV says how many workers."""
    argv = [str(a) for a in argv]
    if argv[0] == "bake" and "--workers" not in argv:
        argv += ["--workers", "1"]
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def folder_bytes(folder: Path) -> dict[str, bytes]:
    """Every file of a folder (hidden ones too) but the manifest, by name."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())
            if not p.name.endswith(".manifest.json")}


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()
