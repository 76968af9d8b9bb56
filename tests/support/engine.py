"""Stacks to composite: random tilted normals, masks on a file's grid of codes, colour
stacks, and a rig of two layers over normal, albedo and cavity maps."""

from __future__ import annotations

import numpy as np

from facerig.engine import LayerStack
from facerig.maps.normals import normalize


def tilted(rng: np.random.Generator, shape: tuple[int, int], spread: float) -> np.ndarray:
    """Random unit normals, z well above the horizon."""
    v = np.empty((*shape, 3), dtype=np.float32)
    v[..., :2] = rng.uniform(-spread, spread, (*shape, 2))
    v[..., 2] = 1.0
    return normalize(v)


def boxed_mask(rng: np.random.Generator, shape: tuple[int, int], levels: int) -> np.ndarray:
    """A mask on the grid of ``levels`` codes (as an 8- or 16-bit file holds), non-zero in a
    random box, with zeros sprinkled inside."""
    mask = np.zeros(shape, dtype=np.float32)
    r0, c0 = rng.integers(0, shape[0]), rng.integers(0, shape[1])
    r1, c1 = rng.integers(r0, shape[0]) + 1, rng.integers(c0, shape[1]) + 1
    values = rng.integers(0, levels + 1, (r1 - r0, c1 - c0)) / np.float32(levels)
    mask[r0:r1, c0:c1] = values.astype(np.float32)
    return mask


def colour_stack(base: np.ndarray, kind: str, maps: list[np.ndarray | None], modes: list[str],
                 masks: list[np.ndarray | None]) -> LayerStack:
    """A compound stack with flat normals whose layers carry ``kind`` maps (None: none)."""
    flat = np.zeros((*base.shape[:2], 3), np.float32)
    flat[..., 2] = 1
    return LayerStack.from_maps(flat, [flat] * len(maps), method="compound", masks=masks,
                                colour={kind: (base, maps)}, modes={kind: modes})


#: A rig of two layers over normal, albedo and cavity maps, whose files tests/engine's
#: ``rig_folder`` writes; each test fills in ``{method}`` and the furrow's cavity ``{mode}``.
RIG = """
method: {method}
base: {{normal: base.png, albedo: skin.png, cavity: cavity.png}}
layers:
  - name: raise
    maps: {{normal: raise.png, albedo: raise_albedo.png}}
    mask: masks.png:G
    weight: browInnerUp
  - name: furrow
    maps: {{normal: furrow.png, cavity: furrow_cavity.png}}
    mask: {{file: masks.png, channel: B}}
    modes: {{cavity: {mode}}}
    weight: browDownLeft
poses:
  both: {{browInnerUp: 0.5, browDownLeft: 0.75}}
"""
