"""Which of the user's wrinkle maps each layer wears: the one with the most detail inside
the layer's mask, unless a small YAML file of choices says otherwise.

Detail is the mask-weighted mean slope magnitude of the decoded map,
``sqrt(h_u^2 + h_v^2)`` with ``h_u = -x / z`` and ``h_v = -y / z`` (docs/conventions.md,
"Slopes"): a flat map has none, a map whose folds lie inside the region the most. A
choices file maps layer names to maps, each given as a path (relative to the file) or as
the file name of one of the maps::

    mouthSmile_fold_L: wm3_normal.png
    browInnerUp_fold: ../maps/wm1_normal.png
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from yaml.nodes import MappingNode, ScalarNode

from facerig.errors import InputError
from facerig.io.files import read_bytes
from facerig.io.yamltree import compose
from facerig.maps.normals import slopes

__all__ = ["detail", "choose_maps", "read_choices"]


def detail(normals: np.ndarray, mask: np.ndarray) -> float:
    """The mask-weighted mean slope magnitude of decoded ``normals`` (HxWx3)."""
    h_u, h_v = slopes(normals)
    total = float(mask.sum())
    return float((np.hypot(h_u, h_v) * mask).sum() / total) if total > 0 else 0.0


def choose_maps(maps: Mapping[Path, np.ndarray], masks: Mapping[str, np.ndarray],
                choices: Mapping[str, Path] | None = None) -> dict[str, Path]:
    """Each layer's map (by its path): the one of ``maps`` with the most :func:`detail`
    under the layer's mask, or the one ``choices`` names."""
    choices = choices or {}
    chosen = {}
    for layer, mask in masks.items():
        if layer in choices:
            chosen[layer] = choices[layer]
        else:
            chosen[layer] = max(maps, key=lambda path: detail(maps[path], mask))
    return chosen


def read_choices(path: str | os.PathLike, layers: tuple[str, ...],
                 maps: tuple[Path, ...]) -> dict[str, Path]:
    """A choices file: layer name -> map. Each layer must be one the rig has and each map
    one of ``maps``, named by its path relative to the file or by its file name."""
    path = Path(path)
    root = compose(read_bytes(path, "choices file").decode("utf-8", "replace"), path)
    pairs = root.value if isinstance(root, MappingNode) else None
    if pairs is None or not all(isinstance(k, ScalarNode) and isinstance(v, ScalarNode)
                                for k, v in pairs):
        raise InputError(f"{path}: expected a mapping of layer names to wrinkle maps")
    by_name = {p.name: p for p in maps}
    by_path = {p.resolve(): p for p in maps}
    chosen = {}
    for key, value in pairs:
        layer, name = str(key.value), str(value.value)
        line = f"{path}:{key.start_mark.line + 1}"
        if layer not in layers:
            raise InputError(f"{line}: no layer {layer!r}; the rig's layers are "
                             f"{', '.join(layers)}")
        found = by_path.get((path.parent / name).resolve()) or by_name.get(name)
        if found is None:
            raise InputError(f"{line}: {name!r} is none of the wrinkle maps given "
                             f"({', '.join(p.name for p in maps)})")
        chosen[layer] = found
    return chosen
