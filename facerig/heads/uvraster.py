"""Per-triangle values drawn into a head's UV space: which triangle covers each texel
centre of a UDIM tile, the centre's barycentric coordinates in it, and the seam padding
that keeps mips and filtering from bleeding the empty texels around a UV island into it.

Texel (row ``r``, column ``c``) of an H x W image of tile ``t`` has its centre at
``u = tile_u + (c + 0.5) / W``, ``v = tile_v + 1 - (r + 0.5) / H`` (rows grow downward,
v up), where ``t = 1001 + tile_u + 10 tile_v`` (docs/conventions.md, "Surface strain").
A centre on an edge two triangles share goes to exactly one of them (the top-left rule);
where UV islands overlap, the lowest-numbered triangle keeps the texel and
:attr:`UVRaster.overlapping` names the triangles involved. Coverage is computed once per
layout and size (:class:`UVRaster`), so each of a head's shapes is only a gather.
"""

from __future__ import annotations

import numpy as np

from facerig.errors import InputError

__all__ = ["MAX_SIDE", "UVRaster", "texel_triangles", "rasterise", "pad_seams", "tile_origin"]


def tile_origin(tile: int) -> tuple[int, int]:
    """The UV of a UDIM tile's lower-left corner (1001 is (0, 0), 1012 is (1, 1))."""
    if not isinstance(tile, (int, np.integer)) or not 1001 <= tile <= 1999:
        raise InputError(f"tile {tile!r}: expected a UDIM tile number, 1001 to 1999")
    return (tile - 1001) % 10, (tile - 1001) // 10


#: The largest side drawn: a 16K map, as the image reader's limit.
MAX_SIDE = 16384


def _shape(size: int | tuple[int, int]) -> tuple[int, int]:
    height, width = (size, size) if np.ndim(size) == 0 else tuple(size)
    if not (int(height) == height and int(width) == width
            and 1 <= height <= MAX_SIDE and 1 <= width <= MAX_SIDE):
        raise InputError(f"size {size!r}: expected a texel count 1 to {MAX_SIDE}, or "
                         f"(height, width)")
    return int(height), int(width)


def _corners(uv_faces: np.ndarray, shape: tuple[int, int], tile: int) -> np.ndarray:
    """Each corner's (column, row) in texel units, texel centres at integers."""
    uv = np.asarray(uv_faces, np.float64)
    if uv.ndim != 3 or uv.shape[1:] != (3, 2):
        raise InputError(f"expected Fx3x2 corner UVs, got shape {uv.shape}")
    tile_u, tile_v = tile_origin(tile)
    height, width = shape
    return np.stack([(uv[..., 0] - tile_u) * width - 0.5,
                     (tile_v + 1 - uv[..., 1]) * height - 0.5], axis=-1)


def _cover(uv_faces: np.ndarray, size: int | tuple[int, int], tile: int
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from facerig.heads.uvraster_kernel import cover

    shape = _shape(size)
    corners = np.ascontiguousarray(_corners(uv_faces, shape, tile))
    triangle = np.full(shape, -1, np.int32)
    other = np.full(shape, -1, np.int32)
    barycentric = np.zeros((*shape, 3), np.float32)
    cover(corners, triangle, barycentric, other)
    return triangle, barycentric, other


def texel_triangles(uv_faces: np.ndarray, size: int | tuple[int, int], tile: int = 1001
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Which triangle covers each texel centre of tile ``tile`` (H x W int32, -1 none)
    and the centre's barycentric coordinates in it (H x W x 3 float32, 0 where none).
    ``uv_faces`` is Fx3x2 (each corner's UV); ``size`` a side or (height, width)."""
    triangle, barycentric, _ = _cover(uv_faces, size, tile)
    return triangle, barycentric


def _nearest(coverage: np.ndarray, texels: float) -> np.ndarray:
    """Per texel, the flat index of the texel whose value it takes: itself where covered,
    the nearest covered texel within ``texels`` (Euclidean, in texels), else -1."""
    from scipy.ndimage import distance_transform_edt

    coverage = np.asarray(coverage, bool)
    flat = np.arange(coverage.size).reshape(coverage.shape)
    source = np.where(coverage, flat, -1)
    if texels <= 0 or not coverage.any() or coverage.all():
        return source
    distance, (rows, cols) = distance_transform_edt(~coverage, return_indices=True)
    near = ~coverage & (distance <= texels)
    source[near] = rows[near] * coverage.shape[1] + cols[near]
    return source


def _gather(image: np.ndarray, source: np.ndarray) -> np.ndarray:
    flat = image.reshape(source.size, *image.shape[2:])
    out = flat[np.maximum(source, 0).reshape(-1)]
    out[source.reshape(-1) < 0] = 0
    return out.reshape(image.shape)


def pad_seams(image: np.ndarray, coverage: np.ndarray, texels: float) -> np.ndarray:
    """``image`` (H x W or H x W x C) with each uncovered texel within ``texels`` of a
    covered one given the nearest covered texel's value and the rest set to 0."""
    image = np.asarray(image)
    if image.shape[:2] != np.shape(coverage):
        raise InputError(f"an image of {image.shape[:2]} texels with a coverage of "
                         f"{np.shape(coverage)}")
    return _gather(image, _nearest(coverage, texels))


class UVRaster:
    """One UV layout's coverage of one tile at one size, padded by ``pad`` texels, ready
    to draw any number of per-triangle value sets (:meth:`__call__`).

    ``triangle`` (H x W int32, -1 none) and ``barycentric`` (H x W x 3 float32) are
    :func:`texel_triangles`'; ``coverage`` is ``triangle >= 0``; ``overlapping`` lists
    (sorted) every triangle that covers a texel centre another triangle also covers.
    """

    def __init__(self, uv_faces: np.ndarray, size: int | tuple[int, int], tile: int = 1001,
                 *, pad: float = 4):
        self.triangle, self.barycentric, other = _cover(uv_faces, size, tile)
        self.face_count = len(uv_faces)
        self.coverage = self.triangle >= 0
        shared = other >= 0
        self.overlapping = np.union1d(self.triangle[shared], other[shared]).astype(np.int64)
        source = _nearest(self.coverage, pad)
        drawn = np.where(source >= 0, self.triangle.reshape(-1)[source], -1)
        self._empty = drawn < 0  # neither covered nor padded
        self._index = np.maximum(drawn, 0)  # the triangle each texel takes its value from
        self._barycentric = _gather(self.barycentric, source)

    @property
    def shape(self) -> tuple[int, int]:
        return self.triangle.shape

    def __call__(self, values: np.ndarray, *, corners: bool = False) -> np.ndarray:
        """``values`` drawn: (F,) or (F, C) per triangle, flat, or with ``corners``
        (F, 3) or (F, 3, C) per corner, interpolated barycentrically. Returns float32,
        H x W for one value per triangle (or corner), H x W x C otherwise; 0 outside
        the covered and padded texels."""
        values = np.asarray(values)
        lead = (self.face_count, 3) if corners else (self.face_count,)
        if values.shape[:len(lead)] != lead or values.ndim > len(lead) + 1:
            form = "(F, 3) or (F, 3, C)" if corners else "(F,) or (F, C)"
            raise InputError(f"values of shape {values.shape} for {self.face_count} "
                             f"triangles: expected {form}")
        index = self._index
        if corners:
            picked = values[index].astype(np.float32)  # H x W x 3 [x C]
            weights = self._barycentric if values.ndim == 2 else self._barycentric[..., None]
            image = np.sum(picked * weights, axis=2)
        else:
            image = values[index].astype(np.float32)
        image[self._empty] = 0
        return image


def rasterise(uv_faces: np.ndarray, values: np.ndarray, size: int | tuple[int, int],
              tile: int = 1001, *, pad: float = 4, corners: bool = False
              ) -> tuple[np.ndarray, np.ndarray]:
    """``values`` (see :meth:`UVRaster.__call__`) drawn into tile ``tile`` at ``size``,
    and the coverage (H x W bool, True where a triangle covers the texel centre). Texels
    outside every triangle but within ``pad`` texels of a covered one take the nearest
    covered value; the rest are 0. Drawing many value sets over one layout: use
    :class:`UVRaster` once."""
    raster = UVRaster(uv_faces, size, tile, pad=pad)
    return raster(values, corners=corners), raster.coverage
