"""The files a rig names: checking them all, and compounding the normal maps of its poses.

:func:`check_files` reads every map and mask a rig names (so "readable" means the pixels
decode, not only the header) and reports, at the line and column where the file is named,
a file that is missing or unreadable, a normal map that does not decode, a mask channel
the file lacks, and a size that differs from the base normal map.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from facerig.maps.blend import blend_stack
from facerig.rig.drivers import Mark
from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.io.mapfiles import check_same_size, read_mask, read_normals
from facerig.maps.channels import channel_list
from facerig.rig.parse import Asset, Layer, Problem, Rig, load_rig

__all__ = ["check_files", "validate_rig", "poses_normals", "pose_normals"]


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
            report(mask.channel_mark, f"layer {layer.name!r} mask channel {mask.channel!r} does "
                                      f"not exist: {mask.file.path} has {shape[2]} "
                                      f"({channel_list(shape[2])})")
    return problems


def validate_rig(path: str | os.PathLike) -> Rig:
    """Load a rig and check every file it names; one error lists every problem found."""
    return load_rig(path, check=check_files)


def poses_normals(
    rig: Rig, poses: Sequence[str], *, repair: bool = False
) -> dict[str, np.ndarray]:
    """The compounded normal map of each named pose: the base with each layer over it, in
    stack order, weighted by the pose's layer weight times the layer's mask, with the rig's
    method. Every map is read once, however many poses use it."""
    weights = {pose: rig.pose_weights(pose) for pose in poses}
    if "normal" not in rig.base:
        raise InputError(f"{rig.path}: the base has no normal map")
    base_path = rig.base["normal"].path
    base = read_normals(base_path, convention=rig.convention, repair=repair)
    reference = f"the base normal map {base_path}"
    read: dict[str, tuple[np.ndarray, np.ndarray | None]] = {}

    def layer_maps(layer: Layer) -> tuple[np.ndarray, np.ndarray | None]:
        if layer.name not in read:
            path = layer.maps["normal"].path
            normal = read_normals(path, convention=rig.convention, repair=repair)
            check_same_size(path, normal, reference, base.shape)
            mask = None
            if layer.mask is not None:
                mask = read_mask(layer.mask.file.path, layer.mask.channel)
                check_same_size(layer.mask.file.path, mask, reference, base.shape)
            read[layer.name] = (normal, mask)
        return read[layer.name]

    composites = {}
    for pose, pose_weights in weights.items():
        # a zero weight changes nothing, whichever method: such layers are not even read
        used = [layer for layer in rig.layers if pose_weights[layer.name] != 0]
        maps = [layer_maps(layer) for layer in used]
        composites[pose] = blend_stack(
            base, [normal for normal, _ in maps], rig.method,
            weights=[pose_weights[layer.name] for layer in used],
            masks=[mask for _, mask in maps],
        )
    return composites


def pose_normals(rig: Rig, pose: str, *, repair: bool = False) -> np.ndarray:
    """The compounded normal map of one named pose (see :func:`poses_normals`)."""
    return poses_normals(rig, [pose], repair=repair)[pose]
