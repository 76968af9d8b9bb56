"""The rig's maps as the few textures Blender's real-time engine can sample.

Eevee compiles a material into one shader, and a GPU gives a shader some 30 texture
samplers (Blender 5.0 on Mesa's llvmpipe refuses a material of 30 images, measured): a
rig whose every layer has a normal map, an albedo map and a mask of its own would not
draw in the viewport. So the layers' maps are combined where that changes nothing, as
the game export's group layer maps are (:mod:`facerig.gamekit.layout`): layers join a
*group*, in stack order, wherever no other layer of the group has a different value at a
texel its own mask covers, and the group's map holds at each texel the value of the layer
whose mask covers it. A layer reads its group's map only where its mask is above 0, and
its weight times its mask is 0 elsewhere, so the composite is the rig's, texel for texel.
Masks pack four to an RGBA texture. The values are the files' own (encoded normals in the
rig's convention, sRGB albedo, data), written as 16-bit PNG: an 8- or 16-bit source comes
back exactly. A two-channel normal map gets the z decoding gives it, as three channels,
since Blender would read its two as grey and alpha.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from facerig.blender.material import GroupLayer, GroupPlan
from facerig.io.images import read_image
from facerig.io.mapfiles import mask_channel
from facerig.maps.normals import reconstruct_z
from facerig.rig.schema import Rig

__all__ = ["Texture", "Textures", "pack_textures"]

#: What a group's map holds where none of its layers' masks reaches.
_EMPTY = {"normal": (0.5, 0.5, 1.0), "albedo": (1.0, 1.0, 1.0)}


@dataclass
class Texture:
    """A texture to write: its file (in the export's folder), whether Blender reads it as
    data (not sRGB), and its pixels (0..1, as a file holds them); ``source`` is a file to
    copy as it is instead (the base's maps)."""

    file: str
    data: bool
    pixels: np.ndarray | None = None
    source: Path | None = None


@dataclass(eq=False)
class _Group:
    """A group's maps by kind, and where each is taken (by some layer's mask)."""

    maps: dict[str, np.ndarray] = field(default_factory=dict)
    taken: dict[str, np.ndarray] = field(default_factory=dict)

    def fits(self, on: np.ndarray, maps: dict[str, np.ndarray]) -> bool:
        for kind, pixels in maps.items():
            if kind in self.maps:
                clash = self.taken[kind] & on & np.any(self.maps[kind] != pixels, axis=-1)
                if clash.any():
                    return False
        return True

    def add(self, on: np.ndarray, maps: dict[str, np.ndarray]) -> None:
        for kind, pixels in maps.items():
            if kind not in self.maps:
                fill = _EMPTY.get(kind, (0.0,) * pixels.shape[-1])[: pixels.shape[-1]]
                self.maps[kind] = np.broadcast_to(np.asarray(fill, np.float32),
                                                  pixels.shape).copy()
                self.taken[kind] = np.zeros(on.shape, bool)
            self.maps[kind][on] = pixels[on]
            self.taken[kind] |= on


@dataclass
class Textures:
    """The textures, and the group plan that reads them by index."""

    textures: list[Texture]
    plan: GroupPlan


class _Files:
    """Each file the rig names, read once, as stored: HxWxC float 0..1."""

    def __init__(self) -> None:
        self.read: dict[Path, np.ndarray] = {}

    def __call__(self, path: Path) -> np.ndarray:
        if path not in self.read:
            self.read[path] = read_image(path)
        return self.read[path]

    def normal(self, path: Path) -> np.ndarray:
        """A normal map's three encoded channels; a two-channel (X, Y) map gets the z
        that decoding gives it (docs/conventions.md, "Decoded arrays")."""
        pixels = self(path)
        if pixels.shape[2] >= 3:
            return pixels[..., :3]
        z = reconstruct_z(pixels[..., :2] * 2.0 - 1.0)[..., 2:]
        return np.concatenate([pixels[..., :2], z * 0.5 + 0.5], axis=-1)


def pack_textures(rig: Rig) -> Textures:
    """The rig's maps as textures: the base's copied, the layers' in groups, the masks
    four to a texture; every map is read once."""
    files = _Files()
    textures = []
    base = {}
    for kind, asset in rig.base.items():
        base[kind] = len(textures)
        if kind == "normal" and files(asset.path).shape[2] < 3:
            textures.append(Texture(f"maps/{asset.path.stem}.png", True, files.normal(asset.path)))
        else:
            textures.append(Texture(f"maps/{asset.path.name}", kind != "albedo",
                                    source=asset.path))
    groups: list[_Group] = []
    placed: list[tuple[int, str | None]] = []  # each layer's group and mask key
    masks: dict[str, np.ndarray] = {}
    colours = [kind for kind in rig.base if kind != "normal"]
    for layer in rig.layers:
        maps = {"normal": files.normal(layer.maps["normal"].path)}
        for kind in colours:
            if kind in layer.maps:
                pixels = files(layer.maps[kind].path)
                maps[kind] = pixels[..., :3] if kind == "albedo" else pixels[..., :1]
        key = None
        on = np.ones(maps["normal"].shape[:2], bool)
        if layer.mask is not None:
            key = f"{layer.mask.file.path}:{layer.mask.index}"
            if key not in masks:
                masks[key] = mask_channel(files(layer.mask.file.path), layer.mask.index,
                                          layer.mask.file.path)
            on = masks[key] > 0
        g = next((g for g, group in enumerate(groups) if group.fits(on, maps)), len(groups))
        if g == len(groups):
            groups.append(_Group())
        groups[g].add(on, maps)
        placed.append((g, key))
    index: dict[tuple[int, str], int] = {}
    for g, group in enumerate(groups):
        for kind, pixels in group.maps.items():
            index[g, kind] = len(textures)
            textures.append(Texture(f"maps/{rig.name}_layers{g + 1}_{kind}.png",
                                    kind != "albedo", pixels))
    keys = list(masks)
    packed = {}
    for start in range(0, len(keys), 4):
        chunk = keys[start:start + 4]
        packed.update({key: (len(textures), i) for i, key in enumerate(chunk)})
        pixels = np.stack([masks[key] for key in chunk], axis=-1)
        if len(chunk) == 2:  # a file holds 1, 3 or 4 channels as Blender reads them
            pixels = np.concatenate([pixels, np.zeros_like(pixels[..., :1])], axis=-1)
        textures.append(Texture(f"maps/{rig.name}_masks{start // 4 + 1}.png", True, pixels))
    layers = []
    for layer, (g, key) in zip(rig.layers, placed):
        mask = None if key is None else packed[key]
        colour = {kind: (index[g, kind], layer.mode(kind)) for kind in colours
                  if (g, kind) in index and kind in layer.maps}
        layers.append(GroupLayer(layer.name, index[g, "normal"], mask, colour))
    return Textures(textures, GroupPlan(rig.method, rig.convention, base, tuple(layers)))
