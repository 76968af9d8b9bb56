"""``facerig prepare``: a config's engine assets, checked first, written all or nothing.

Every problem (config, preset fields, rig, the rig's files, the layout, sizes, the take,
the poses) is collected before anything is computed; one :class:`InputError` lists them
all. The files are then written staged: they land together only when every one is
complete, so a failed run leaves the old outputs as they were.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.engine import LayerStack, composite
from facerig.engine.rigfiles import check_files
from facerig.errors import InputError
from facerig.gamekit import dds, texture
from facerig.gamekit.config import PrepareConfig, load_config
from facerig.gamekit.curvetables import curve_table_csv, curves_json
from facerig.gamekit.layout import Layout, plan_layout
from facerig.gamekit.masks import manifest, pack_masks
from facerig.gamekit.presets import Settings
from facerig.gamekit.shader import SUFFIXES, ShaderLayer, ShaderPlan, shader_source
from facerig.io.files import ensure_folder, staged, write_text
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, read_normals
from facerig.maps.colour import linear_to_srgb, srgb_to_linear
from facerig.maps.normals import FLAT, encode
from facerig.rig import Layer, Rig, RigError, load_rig
from facerig.rig.weights import load_curves, rig_weights

__all__ = ["Plan", "plan_prepare", "run_prepare", "group_maps", "shader_plan"]


@dataclass(frozen=True)
class Plan:
    """A checked config: the rig, its layout, the map size out and the file names."""

    config: PrepareConfig
    rig: Rig
    layout: Layout
    size: int
    files: tuple[str, ...]

    @property
    def settings(self) -> Settings:
        """The preset with the config's overrides."""
        return self.config.settings


def _poses(config: PrepareConfig, rig: Rig) -> list[str]:
    """The poses the config asks for, ``all`` being every pose of the rig."""
    return list(rig.poses) if config.poses == "all" else list(config.poses)


def _file_names(config: PrepareConfig, rig: Rig, layout: Layout, albedo: bool,
                size: int) -> list[str]:
    s = config.settings
    suffix = f".{s.format}"
    name = rig.name
    images: list[tuple[str, str]] = [(s.name("base_normal", name), "normal")]
    if albedo:
        images.append((s.name("base_albedo", name), "colour"))
    if s.toksvig:
        images.append((s.name("base_roughness", name), "data"))
    for group in layout.groups:
        images.append((s.name("wrinkle_normal", name, group=group), "normal"))
        images.append((s.name("wrinkle_layer", name, group=group), "normal"))
        if albedo:
            images.append((s.name("wrinkle_albedo", name, group=group), "colour"))
    images += [(s.name("masks", name, masks=t), "mask") for t in layout.textures]
    for pose in _poses(config, rig):
        images.append((s.name("pose_normal", name, pose=pose), "normal"))
        if albedo:
            images.append((s.name("pose_albedo", name, pose=pose), "colour"))
    files = []
    levels = len(texture.mip_sizes(size)) if s.mips else 1
    for stem, kind in images:
        files.append(stem + suffix)
        if kind in s.dds:  # the DDS holds the mips
            files.append(stem + ".dds")
        else:
            files += [s.name("mip", name, name=stem, level=k) + suffix for k in range(1, levels)]
    if layout.textures:
        files.append(s.name("manifest", name))
    if config.take is not None:
        stem = s.name("curves", name, take=config.take.stem)
        files += [stem + ".csv", stem + ".json"]
    files += [s.name("shader", name) + SUFFIXES[lang] for lang in s.shaders]
    return files


def _check_size(rig: Rig, s: Settings, problems: list[str]) -> int:
    shape = read_image(rig.base["normal"].path).shape
    height, width = shape[:2]
    size = s.size or height
    if s.power_of_two:
        for what, value in (("width", width), ("height", height), ("size", size)):
            if not texture.is_power_of_two(value):
                problems.append(f"{rig.base['normal'].path}: {what} {value} is not a power of "
                                f"two, which preset {s.preset!r} needs")
    if (s.size or s.mips) and height != width:
        problems.append(f"{rig.base['normal'].path} is {width}x{height}; resizing and mips need "
                        f"square maps")
    elif s.size and (s.size > height or height % s.size):
        problems.append(f"size {s.size} must divide the maps' size {height} (no upscaling)")
    if s.mips and not texture.is_power_of_two(size):
        problems.append(f"mips need a power-of-two size, not {size}")
    return size


def plan_prepare(path: str | os.PathLike) -> Plan:
    """Check a config and everything it names; one :class:`InputError` lists every problem."""
    config, found = load_config(path)
    problems = [str(problem) for problem in found]
    rig = layout = None
    size = 0
    files: list[str] = []
    if config is not None:
        try:
            rig = load_rig(config.rig)
        except RigError as exc:
            problems += [str(p) for p in exc.problems]
        except InputError as exc:
            problems.append(str(exc))
    if rig is not None and rig.tiles:  # a game material samples one map per channel
        problems.append(f"{rig.path}: its maps are UDIM tiles ({', '.join(map(str, rig.tiles))});"
                        f" prepare packs one map per channel for a game engine, so give it a "
                        f"rig of one tile")
        rig = None
    if rig is not None:
        s = config.settings
        file_problems = check_files(rig)
        problems += [str(p) for p in file_problems]
        layout = plan_layout(rig, s.groups, s.masks, problems)
        if not file_problems:
            size = _check_size(rig, s, problems)
        if s.format == "tga" and s.bits != 8:
            problems.append(f"format tga stores 8 bits only, not {s.bits}")
        for pose in _poses(config, rig):
            if pose not in rig.poses:
                problems.append(f"{config.path}: unknown pose {pose!r}; poses of {rig.path}: "
                                f"{', '.join(rig.poses) or '(none)'}")
        if config.take is not None:
            try:
                rig_weights(rig, load_curves(config.take, s.fps), s.fps, source=str(config.take))
            except InputError as exc:
                problems.append(str(exc))
        if not problems:
            group_maps(rig, layout, problems)
        files = _file_names(config, rig, layout, "albedo" in rig.base, size)
        repeated = sorted({f for f in files if files.count(f) > 1})
        if repeated:
            problems.append(f"the name templates give several outputs one name: "
                            f"{', '.join(repeated)}")
    if problems:
        raise InputError(f"{len(problems)} problem(s) in {path}:\n" +
                         "\n".join(f"  {p}" for p in problems))
    if any(dds.BLOCK_FORMATS[f].etcpak for f in s.dds.values()):
        dds.require_etcpak()  # the machine's lack (exit 1), told once the input is sound
    return Plan(config, rig, layout, size, tuple(files))


class _Maps:
    """Each layer file of a rig read once: normals (OpenGL), colour (linear), masks."""

    def __init__(self, rig: Rig):
        self.rig = rig
        self._cache: dict[tuple[str, object], np.ndarray] = {}

    def get(self, kind: str, path: Path, channel: object = None) -> np.ndarray:
        key = (kind, path, channel)
        if key not in self._cache:
            if kind == "normal":
                self._cache[key] = read_normals(path, convention=self.rig.convention)
            elif kind == "albedo":
                self._cache[key] = srgb_to_linear(read_image(path)[..., :3])
            else:
                self._cache[key] = read_mask(path, channel)
        return self._cache[key]

    def mask(self, layer: Layer) -> np.ndarray | None:
        """The layer's mask (float32 HxW 0..1), or None when it has none."""
        return None if layer.mask is None else self.get("mask", layer.mask.file.path,
                                                        layer.mask.channel)


def group_maps(rig: Rig, layout: Layout,
               problems: list[str] | None = None) -> dict[str, dict[str, np.ndarray]]:
    """Each group's layer maps: ``normal`` (unit OpenGL) and ``albedo`` (linear, when a
    layer of the group has one): each layer's map wherever its mask is above 0, flat
    normals and white elsewhere.

    Two layers of a group whose different maps overlap cannot share one layer map: each
    such pair is appended to ``problems`` (when None, the first raises :class:`InputError`).
    """
    maps = _Maps(rig)
    layers = {layer.name: layer for layer in rig.layers}
    height, width = maps.get("normal", rig.base["normal"].path).shape[:2]
    found: list[str] = []
    out = {}
    for group, names in layout.groups.items():
        held = {"normal": np.broadcast_to(FLAT, (height, width, 3)).copy()}
        if any("albedo" in layers[n].maps for n in names):
            held["albedo"] = np.ones((height, width, 3), np.float32)
        for kind, pixels in held.items():
            owner = np.full((height, width), -1)  # the layer whose map each texel holds
            for index, name in enumerate(names):
                layer = layers[name]
                if kind not in layer.maps:
                    continue
                mask = maps.mask(layer)
                inside = np.ones((height, width), bool) if mask is None else mask > 0
                path = layer.maps[kind].path
                for other in np.unique(owner[inside & (owner >= 0)]):
                    if layers[names[other]].maps[kind].path != path:
                        found.append(f"group {group!r}: layers {names[other]!r} and {name!r} "
                                     f"have different {kind} maps where their masks overlap; "
                                     f"put them in different groups")
                pixels[inside] = maps.get(kind, path)[inside]
                owner[inside] = index
        out[group] = held
    if found and problems is None:
        raise InputError(found[0])
    if problems is not None:
        problems += found
    return out


def shader_plan(rig: Rig, layout: Layout, s: Settings) -> ShaderPlan:
    """What the shader snippets of ``rig`` under ``layout`` and settings ``s`` hold."""
    albedo = "albedo" in rig.base
    layers = tuple(
        ShaderLayer(layer.name, layout.group_of(layer.name), layout.channel_of(layer.name),
                    layer.mode("albedo") if albedo and "albedo" in layer.maps else None)
        for layer in rig.layers)
    two_channel = s.normal_channels == 2 or "normal" in s.dds  # BC5 holds X and Y only
    return ShaderPlan(rig.name, rig.method, s.convention, layers, tuple(layout.groups),
                      tuple(layout.textures), two_channel, albedo)


class _Writer:
    """Writes one image kind at every level the settings ask for, into ``folder``."""

    def __init__(self, plan: Plan, folder: Path):
        self.s = plan.settings
        self.rig = plan.rig.name
        self.folder = folder
        self.size = plan.size

    def _image(self, stem: str, kind: str, levels: list[np.ndarray]) -> None:
        s = self.s
        bits = 8 if kind == "mask" else s.bits
        dither = s.dither and kind != "mask"
        quantised = [texture.quantise(level, bits, dither=dither) for level in levels]
        colourspace = "sRGB" if kind == "colour" else "Raw"
        suffix = f".{s.format}"
        write_image(self.folder / f"{stem}{suffix}", quantised[0], bits=bits,
                    colorspace=colourspace)
        if kind in s.dds:  # the DDS holds the mips
            dds_levels = [texture.quantise(level, 8, dither=dither) for level in levels]
            dds.write_dds(self.folder / f"{stem}.dds", dds_levels, s.dds[kind])
            return
        for k, level in enumerate(quantised[1:], start=1):
            write_image(self.folder / (s.name("mip", self.rig, name=stem, level=k) + suffix),
                        level, bits=bits, colorspace=colourspace)

    def normals(self, stem: str, normals: np.ndarray) -> list[np.ndarray]:
        """Write a normal map; returns each level's average lengths (for Toksvig)."""
        levels = (texture.normal_mips(normals, self.size) if self.s.mips
                  else [texture.resize_normals(normals, self.size)])
        encoded = [encode(n, convention=self.s.convention) for n, _ in levels]
        if self.s.normal_channels == 2:
            encoded = [texture.two_channel(e) for e in encoded]
        self._image(stem, "normal", encoded)
        return [length for _, length in levels]

    def _levels(self, pixels: np.ndarray) -> list[np.ndarray]:
        top = texture.box_average(pixels, pixels.shape[0] // self.size)
        return texture.data_mips(top) if self.s.mips else [top]

    def colour(self, stem: str, linear: np.ndarray) -> None:
        """Write a colour map given in linear light (stored sRGB)."""
        self._image(stem, "colour", [linear_to_srgb(level) for level in self._levels(linear)])

    def data(self, stem: str, pixels: np.ndarray) -> None:
        """Write a data map (packed masks: never dithered)."""
        self._image(stem, "mask", self._levels(pixels))

    def roughness(self, stem: str, rough: np.ndarray, lengths: list[np.ndarray]) -> None:
        """Write an HxW roughness map, each level widened by Toksvig from the normal map's
        average lengths at that level."""
        levels = self._levels(rough[..., None])
        self._image(stem, "data", [texture.toksvig_roughness(level[..., 0], length)[..., None]
                                   for level, length in zip(levels, lengths)])


def _write_all(plan: Plan, folder: Path) -> None:
    rig, layout, s = plan.rig, plan.layout, plan.settings
    config = plan.config
    albedo = "albedo" in rig.base
    stack = LayerStack.from_rig(rig, channels=("normal", "albedo") if albedo else ("normal",))
    out = _Writer(plan, folder)
    name = rig.name
    lengths = out.normals(s.name("base_normal", name), stack.base["normal"])
    if albedo:
        out.colour(s.name("base_albedo", name), stack.base["albedo"])
    if s.toksvig:
        rough = (read_image(rig.base["roughness"].path)[..., 0] if "roughness" in rig.base
                 else np.full(stack.shape, s.roughness, np.float32))
        out.roughness(s.name("base_roughness", name), rough, lengths)
    layer_maps = group_maps(rig, layout)
    for group, members in layout.groups.items():
        frame = composite(stack, {layer: 1.0 for layer in members})
        out.normals(s.name("wrinkle_normal", name, group=group), frame["normal"])
        out.normals(s.name("wrinkle_layer", name, group=group), layer_maps[group]["normal"])
        if albedo:
            colour = layer_maps[group].get("albedo", np.ones_like(stack.base["albedo"]))
            out.colour(s.name("wrinkle_albedo", name, group=group), colour)
    maps = _Maps(rig)
    layers = {layer.name: layer for layer in rig.layers}
    files = {}
    for texture_name, members in layout.textures.items():
        stem = s.name("masks", name, masks=texture_name)
        out.data(stem, pack_masks([maps.mask(layers[m]) for m in members]))
        files[texture_name] = f"{stem}.{s.format}"
    if layout.textures:
        data = manifest(layout.textures, files, layout.groups, size=plan.size, bits=8,
                        shared=layout.shared)
        write_text(folder / s.name("manifest", name), json.dumps(data, indent=1) + "\n")
    for pose in _poses(config, rig):
        frame = composite(stack, rig.pose_weights(pose))
        out.normals(s.name("pose_normal", name, pose=pose), frame["normal"])
        if albedo:
            out.colour(s.name("pose_albedo", name, pose=pose), frame["albedo"])
    if config.take is not None:
        table = rig_weights(rig, load_curves(config.take, s.fps), s.fps, source=str(config.take))
        stem = s.name("curves", name, take=config.take.stem)
        write_text(folder / f"{stem}.csv", curve_table_csv(table))
        write_text(folder / f"{stem}.json", curves_json(table, s.fps))
    shader = shader_plan(rig, layout, s)
    for language in s.shaders:
        write_text(folder / (s.name("shader", name) + SUFFIXES[language]),
                   shader_source(language, shader))


def run_prepare(plan: Plan, *, progress: Callable[[str], None] | None = None) -> list[Path]:
    """Write every file of ``plan`` into its output folder, all or nothing: the writes are
    staged (:func:`facerig.io.files.staged`) and land together once every one is complete."""
    output = plan.config.output
    with staged():
        ensure_folder(output)
        _write_all(plan, output)
    written = [output / name for name in plan.files]
    for path in written:
        if progress:
            progress(str(path))
    return written
