"""Target presets: what an engine expects of its textures, held as data (YAML files).

Each file in ``presets/`` is one preset; ``inherit`` names the preset it starts from, and
its own fields replace that one's (mappings such as ``names`` are merged key by key). A
prepare config overrides fields the same way. :func:`settings` checks the merged fields
and returns a :class:`Settings`; every wrong field is reported, not only the first.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from facerig.errors import InputError, did_you_mean
from facerig.maps.normals import CONVENTIONS

__all__ = ["PRESET_FOLDER", "FORMATS", "DDS_FORMATS", "DDS_KINDS", "SHADER_LANGUAGES", "Settings",
           "preset_names", "preset_fields", "merge", "settings"]

PRESET_FOLDER = Path(__file__).with_name("presets")
#: Image formats a preset may write (8-bit), by their file suffix.
FORMATS = ("png", "tga")
#: What may also be written as DDS, and the block formats each may use, the default first:
#: masks are BC7, whose blocks keep packed channels apart (BC3 shares one colour line
#: between R, G and B, but keeps alpha apart).
DDS_FORMATS = {"normal": ("bc5",), "colour": ("bc1", "bc7"), "mask": ("bc7", "bc3")}
DDS_KINDS = {kind: formats[0] for kind, formats in DDS_FORMATS.items()}
SHADER_LANGUAGES = ("glsl", "hlsl", "gdshader")
#: Templates every preset names, and the fields each may use.
NAME_FIELDS = {
    "base_normal": (), "base_albedo": (), "base_roughness": (),
    "wrinkle_normal": ("group",), "wrinkle_layer": ("group",), "wrinkle_albedo": ("group",),
    "masks": ("masks",), "manifest": (), "pose_normal": ("pose",), "pose_albedo": ("pose",),
    "curves": ("take",), "shader": (), "mip": ("name", "level"),
}


@dataclass(frozen=True)
class Settings:
    """A preset with a config's overrides, checked."""

    preset: str
    description: str
    convention: str
    format: str
    bits: int
    dither: bool
    power_of_two: bool
    size: int | None
    mips: bool
    toksvig: bool
    roughness: float
    normal_channels: int
    dds: dict[str, str]  # kind -> block format
    groups: str | dict[str, tuple[str, ...]]
    masks: str | dict[str, tuple[str, ...]]
    fps: float
    shaders: tuple[str, ...]
    names: dict[str, str]

    def name(self, template: str, rig: str, **fields: object) -> str:
        """The file stem of ``template`` (a key of ``names``) for ``rig`` and ``fields``."""
        return self.names[template].format(rig=rig, **fields)


def preset_names() -> list[str]:
    """Every preset, by name (its file's stem), sorted."""
    return sorted(path.stem for path in PRESET_FOLDER.glob("*.yaml"))


def _read_preset(name: str) -> dict[str, Any]:
    names = preset_names()
    if name not in names:
        raise InputError(f"unknown preset {name!r}; presets: {', '.join(names)}"
                         f"{did_you_mean(name, names)}")
    path = PRESET_FOLDER / f"{name}.yaml"
    data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    if not isinstance(data, dict):
        raise InputError(f"{path}: a preset must be a mapping of fields")
    return data


def merge(base: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``overrides`` laid over it; ``names`` is merged key by key."""
    out = dict(base)
    for key, value in overrides.items():
        if key == "names" and isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = {**out[key], **value}
        else:
            out[key] = value
    return out


def preset_fields(name: str) -> dict[str, Any]:
    """The fields of preset ``name``, its ``inherit`` chain resolved (a cycle is refused)."""
    chain = [name]
    data = _read_preset(name)
    layers = [data]
    while "inherit" in data:
        parent = str(data["inherit"])
        if parent in chain:
            raise InputError(f"preset {name!r} inherits itself: {' -> '.join([*chain, parent])}")
        chain.append(parent)
        data = _read_preset(parent)
        layers.append(data)
    fields: dict[str, Any] = {}
    for layer in reversed(layers):
        fields = merge(fields, layer)
    fields.pop("inherit", None)
    return fields


Problems = list[tuple[str, str]]  # (setting, message)


def _layout(value: Any, what: str, problems: Problems, keyword: str):
    if value == keyword:
        return keyword
    if not isinstance(value, Mapping) or not all(
        isinstance(v, list) and all(isinstance(x, str) for x in v) for v in value.values()
    ):
        problems.append((what, f"{what} must be {keyword!r} or a mapping NAME: [layer, ...], "
                               f"not {value!r}"))
        return keyword
    return {str(k): tuple(v) for k, v in value.items()}


def _check(fields: Mapping[str, Any], key: str, ok: bool, expected: str,
           problems: Problems) -> None:
    if not ok:
        problems.append((key, f"{key} must be {expected}, not {fields.get(key)!r}"))


def settings(preset: str, overrides: Mapping[str, Any] | None = None,
             problems: Problems | None = None) -> Settings:
    """The preset's fields with ``overrides`` over them, checked.

    Problems are appended to ``problems`` as ``(setting, message)`` when given (checking
    goes on); else the first raises :class:`InputError`.
    """
    collected: Problems = [] if problems is None else problems
    start = len(collected)
    base = preset_fields(preset)
    fields = merge(base, overrides or {})
    for key in fields:
        if key not in base and key != "description":
            collected.append((key, f"unknown setting {key!r}{did_you_mean(key, base)}"))
    f = fields
    is_bool = {k: isinstance(f.get(k), bool) for k in ("dither", "power_of_two", "mips", "toksvig")}
    for key, ok in is_bool.items():
        _check(f, key, ok, "true or false", collected)
    _check(f, "convention", f.get("convention") in CONVENTIONS, " or ".join(CONVENTIONS), collected)
    _check(f, "format", f.get("format") in FORMATS, " or ".join(FORMATS), collected)
    _check(f, "bits", f.get("bits") in (8, 16), "8 or 16", collected)
    size = f.get("size")
    _check(f, "size", size is None or (isinstance(size, int) and not isinstance(size, bool)
                                       and 1 <= size <= 16384), "null or a size 1..16384",
           collected)
    rough = f.get("roughness")
    _check(f, "roughness", isinstance(rough, (int, float)) and 0 <= rough <= 1,
           "a number 0..1", collected)
    _check(f, "normal_channels", f.get("normal_channels") in (2, 3), "2 or 3", collected)
    fps = f.get("fps")
    _check(f, "fps", isinstance(fps, (int, float)) and 0 < fps <= 1000, "a rate 0..1000",
           collected)
    dds = f.get("dds") or []
    if isinstance(dds, list):  # kinds, each in its default block format
        dds = {kind: DDS_KINDS.get(kind) for kind in dds}
    choices = "; ".join(f"{kind}: {', '.join(formats)}" for kind, formats in DDS_FORMATS.items())
    dds_ok = isinstance(dds, Mapping) and all(fmt in DDS_FORMATS.get(kind, ())
                                              for kind, fmt in dds.items())
    _check(f, "dds", dds_ok,
           f"a list of {', '.join(DDS_KINDS)}, or a mapping of them to block formats ({choices})",
           collected)
    shaders = f.get("shaders") or []
    _check(f, "shaders", isinstance(shaders, list) and set(shaders) <= set(SHADER_LANGUAGES),
           f"a list of {', '.join(SHADER_LANGUAGES)}", collected)
    names = f.get("names")
    if not isinstance(names, Mapping):
        collected.append(("names", f"names must be a mapping of templates, not {names!r}"))
        names = base["names"]
    for key, template in names.items():
        if key not in NAME_FIELDS:
            collected.append(("names", f"names: unknown template {key!r}"
                                       f"{did_you_mean(key, NAME_FIELDS)}"))
            continue
        sample = {field: "x" for field in ("rig", *NAME_FIELDS[key])}
        try:
            str(template).format(**sample)
        except (KeyError, IndexError, ValueError) as exc:
            allowed = ", ".join("{" + x + "}" for x in sample)
            collected.append(("names", f"names: {key} template {template!r} is not valid "
                                       f"({exc}); it may use {allowed}"))
    groups = _layout(f.get("groups"), "groups", collected, "by_map")
    masks = _layout(f.get("masks"), "masks", collected, "auto")
    if problems is None and len(collected) > start:
        raise InputError(f"preset {preset!r}: {collected[start][1]}")
    return Settings(
        preset=preset, description=str(f.get("description", "")),
        convention=f["convention"] if f.get("convention") in CONVENTIONS else "gl",
        format=f["format"] if f.get("format") in FORMATS else "png",
        bits=f["bits"] if f.get("bits") in (8, 16) else 8,
        dither=bool(f.get("dither")), power_of_two=bool(f.get("power_of_two")),
        size=size if isinstance(size, int) else None, mips=bool(f.get("mips")),
        toksvig=bool(f.get("toksvig")),
        roughness=float(rough) if isinstance(rough, (int, float)) else 0.5,
        normal_channels=f["normal_channels"] if f.get("normal_channels") in (2, 3) else 3,
        dds=dict(dds) if dds_ok else {},
        groups=groups, masks=masks,
        fps=float(fps) if isinstance(fps, (int, float)) else 30.0,
        shaders=tuple(shaders) if isinstance(shaders, list) else (),
        names={k: str(v) for k, v in names.items() if k in NAME_FIELDS},
    )
