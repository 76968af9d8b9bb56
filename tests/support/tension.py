"""A rig in tension mode over the flat head of support.planes, written as files: the
head as OBJ files whose mouthSmile_L shortens the strip u 0.5 to 0.75 to RATIO of its
width, a smile layer masked to that strip with tension: {gain: 4}, and a blink layer
weighed by its driver."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
from support.planes import N, squeeze, write_plane

from facerig.io.images import write_image
from facerig.io.mapfiles import write_normals

START, STOP, RATIO = 0.5, 0.75, 0.8
#: What the smile layer's mask (the strip, N texels a side) reads as the mean over the
#: head's triangles at their centroids: a sixth of a texel from each cell's centre, so a
#: row's two edge triangles of the strip read 5/6 and their outer neighbours 1/6, and the
#: mean is 19 2/3 of 20 of the strip's compression.
MASK_SHARE = 59 / 60
GAIN = 4.0
#: The take of :func:`write_take`: MouthSmileLeft (drives mouthSmile_L) and EyeBlinkLeft at
#: frames 0..3.
SMILE, BLINK = (0.0, 0.3, 0.7, 1.0), (0.2, 0.4, 0.6, 0.8)

RIG = """
    head: head
    weights_from: tension
    base: {normal: base.png}
    layers:
      - name: smile
        maps: {normal: fold.png}
        mask: mask.png
        weight: {input: mouthSmileLeft, gain: 0.5}
        tension: {gain: 4}
      - name: blink
        maps: {normal: fold.png}
        weight: eyeBlinkLeft
"""


def write_tension_rig(folder: Path, normals: np.ndarray, text: str = RIG) -> Path:
    """The rig (``text``) and its files in ``folder``; ``normals`` (N x N x 3) is every
    normal map. Returns the rig's path."""
    write_plane(folder / "head", {"mouthSmile_L": squeeze(START, STOP, RATIO)})
    for name in ("base", "fold"):
        write_normals(folder / f"{name}.png", normals)
    columns = (np.arange(N) + 0.5) / N
    mask = np.tile(((columns > START) & (columns < STOP)).astype(np.float32), (N, 1))
    write_image(folder / "mask.png", mask[..., None], bits=16)
    path = folder / "rig.yaml"
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def smile_weight(smile: np.ndarray) -> np.ndarray:
    """The smile layer's tension weight at mouthSmile_L weights ``smile``, by hand."""
    strip = -np.log(1 - np.asarray(smile, float) * (1 - RATIO))
    return np.minimum(1.0, GAIN * MASK_SHARE * strip)


def write_take(path: Path) -> Path:
    """Keyframes (24 fps) of :data:`SMILE` and :data:`BLINK`, a key at each frame 0..3."""
    lines = ["fps: 24", "channels:"]
    for name, values in (("MouthSmileLeft", SMILE), ("EyeBlinkLeft", BLINK)):
        lines += [f"  {name}:", "    keys:"]
        lines += [f"    - {{frame: {f}, value: {v}}}" for f, v in enumerate(values)]
    path.write_text("\n".join(lines) + "\n")
    return path
