"""The arguments both fused kernels share, built by hand from layers' boxes, mask kinds
and weights (no stack, no packing), with what the reference folds take for the same
layers: whole-map masks, 0 outside each box."""

from __future__ import annotations

import numpy as np

from facerig.engine.regions import TILE


def grid(shape: tuple[int, int]) -> tuple[int, int]:
    """The tile grid's rows and columns over a map of ``shape``."""
    return -(-shape[0] // TILE), -(-shape[1] // TILE)


def schedule(shape, boxes, weights) -> tuple:
    """A Schedule's fields: each tile's active layers (weight not 0) in stack order."""
    rows, cols = grid(shape)
    per_tile = []
    for t in range(rows * cols):
        r0, c0 = (t // cols) * TILE, (t % cols) * TILE
        per_tile.append([l for l, (r, c, bh, bw) in enumerate(boxes)
                         if weights[l] != 0 and r < r0 + TILE and r + bh > r0
                         and c < c0 + TILE and c + bw > c0])
    tiles = np.array([t for t, ls in enumerate(per_tile) if ls], np.int64)
    idle = np.array([t for t, ls in enumerate(per_tile) if not ls], np.int64)
    starts = np.cumsum([0] + [len(per_tile[t]) for t in tiles], dtype=np.int64)
    order = np.array([l for t in tiles for l in per_tile[t]], np.int64)
    return (cols, tiles, idle, starts, order, np.array(boxes, np.int64).reshape(-1, 4),
            np.array(weights, np.float32))


def masks(rng, shape, boxes, kinds) -> tuple[tuple, list[np.ndarray]]:
    """MaskArrays' fields for masks of ``kinds`` ("none", "uint8" or "uint16" codes looked
    up in a table, "float32" weights) on ``boxes``, and each as a whole-map float32 mask."""
    m8, m16, m32 = [np.zeros(1, np.uint8)], [np.zeros(1, np.uint16)], [np.zeros(1, np.float32)]
    tables = [np.zeros(1, np.float32)]
    fills = {1: 1, 2: 1, 3: 1}
    table_fill = 1
    dtypes, mask_offsets, table_offsets, full = [], [], [], []
    for (r, c, bh, bw), kind in zip(boxes, kinds):
        box_weights = np.ones((bh, bw), np.float32)
        table_offsets.append(0)
        mask_offsets.append(0)
        if kind == "none":
            dtypes.append(0)
        elif kind in ("uint8", "uint16"):
            levels = 255 if kind == "uint8" else 65535
            codes = rng.integers(0, levels + 1, (bh, bw)).astype(kind)
            codes.flat[0] = 0
            table = (np.arange(levels + 1) / levels).astype(np.float32)[::-1].copy()
            table[0] = 0  # code 0 weighs 0, the others count down from 1
            box_weights = table[codes]
            code = 1 if kind == "uint8" else 2
            dtypes.append(code)
            mask_offsets[-1] = fills[code]
            fills[code] += codes.size
            (m8 if code == 1 else m16).append(codes.reshape(-1))
            table_offsets[-1] = table_fill
            table_fill += table.size
            tables.append(table)
        else:
            box_weights = rng.uniform(-0.5, 1.5, (bh, bw)).astype(np.float32)
            box_weights.flat[-1] = 0
            dtypes.append(3)
            mask_offsets[-1] = fills[3]
            fills[3] += box_weights.size
            m32.append(box_weights.reshape(-1))
        mask = np.zeros(shape, np.float32)
        mask[r:r + bh, c:c + bw] = box_weights
        full.append(mask)
    arrays = (np.array(dtypes, np.int64), np.array(mask_offsets, np.int64),
              np.concatenate(m8), np.concatenate(m16), np.concatenate(m32),
              np.concatenate(tables), np.array(table_offsets, np.int64))
    return arrays, full
