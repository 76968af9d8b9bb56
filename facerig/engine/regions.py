"""A layer's region: the bounding box of its mask, the mask inside it held compactly, and
the tiles of the map the mask occupies.

A mask is read as float32 0..1 once; it is held as uint8 (or uint16) codes with a table of
the float32 values they stand for, exactly: ``table[codes]`` gives back the values read.
A mask whose values fit neither (a 32-bit float file) is kept as float32, with no table.
Outside the box the mask is 0, so a layer never touches a texel there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TILE", "Region", "empty_region", "region_of", "tile_grid"]

#: Side of the square tiles a map is cut into: a layer skips the tiles its mask leaves empty.
TILE = 64


def tile_grid(shape: tuple[int, int]) -> tuple[int, int]:
    """Rows and columns of tiles that cover a map of ``shape`` (height, width)."""
    return -(-shape[0] // TILE), -(-shape[1] // TILE)


@dataclass(frozen=True, eq=False)
class Region:
    """Where a layer applies: ``rows`` x ``cols`` of the map, its mask there, its tiles.

    ``codes`` is None for a layer without a mask: it applies over the whole map; ``table``
    is None where ``codes`` holds the float32 mask itself.
    ``tiles`` (tile rows x tile columns of the whole map) is True where the mask is > 0.
    """

    rows: slice
    cols: slice
    codes: np.ndarray | None
    table: np.ndarray | None
    tiles: np.ndarray

    @property
    def empty(self) -> bool:
        """True when the mask is 0 everywhere: the layer changes nothing at any weight."""
        return self.rows.start == self.rows.stop

    @property
    def shape(self) -> tuple[int, int]:
        """Height and width of the box."""
        return self.rows.stop - self.rows.start, self.cols.stop - self.cols.start

    def mask(self) -> np.ndarray | None:
        """The mask inside the box as float32 (None: no mask, 1 everywhere)."""
        if self.codes is None or self.table is None:
            return self.codes
        return self.table[self.codes]

    @property
    def nbytes(self) -> int:
        """Bytes the region holds."""
        held = self.tiles.nbytes
        if self.codes is not None:
            held += self.codes.nbytes + (0 if self.table is None else self.table.nbytes)
        return held


def _compact(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """``(codes, table)`` with ``table[codes] == mask``: 8 bits where they hold it, else 16;
    ``(mask, None)`` where neither does."""
    for levels, dtype in ((255, np.uint8), (65535, np.uint16)):
        codes = np.rint(mask * np.float32(levels)).astype(dtype)
        table = np.zeros(levels + 1, dtype=np.float32)
        table[codes] = mask  # the values read, so the table is exact where the codes are
        if np.array_equal(table[codes], mask):
            return codes, table
    return mask, None


def empty_region(shape: tuple[int, int]) -> Region:
    """The region of a mask 0 everywhere on a map of ``shape``: no box, no tile."""
    return Region(slice(0, 0), slice(0, 0), None, None, np.zeros(tile_grid(shape), dtype=bool))


def region_of(mask: np.ndarray | None, shape: tuple[int, int]) -> Region:
    """The region of a float32 HxW ``mask`` (values 0..1) on a map of ``shape``."""
    grid = tile_grid(shape)
    if mask is None:
        return Region(slice(0, shape[0]), slice(0, shape[1]), None, None,
                      np.ones(grid, dtype=bool))
    inside = mask > 0
    rows = np.flatnonzero(inside.any(axis=1))
    if rows.size == 0:
        return empty_region(shape)
    cols = np.flatnonzero(inside[rows[0]:rows[-1] + 1].any(axis=0))
    box = slice(int(rows[0]), int(rows[-1]) + 1), slice(int(cols[0]), int(cols[-1]) + 1)
    padded = np.zeros((grid[0] * TILE, grid[1] * TILE), dtype=bool)
    padded[: shape[0], : shape[1]] = inside
    tiles = padded.reshape(grid[0], TILE, grid[1], TILE).any(axis=(1, 3))
    codes, table = _compact(np.ascontiguousarray(mask[box]))
    return Region(box[0], box[1], codes, table, tiles)
