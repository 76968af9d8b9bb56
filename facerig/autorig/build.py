"""``facerig autorig``: a head's regions, masks, drivers and maps fitted and written as a
rig file with its masks (and, where the user gives no wrinkle maps, fold maps synthesised
from the strain) beside it."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from facerig.autorig.choose import choose_maps, detail, read_choices
from facerig.autorig.folds import FoldParams, synthesise
from facerig.autorig.gains import fit_driver, shape_inputs
from facerig.autorig.masks import corner_values, draw_mask, face_raster
from facerig.autorig.regions import FaceStrain, RegionParams, face_strain, find_regions
from facerig.autorig.rigfile import FittedLayer, write_rig
from facerig.autorig.tension import centroid_mask
from facerig.curves.names import canonical_input
from facerig.errors import InputError
from facerig.heads import load_head
from facerig.io.files import ensure_folder
from facerig.io.images import write_image
from facerig.heads.uvraster import UVRaster
from facerig.io.mapfiles import check_same_size, read_normals, write_normals
from facerig.io.writepool import write_pool

__all__ = ["DEFAULT_SIZE", "autorig"]

#: The maps' size where neither a base nor a wrinkle map gives one.
DEFAULT_SIZE = 1024


def _size(size: int | None, base: Path | None, maps: dict[Path, np.ndarray]) -> int:
    """The rig's map size: the base's, else the wrinkle maps', else ``size``; every map
    the user gives must be that size and square."""
    shapes = {path: image.shape for path, image in maps.items()}
    if base is not None:
        shapes = {base: read_normals(base).shape, **shapes}
    if not shapes:
        return size or DEFAULT_SIZE
    first, shape = next(iter(shapes.items()))
    for path, other in shapes.items():
        check_same_size(path, other, str(first), shape)
    if shape[0] != shape[1]:
        raise InputError(f"{first} is {shape[1]}x{shape[0]}; autorig draws square maps")
    if size is not None and size != shape[0]:
        raise InputError(f"--size {size}: the maps given are {shape[0]}x{shape[0]}")
    return shape[0]


def _folds(strain: FaceStrain, raster: UVRaster, shapes: tuple[str, ...], mask: np.ndarray,
           params: FoldParams) -> np.ndarray:
    """The fold map of a region: its strongest input's strain, inside its mask."""
    top = strain.combined(dict.fromkeys(shapes, 1.0))
    compression = raster(corner_values(strain, top.compression * strain.face), corners=True)
    direction = raster(top.direction)
    return synthesise(compression * mask, direction, mask > 0, params)


def autorig(head_path: str | os.PathLike, output: str | os.PathLike, *,
            wrinkles: Sequence[str | os.PathLike] = (), size: int | None = None,
            base: str | os.PathLike | None = None, method: str = "compound",
            choices: str | os.PathLike | None = None, face_materials: Sequence[str] = (),
            regions: RegionParams = RegionParams(), folds: FoldParams = FoldParams(),
            report: Callable[[str], None] | None = None) -> list[FittedLayer]:
    """Fit a rig to the head at ``head_path`` and write it to ``output``, its masks in
    ``<stem>_masks/`` and any maps it makes (a flat base where none is given, fold maps
    where no wrinkle maps are) in ``<stem>_maps/`` beside it. Returns its layers;
    ``report`` receives a line at each step."""
    say = report or (lambda line: None)
    output = Path(output)
    head = load_head(head_path, report=report)
    strain = face_strain(head, tuple(face_materials))
    found = find_regions(strain, regions, report=say)
    if not found:
        raise InputError(f"{head_path}: no shape compresses the face's skin by "
                         f"{regions.min_compression:g} or more; there is nothing to rig")
    say(f"{head_path}: {len(head.shapes)} shapes, {len(found)} regions where they compress "
        f"the skin; fitting drivers and {'choosing' if wrinkles else 'synthesising'} maps")
    inputs = shape_inputs(head.shapes.names)
    maps = {Path(p): read_normals(p) for p in wrinkles}
    size = _size(size, None if base is None else Path(base), maps)
    raster = face_raster(strain, size)
    masks = {r.name: draw_mask(strain, raster, r.mask) for r in found}
    # gains are fitted to the masks as written, read back as tension mode reads them
    found = [replace(r, mask=centroid_mask(head, masks[r.name])) for r in found]
    stem = output.stem
    mask_folder = ensure_folder(output.parent / f"{stem}_masks")
    map_folder = output.parent / f"{stem}_maps"
    if base is None or not maps:
        ensure_folder(map_folder)
    if base is None:
        base = map_folder / "base_normal.png"
        flat = np.zeros((size, size, 3), np.float32)
        flat[..., 2] = 1.0
        write_normals(base, flat)
    if choices is not None and not maps:
        raise InputError(f"--choices {choices}: choices pick among wrinkle maps; give them "
                         f"with --wrinkles")
    picked = read_choices(choices, tuple(masks), tuple(maps)) if choices is not None else {}
    chosen = choose_maps(maps, masks, picked) if maps else {}
    layers, weak = [], []
    with write_pool() as submit:  # each layer's files encoded while the next is fitted
        for region in found:
            driver = fit_driver(strain, region, inputs)
            if driver.compression < regions.min_mean:
                weak.append(f"{region.name} ({driver.compression:.1%})")
                continue
            mask_path = mask_folder / f"{region.name}.png"
            submit(write_image, mask_path, masks[region.name], bits=16)
            if maps:
                normal = chosen[region.name]
                slope = detail(maps[normal], masks[region.name])
                note = ("chosen in the choices file" if region.name in picked else
                        f"most detail under the mask (mean slope {slope:.4f})" if slope > 0
                        else "no map has detail under the mask: the first given; a choices "
                        "file picks another")
            else:
                normal = map_folder / f"{region.name}_normal.png"
                submit(write_normals, normal, _folds(strain, raster, driver.terms[0].shapes,
                                                     masks[region.name], folds))
                note = "folds synthesised from the strain"
            layers.append(FittedLayer(region, driver, normal, mask_path, note))
    if weak:
        say(f"left out, folding under {regions.min_mean:.0%} of their skin's length at full "
            f"strength: {', '.join(weak)}")
    if not layers:
        raise InputError(f"{head_path}: no region is shortened by {regions.min_mean:.0%} or "
                         f"more on average; there is nothing to rig")
    custom = tuple(sorted({t.input for layer in layers for t in layer.driver.terms
                           if canonical_input(t.input) is None}))
    write_rig(output, stem, Path(head_path), Path(base), layers, method=method,
              custom_inputs=custom)
    return layers
