"""A head's blendshape strain drawn into its UV space: per shape, compression, stretch and
the direction folds run across, at a UDIM tile's texel centres with seams padded, and
written as 16-bit PNG or float EXR maps with a JSON sidecar
(docs/conventions.md, "Surface strain"; docs/strain.md).

Which triangles a tile's maps show: the tile's UVs of the material that covers most of
its texels, and of each other material there whose UVs share no texel centre with those
already drawn (a face split into skin and lips is one texture; ICT-FaceKit's eyeballs,
laid over its face's tile, are textures of their own and are left out, named).
Triangles of one drawn material that overlap in UV make those texels ambiguous: the
maps are written, the lowest-numbered triangle keeping each texel, and the overlap is
reported with the triangles' numbers, a warning rather than an error because mirrored
or stacked UV shells are a layout choice the user may have made on purpose.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from facerig.errors import InputError, did_you_mean
from facerig.heads.head import Head
from facerig.heads.materials import udim_tiles
from facerig.heads.strain import Strain, StrainPlan
from facerig.heads.uvraster import UVRaster, texel_triangles, tile_origin

__all__ = ["PNG_SCALE", "EXAMPLES", "ShapeMaps", "HeadStrainMaps", "direction_code",
           "thumbnail", "WrittenMaps", "write_strain_maps"]

#: PNG codes are ``min(1, value / PNG_SCALE)`` of 65535: full scale is a log strain of 2
#: (stretched 7.4 times, or shortened to 13.5 %; past it only creased mouth corners and
#: lid margins go), a 16-bit step 3e-5.
PNG_SCALE = 2.0
#: How many triangle numbers a message names as examples.
EXAMPLES = 5
FORMATS = ("png", "exr")


def _examples(indices: np.ndarray) -> str:
    """``count (e.g. 3, 17, 40, ...)``: a few triangle numbers for a message."""
    shown = ", ".join(str(i) for i in indices[:EXAMPLES])
    return f"{len(indices):,} (e.g. {shown}{', ...' if len(indices) > EXAMPLES else ''})"


@dataclass(frozen=True)
class ShapeMaps:
    """One shape's maps (H x W float32; ``direction`` H x W x 2, the unit UV direction
    folds run across, sign chosen ``u > 0``, 0 where no triangle is) and what its
    triangles held: ``degenerate`` triangles skipped (neutral or shape), ``flipped`` the
    head's numbers of those it turned over."""

    name: str
    compression: np.ndarray
    stretch: np.ndarray
    direction: np.ndarray
    degenerate: int
    flipped: np.ndarray


@dataclass
class HeadStrainMaps:
    """A head's strain maps for one tile and size: the drawing set up once (which
    triangles, their rest frames, their texels), each shape then a few gathers
    (:meth:`shape`). ``triangles`` are the head's triangle numbers drawn (``uv_faces``
    their corners' UVs, ``plan`` their :class:`~facerig.heads.strain.StrainPlan`),
    ``materials`` the materials they come from, ``left_out`` those in the tile left out,
    ``overlapping`` the head's numbers of drawn triangles whose UVs overlap and
    ``rest_degenerate`` how many drawn triangles are degenerate in the neutral."""

    head: Head
    size: int | tuple[int, int] = 1024
    tile: int = 1001
    materials: Sequence[str] | None = None
    pad: float = 4
    triangles: np.ndarray = field(init=False)
    left_out: tuple[str, ...] = field(init=False)
    raster: UVRaster = field(init=False)
    plan: StrainPlan = field(init=False)
    uv_faces: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        head = self.head
        if not len(head.faces):
            raise InputError(f"{head.source}: the head has no triangles")
        uv_faces = head.uv[head.faces]
        self.triangles, self.materials, self.left_out = _choose(head, uv_faces, self.size,
                                                                self.tile, self.materials)
        faces = head.vertex_source[head.faces[self.triangles]]
        self.uv_faces = uv_faces[self.triangles]
        self.plan = StrainPlan(head.positions, faces, self.uv_faces)
        if not self.plan.rest_valid.any():
            raise InputError(f"{head.source}: none of the {len(self.triangles):,} triangles "
                             f"in tile {self.tile} has an area in both 3D and UV; the head "
                             f"needs a UV layout (export it with UVs)")
        self.raster = UVRaster(self.uv_faces, self.size, self.tile, pad=self.pad)
        self.overlapping = self.triangles[self.raster.overlapping]
        self.rest_degenerate = int(np.count_nonzero(~self.plan.rest_valid))

    def strain(self, name: str) -> Strain:
        """The strain of shape ``name`` at full weight on the drawn triangles, from the
        neutral and the shape's deltas in float64."""
        index = self.head.shape_index(name)
        vertices = self.head.positions.astype(np.float64)
        vertices[self.head.shapes.indices[index]] += self.head.shapes.deltas[index]
        return self.plan(vertices)

    def shape(self, name: str) -> ShapeMaps:
        """Shape ``name``'s maps."""
        strain = self.strain(name)
        drawn = self.raster(np.column_stack([strain.compression, strain.stretch,
                                             strain.direction]).astype(np.float32))
        return ShapeMaps(name, drawn[..., 0], drawn[..., 1], drawn[..., 2:], strain.degenerate,
                         self.triangles[strain.flipped])

    def __iter__(self) -> Iterator[ShapeMaps]:
        return (self.shape(name) for name in self.head.shapes.names)


def _choose(head: Head, uv_faces: np.ndarray, size: int | tuple[int, int], tile: int,
            materials: Sequence[str] | None) -> tuple[np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """The triangles to draw in ``tile`` (see the module's rule), their materials and
    the tile's materials left out."""
    tile_origin(tile)
    tiles = udim_tiles(uv_faces)
    here = tiles == tile
    if not here.any():
        found = ", ".join(str(t) for t in np.unique(tiles)[:10])
        raise InputError(f"{head.source}: no triangle's UVs lie in tile {tile} (they lie in "
                         f"{found}); choose one with --tile")
    present = [m for m in range(len(head.materials)) if (here & (head.face_material == m)).any()]
    if materials is not None:
        chosen = []
        for name in materials:
            if name not in head.materials:
                hint = did_you_mean(name, head.materials)
                raise InputError(f"{head.source}: no material named {name!r} (it has "
                                 f"{', '.join(head.materials)}){hint}")
            if head.materials.index(name) not in present:
                raise InputError(f"{head.source}: material {name!r} has no UVs in tile {tile}")
            chosen.append(head.materials.index(name))
    else:
        cover = {m: texel_triangles(uv_faces[here & (head.face_material == m)], size, tile)[0]
                 >= 0 for m in present}
        chosen, covered = [], np.zeros_like(next(iter(cover.values())))
        for m in sorted(present, key=lambda m: -np.count_nonzero(cover[m])):
            if not chosen or not (covered & cover[m]).any():
                chosen.append(m)
                covered |= cover[m]
    triangles = np.flatnonzero(here & np.isin(head.face_material, chosen))
    left_out = tuple(head.materials[m] for m in present if m not in chosen)
    return triangles, tuple(head.materials[m] for m in chosen), left_out


def direction_code(direction: np.ndarray) -> np.ndarray:
    """The direction map as stored: the doubled angle ``(cos 2t, sin 2t, 0)`` of each unit
    direction ``(cos t, sin t)`` (H x W x 3, signed), which is the same for a direction
    and its opposite, so filtering and mips average orientations without a jump where
    the sign convention flips; 0 where there is no direction. ``t = atan2(y, x) / 2``."""
    u, v = direction[..., 0], direction[..., 1]
    return np.stack([u * u - v * v, 2 * u * v, np.zeros_like(u)], axis=-1)


@dataclass(frozen=True)
class WrittenMaps:
    """What :func:`write_strain_maps` wrote: the ``files``, the sidecar's ``record``, and
    each shape's compression reduced to at most ``side`` texels a side
    (:func:`thumbnail`), for a contact sheet."""

    files: list[Path]
    record: dict
    thumbnails: dict[str, np.ndarray]


def _file(folder: Path, name: str, kind: str, tile: int, fmt: str) -> Path:
    return folder / f"{name}_{kind}.{tile}.{fmt}"


def write_strain_maps(maps: HeadStrainMaps, folder: str | os.PathLike, *, fmt: str = "png",
                      shapes: Sequence[str] | None = None, side: int = 256,
                      report: Callable[[str], None] | None = None,
                      threads: int | None = None) -> WrittenMaps:
    """Write each shape's ``NAME_compression``, ``NAME_stretch`` and ``NAME_direction``
    maps (``.TILE.png`` 16-bit or ``.TILE.exr`` float) and ``strain.TILE.json`` into
    ``folder``. PNG compression and stretch are ``value / PNG_SCALE`` (clipped at 1, the
    clipped texels counted in the sidecar); directions are :func:`direction_code`,
    encoded ``0.5 + 0.5 c`` in PNG. ``report`` gets each warning (overlapping UVs,
    flipped and degenerate triangles); ``side`` sizes the thumbnails returned. The files
    are encoded on ``threads`` threads (:func:`~facerig.io.writepool.write_pool`) while the
    next shapes are drawn."""
    from facerig.io.files import ensure_folder, write_text
    from facerig.io.images import write_image
    from facerig.io.writepool import write_pool

    if fmt not in FORMATS:
        raise InputError(f"format {fmt!r}: expected one of {', '.join(FORMATS)}")
    head, tile = maps.head, maps.tile
    names = list(head.shapes.names if shapes is None else shapes)
    if not names:
        raise InputError(f"{head.source}: the head has no blendshapes to measure")
    for name in names:
        head.shape_index(name)
    say = report or (lambda line: None)
    if len(maps.overlapping):
        say(f"warning: {head.source}: {_examples(maps.overlapping)} triangles overlap in UV "
            f"tile {tile}; where they do, the lowest-numbered triangle's strain is drawn")
    if maps.left_out:
        say(f"{head.source}: tile {tile} draws {', '.join(maps.materials)}; left out, as "
            f"their UVs lie over those: {', '.join(maps.left_out)}")
    if maps.rest_degenerate:
        say(f"{head.source}: {maps.rest_degenerate:,} triangles degenerate in the neutral "
            f"(no area in 3D or UV) skipped, counted as no strain")
    folder = ensure_folder(folder)
    coverage = maps.raster.coverage
    record = {"head": str(head.source), "tile": tile, "size": list(maps.raster.shape),
              "pad": maps.pad, "materials": list(maps.materials), "left_out": list(maps.left_out),
              "coverage": float(coverage.mean()),
              "png_scale": PNG_SCALE, "degenerate_in_neutral": maps.rest_degenerate,
              "overlapping": {"count": len(maps.overlapping),
                              "examples": maps.overlapping[:EXAMPLES].tolist()},
              "shapes": {}}
    with write_pool(threads) as submit:
        writes, thumbnails = [], {}
        for name in names:
            shape = maps.shape(name)
            record["shapes"][name] = _shape_entry(shape, coverage, maps.rest_degenerate, fmt, say)
            for kind, pixels in _layers(shape, fmt).items():
                writes.append(submit(write_image, _file(folder, name, kind, tile, fmt), pixels,
                                     bits="32" if fmt == "exr" else "16"))
            thumbnails[name] = thumbnail(shape.compression, side)
    written = [write.result() for write in writes]
    sidecar = folder / f"strain.{tile}.json"
    written.append(write_text(sidecar, json.dumps(record, indent=1) + "\n"))
    return WrittenMaps(written, record, thumbnails)


def _shape_entry(shape: ShapeMaps, coverage: np.ndarray, rest_degenerate: int, fmt: str,
                 say: Callable[[str], None]) -> dict:
    """The sidecar's entry for one shape; its warnings told to ``say``."""
    entry = _summary(shape, coverage)
    if len(shape.flipped):
        say(f"warning: {shape.name}: turns over {_examples(shape.flipped)} triangles")
    extra = shape.degenerate - rest_degenerate
    if extra:
        say(f"{shape.name}: {extra:,} degenerate triangles skipped (counted as no strain)")
    if fmt == "png":
        entry["clipped"] = {kind: int(np.count_nonzero(getattr(shape, kind) > PNG_SCALE))
                            for kind in ("compression", "stretch")}
    return entry


def _layers(shape: ShapeMaps, fmt: str) -> dict[str, np.ndarray]:
    """The three maps of one shape as ``fmt`` stores them."""
    direction = direction_code(shape.direction)
    if fmt == "png":
        return {"compression": np.minimum(shape.compression / PNG_SCALE, 1),
                "stretch": np.minimum(shape.stretch / PNG_SCALE, 1),
                "direction": 0.5 + 0.5 * direction}
    return {"compression": shape.compression, "stretch": shape.stretch,
            "direction": direction}


def _summary(shape: ShapeMaps, coverage: np.ndarray) -> dict:
    covered = shape.compression[coverage]
    return {"max_compression": float(shape.compression.max(initial=0)),
            "mean_compression": float(covered.mean()) if covered.size else 0.0,
            "max_stretch": float(shape.stretch.max(initial=0)),
            "degenerate": shape.degenerate, "flipped": len(shape.flipped),
            "flipped_examples": shape.flipped[:EXAMPLES].tolist()}


def thumbnail(image: np.ndarray, side: int) -> np.ndarray:
    """``image`` averaged over square blocks to at most ``side`` texels a side."""
    step = max(1, -(-max(image.shape) // side))
    height, width = image.shape[0] // step * step, image.shape[1] // step * step
    return image[:height, :width].reshape(height // step, step, width // step, step).mean((1, 3))
