"""Which layers form each wrinkle group and which packed texture channel holds each mask.

A group is the set of layers one wrinkle map serves at run time (MetaHuman's ``wm1``,
``wm2``, ``wm3``); ``by_map`` makes one group per distinct normal map, named after the
map's file stem less a trailing ``_normal``. Masks pack four to an RGBA texture: ``auto``
packs every distinct mask in stack order, four at a time (``masks1``, ``masks2``, ...);
``by_group`` packs each group's masks into textures of their own (``wm1_1``, ``wm1_2``, ...),
and a mask that layers of several groups share (MetaHuman's lips, read by wm1 and wm3)
into textures named after those groups (``wm1_wm3_1``), as MetaHuman groups its masks per
wrinkle map. Layers whose masks are one file and channel share one packed channel.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from facerig.maps.channels import CHANNEL_NAMES
from facerig.rig import Layer, Rig

__all__ = ["Layout", "MASKS_PER_TEXTURE", "plan_layout"]

MASKS_PER_TEXTURE = 4
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class Layout:
    """Groups (name -> layers, stack order) and mask textures (name -> layers, R G B A)."""

    groups: dict[str, tuple[str, ...]]
    textures: dict[str, tuple[str, ...]]
    #: Layers whose mask is another packed layer's, and that layer.
    shared: dict[str, str] = field(default_factory=dict)

    def group_of(self, layer: str) -> str:
        """The group that holds ``layer``."""
        return next(name for name, layers in self.groups.items() if layer in layers)

    def channel_of(self, layer: str) -> tuple[str, int] | None:
        """The packed texture and channel index holding ``layer``'s mask, or None."""
        layer = self.shared.get(layer, layer)
        for name, layers in self.textures.items():
            if layer in layers:
                return name, layers.index(layer)
        return None


def _groups_by_map(rig: Rig) -> dict[str, tuple[str, ...]]:
    groups: dict[str, list[str]] = {}
    names: dict[object, str] = {}
    for layer in rig.layers:
        path = layer.maps["normal"].path
        if path not in names:
            stem = re.sub(r"_normal$", "", path.stem)
            stem = re.sub(r"\W", "_", stem)
            names[path] = stem if stem not in groups else f"{stem}_{len(groups) + 1}"
            groups[names[path]] = []
        groups[names[path]].append(layer.name)
    return {name: tuple(layers) for name, layers in groups.items()}


def _mask_key(layer: Layer) -> tuple[object, object]:
    return layer.mask.file.path, layer.mask.channel


def _distinct_masks(rig: Rig) -> list[Layer]:
    """The first layer of each distinct mask (file and channel), in stack order."""
    first: dict[tuple[object, object], Layer] = {}
    for layer in rig.layers:
        if layer.mask is not None:
            first.setdefault(_mask_key(layer), layer)
    return list(first.values())


def _chunks(names: list[str], prefix: str) -> dict[str, tuple[str, ...]]:
    """``names`` four to a texture: ``<prefix>1``, ``<prefix>2``, ..."""
    return {f"{prefix}{k // MASKS_PER_TEXTURE + 1}": tuple(names[k:k + MASKS_PER_TEXTURE])
            for k in range(0, len(names), MASKS_PER_TEXTURE)}


def _auto_textures(rig: Rig) -> dict[str, tuple[str, ...]]:
    return _chunks([layer.name for layer in _distinct_masks(rig)], "masks")


def _group_textures(rig: Rig, groups: dict[str, tuple[str, ...]]) -> dict[str, tuple[str, ...]]:
    """Each group's distinct masks in textures of their own; a mask that layers of several
    groups read, in textures named after those groups (``wm1_wm3_1``)."""
    group_of = {layer: group for group, layers in groups.items() for layer in layers}
    users: dict[tuple[object, object], list[str]] = {}
    for layer in rig.layers:
        if layer.mask is not None and layer.name in group_of:
            found = users.setdefault(_mask_key(layer), [])
            if group_of[layer.name] not in found:
                found.append(group_of[layer.name])
    packs: dict[str, list[str]] = {}
    for layer in _distinct_masks(rig):
        if _mask_key(layer) in users:
            packs.setdefault("_".join(users[_mask_key(layer)]), []).append(layer.name)
    return {name: layers for prefix, names in packs.items()
            for name, layers in _chunks(names, f"{prefix}_").items()}


def _shared(rig: Rig, textures: dict[str, tuple[str, ...]]) -> dict[str, str]:
    """Each unpacked layer whose mask (file and channel) a packed layer holds: that layer."""
    by_name = {layer.name: layer for layer in rig.layers}
    holder: dict[tuple[object, object], str] = {}
    for layers in textures.values():
        for name in layers:
            if name in by_name and by_name[name].mask is not None:
                holder.setdefault(_mask_key(by_name[name]), name)
    packed = {name for layers in textures.values() for name in layers}
    return {layer.name: holder[_mask_key(layer)] for layer in rig.layers
            if layer.mask is not None and layer.name not in packed
            and _mask_key(layer) in holder}


def _check_assignment(kind: str, assigned: dict[str, tuple[str, ...]], rig: Rig,
                      problems: list[str]) -> None:
    """Names that are no layer, layers given twice, names unfit for a file or shader."""
    known = {layer.name for layer in rig.layers}
    seen: dict[str, str] = {}
    for name, layers in assigned.items():
        if not _NAME.match(name):
            problems.append(f"{kind} name {name!r} must be letters, digits and _ "
                            f"(it names files and shader variables)")
        for layer in layers:
            if layer not in known:
                problems.append(f"{kind} {name!r} names {layer!r}, which is no layer of "
                                f"{rig.path}")
            elif layer in seen:
                problems.append(f"layer {layer!r} is in {kind} {seen[layer]!r} and {name!r}")
            else:
                seen[layer] = name


def plan_layout(rig: Rig, groups: str | dict[str, tuple[str, ...]],
                textures: str | dict[str, tuple[str, ...]], problems: list[str]) -> Layout:
    """The layout of ``rig`` under the settings' ``groups`` and ``masks``; every problem found
    (a layer in no group, more than four masks in a texture, ...) is appended to ``problems``."""
    groups = _groups_by_map(rig) if groups == "by_map" else dict(groups)
    if textures == "auto":
        textures = _auto_textures(rig)
    elif textures == "by_group":
        textures = _group_textures(rig, groups)
    else:
        textures = dict(textures)
    shared = _shared(rig, textures)
    _check_assignment("group", groups, rig, problems)
    _check_assignment("mask texture", textures, rig, problems)
    grouped = {layer for layers in groups.values() for layer in layers}
    for layer in rig.layers:
        if layer.name not in grouped:
            problems.append(f"layer {layer.name!r} is in no group; add it to one of "
                            f"{', '.join(groups) or '(no groups)'}")
    packed = {layer for layers in textures.values() for layer in layers}
    by_name = {layer.name: layer for layer in rig.layers}
    for name, layers in textures.items():
        if len(layers) > MASKS_PER_TEXTURE:
            problems.append(f"mask texture {name!r} holds {len(layers)} masks "
                            f"({', '.join(layers)}); an RGBA texture holds "
                            f"{MASKS_PER_TEXTURE} ({' '.join(CHANNEL_NAMES)})")
        for layer in layers:
            if layer in by_name and by_name[layer].mask is None:
                problems.append(f"mask texture {name!r} names layer {layer!r}, which has no mask")
    for layer in rig.layers:
        if layer.mask is not None and layer.name not in packed and layer.name not in shared:
            problems.append(f"layer {layer.name!r} has a mask but no mask texture holds it")
    order = {layer.name: i for i, layer in enumerate(rig.layers)}
    groups = {name: tuple(sorted(layers, key=lambda x: order.get(x, len(order))))
              for name, layers in groups.items()}
    return Layout(groups, textures, shared)
