"""The files a rig names: checking them all, and compounding the normal map of a pose.

:func:`check_files` reads every map and mask a rig names (so "readable" means the pixels
decode, not only the header) and reports, at the line and column where the file is named,
a file that is missing or unreadable, a normal map that does not decode, a mask channel
the file lacks, and a size that differs from the base normal map.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from facerig.blend import blend_stack
from facerig.drivers import Mark
from facerig.errors import InputError
from facerig.imageio import read_image
from facerig.mapfiles import CHANNEL_NAMES, read_mask, read_normals
from facerig.rig import Asset, Problem, Rig, load_rig

__all__ = ["check_files", "validate_rig", "pose_normals"]


def _size(shape: tuple[int, ...]) -> str:
    return f"{shape[1]}x{shape[0]}"


def check_files(rig: Rig) -> list[Problem]:
    """Every problem with the files ``rig`` names, each placed where the file is named."""
    problems: list[Problem] = []
    read: dict[tuple[Path, bool], tuple[int, ...] | str] = {}  # a shape, or why it failed

    def report(mark: Mark | None, message: str) -> None:
        line, column = (mark.line, mark.column) if mark else (1, 1)
        problems.append(Problem(rig.path, line, column, message))

    def shape_of(asset: Asset, normal: bool) -> tuple[int, ...] | str:
        key = (asset.path, normal)
        if key not in read:
            try:
                if normal:
                    read[key] = read_normals(asset.path, convention=rig.convention).shape
                else:
                    read[key] = read_image(asset.path).shape
            except InputError as exc:
                read[key] = str(exc)
        return read[key]

    reference = rig.base.get("normal")
    expected = shape_of(reference, True) if reference else None
    for what, kind, asset in rig.assets():
        shape = shape_of(asset, kind == "normal")
        if isinstance(shape, str):
            report(asset.mark, shape)
        elif isinstance(expected, tuple) and shape[:2] != expected[:2]:
            report(asset.mark, f"{what} {asset.path} is {_size(shape)} but the base normal map "
                               f"{reference.path} is {_size(expected)}")
    for layer in rig.layers:
        mask = layer.mask
        shape = None if mask is None else read[(mask.file.path, False)]
        if isinstance(shape, tuple) and mask.index >= shape[2]:
            names = ", ".join(CHANNEL_NAMES[: shape[2]]) if shape[2] <= 4 else f"0..{shape[2] - 1}"
            report(mask.channel_mark, f"layer {layer.name!r} mask channel {mask.channel!r} does "
                                      f"not exist: {mask.file.path} has {shape[2]} ({names})")
    return problems


def validate_rig(path: str | os.PathLike) -> Rig:
    """Load a rig and check every file it names; one error lists every problem found."""
    return load_rig(path, check=check_files)


def pose_normals(rig: Rig, pose: str, *, repair: bool = False) -> np.ndarray:
    """The compounded normal map of a named pose: the base with each layer over it, in stack
    order, weighted by the pose's layer weight times the layer's mask, with the rig's method.
    """
    weights = rig.pose_weights(pose)
    if "normal" not in rig.base:
        raise InputError(f"{rig.path}: the base has no normal map")
    base_path = rig.base["normal"].path
    base = read_normals(base_path, convention=rig.convention, repair=repair)
    layers, masks, used = [], [], []
    for layer in rig.layers:
        weight = weights[layer.name]
        if weight == 0:  # a zero weight changes nothing, whichever method: skip the reads
            continue
        normal = read_normals(layer.maps["normal"].path, convention=rig.convention, repair=repair)
        mask = None if layer.mask is None else read_mask(layer.mask.file.path, layer.mask.channel)
        read = [(layer.maps["normal"].path, normal)]
        if mask is not None:
            read.append((layer.mask.file.path, mask))
        for path, pixels in read:
            if pixels.shape[:2] != base.shape[:2]:
                raise InputError(f"{path} is {_size(pixels.shape)} but the base normal map "
                                 f"{base_path} is {_size(base.shape)}")
        layers.append(normal)
        masks.append(mask)
        used.append(weight)
    return blend_stack(base, layers, rig.method, weights=used, masks=masks)
