"""Target presets: what an engine expects of its textures, held as data (YAML files).

:data:`SETTINGS` is the one list of settings: each row holds its default, the words that
say what it must be, and the reader that checks a YAML node against it; help and error
messages are built from it. Each file in ``presets/`` is one preset; ``inherit`` names
the preset it starts from, and its own settings replace that one's (``names`` is merged
template by template). A prepare config lays its settings over the preset's the same
way. Every file is read by :mod:`facerig.io.yamltree` (placed problems, bomb guards).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from facerig.errors import InputError, did_you_mean
from facerig.io.files import read_bytes
from facerig.io.yamltree import (BOOL, FLOAT, INT, NULL, STR, ProblemsError, TreeReader,
                                 compose, describe)
from facerig.maps.normals import CONVENTIONS

__all__ = ["PRESET_FOLDER", "FORMATS", "DDS_FORMATS", "DDS_KINDS", "SHADER_LANGUAGES",
           "NAME_TEMPLATES", "MASK_PACKINGS", "SETTINGS", "Setting", "Settings",
           "preset_names", "read_settings", "setting_items", "settings", "unknown_preset"]

PRESET_FOLDER = Path(__file__).with_name("presets")
#: Image formats a preset may write (8-bit), by their file suffix.
FORMATS = ("png", "tga")
#: What may also be written as DDS, and the block formats each may use, the default first:
#: masks are BC7, whose blocks keep packed channels apart (BC3 shares one colour line
#: between R, G and B, but keeps alpha apart).
DDS_FORMATS = {"normal": ("bc5",), "colour": ("bc1", "bc7"), "mask": ("bc7", "bc3")}
DDS_KINDS = {kind: formats[0] for kind, formats in DDS_FORMATS.items()}
SHADER_LANGUAGES = ("glsl", "hlsl", "gdshader")
#: Each file-name template: its default and the fields it may use besides ``{rig}``.
NAME_TEMPLATES: dict[str, tuple[str, tuple[str, ...]]] = {
    "base_normal": ("{rig}_base_normal", ()),
    "base_albedo": ("{rig}_base_albedo", ()),
    "base_roughness": ("{rig}_base_roughness", ()),
    "wrinkle_normal": ("{rig}_{group}_normal", ("group",)),
    "wrinkle_layer": ("{rig}_{group}_layer", ("group",)),
    "wrinkle_albedo": ("{rig}_{group}_albedo", ("group",)),
    "masks": ("{rig}_{masks}", ("masks",)),
    "manifest": ("{rig}_masks.json", ()),
    "pose_normal": ("{rig}_pose_{pose}_normal", ("pose",)),
    "pose_albedo": ("{rig}_pose_{pose}_albedo", ("pose",)),
    "curves": ("{rig}_{take}_curves", ("take",)),
    "shader": ("{rig}_wrinkles", ()),
    "mip": ("{name}_mip{level}", ("name", "level")),
}
#: The words ``masks`` may take instead of a mapping (see :mod:`facerig.gamekit.layout`).
MASK_PACKINGS = ("auto", "by_group")
#: The most a ``size`` may be.
MAX_SIZE = 16384

#: Reads a setting's node: (reader, node, field path, what it must be) -> the value, or
#: None after recording why the node is not one.
Reader = Callable[[TreeReader, Node, str, str], Any]


@dataclass(frozen=True)
class Setting:
    """One setting: its default, what it must be (the words help and errors use), its
    help, and the reader that checks a node against it."""

    name: str
    default: Any
    expected: str
    read: Reader
    help: str

    @property
    def shown(self) -> str:
        """The default as YAML's flow style writes it (``true``, ``null``, ``[glsl]``)."""
        text = json.dumps(list(self.default) if isinstance(self.default, tuple)
                          else self.default)
        return text if text == '""' else text.replace('"', "")


def _refuse(reader: TreeReader, node: Node, what: str, expected: str) -> None:
    reader.error(node, f"{what} must be {expected}, not {describe(node)}")


def _scalar(node: Node, *tags: str) -> Any:
    """A scalar's value when its tag is one of ``tags``, else None."""
    if isinstance(node, ScalarNode) and node.tag in tags:
        return TreeReader.value(node)
    return None


def _ored(options: tuple[Any, ...]) -> str:
    return " or ".join(map(str, options))


def _one_of(options: tuple[Any, ...]) -> Reader:
    """One of ``options`` (names, or whole numbers)."""
    tags = (STR,) if isinstance(options[0], str) else (INT,)

    def read(reader: TreeReader, node: Node, what: str, expected: str) -> Any:
        value = _scalar(node, *tags)
        return value if value in options else _refuse(reader, node, what, expected)
    return read


def _of_tag(tag: str) -> Reader:
    """Any scalar of ``tag`` (``true``/``false``, a line of text)."""
    def read(reader: TreeReader, node: Node, what: str, expected: str) -> Any:
        value = _scalar(node, tag)
        return value if value is not None else _refuse(reader, node, what, expected)
    return read


def _number(low: float, high: float, *, open_low: bool = False) -> Reader:
    """A number from ``low`` (excluded with ``open_low``) to ``high``."""
    def read(reader: TreeReader, node: Node, what: str, expected: str) -> float | None:
        value = _scalar(node, INT, FLOAT)
        if value is not None and (low < value if open_low else low <= value) and value <= high:
            return float(value)
        return _refuse(reader, node, what, expected)
    return read


def _size(reader: TreeReader, node: Node, what: str, expected: str) -> int | None:
    if isinstance(node, ScalarNode) and node.tag == NULL:
        return None
    value = _scalar(node, INT)
    if value is not None and 1 <= value <= MAX_SIZE:
        return value
    return _refuse(reader, node, what, expected)


def _names(node: Node) -> tuple[str, ...] | None:
    """A list of names (possibly empty), or None."""
    if isinstance(node, SequenceNode) and all(
            isinstance(item, ScalarNode) and item.tag == STR for item in node.value):
        return tuple(item.value for item in node.value)
    return None


def _chosen(reader: TreeReader, node: SequenceNode, what: str,
            choices: tuple[str, ...]) -> tuple[str, ...] | None:
    """A list each of whose items is one of ``choices``; a wrong item is placed at itself."""
    for index, item in enumerate(node.value):
        if _scalar(item, STR) not in choices:
            return _refuse(reader, item, f"{what}[{index}]", _ored(choices))
    return tuple(item.value for item in node.value)


def _shaders(reader: TreeReader, node: Node, what: str, expected: str) -> tuple[str, ...] | None:
    if isinstance(node, SequenceNode):
        return _chosen(reader, node, what, SHADER_LANGUAGES)
    return _refuse(reader, node, what, expected)


def _dds(reader: TreeReader, node: Node, what: str, expected: str) -> dict[str, str] | None:
    """Kinds each in its default block format, or a mapping kind -> block format; a wrong
    item or entry is placed at itself."""
    if isinstance(node, SequenceNode):
        kinds = _chosen(reader, node, what, tuple(DDS_KINDS))
        return None if kinds is None else {kind: DDS_KINDS[kind] for kind in kinds}
    if not isinstance(node, MappingNode):
        return _refuse(reader, node, what, expected)
    formats = {}
    for kind, (_, value) in (reader.mapping(node, what, tuple(DDS_FORMATS)) or {}).items():
        choices = DDS_FORMATS[kind]
        fmt = _one_of(choices)(reader, value, f"{what}.{kind}", _ored(choices))
        if fmt is not None:
            formats[kind] = fmt
    return formats if len(formats) == len(node.value) else None


def _assignment(*words: str) -> Reader:
    """One of ``words``, or a mapping NAME: [layer, ...]; a wrong list is placed at itself."""
    def read(reader: TreeReader, node: Node, what: str, expected: str) -> Any:
        word = _scalar(node, STR)
        if word in words:
            return word
        if not isinstance(node, MappingNode):
            return _refuse(reader, node, what, expected)
        found = {}
        for name, (_, value) in (reader.mapping(node, what, ()) or {}).items():
            layers = _names(value)
            if layers is None:
                _refuse(reader, value, f"{what}.{name}", "a list of layer names")
            else:
                found[name] = layers
        return found if len(found) == len(node.value) else None
    return read


def _templates(reader: TreeReader, node: Node, what: str, expected: str) -> dict[str, str]:
    """The templates a ``names`` mapping writes, each checked (a wrong one is left out)."""
    found: dict[str, str] = {}
    if not isinstance(node, MappingNode):
        _refuse(reader, node, what, expected)
        return found
    for key, (key_node, value) in reader.mapping(node, what, ()).items():
        if key not in NAME_TEMPLATES:
            reader.error(key_node, f"{what}: unknown template {key!r}"
                                   f"{did_you_mean(key, NAME_TEMPLATES)} "
                                   f"(templates: {', '.join(NAME_TEMPLATES)})")
            continue
        template = reader.string(value, f"{what}.{key}")
        if template is None:
            continue
        sample = {field: "x" for field in ("rig", *NAME_TEMPLATES[key][1])}
        try:
            template.format(**sample)
        except (KeyError, IndexError, ValueError):
            allowed = ", ".join("{" + x + "}" for x in sample)
            reader.error(value, f"{what}.{key} must be a template using {allowed}, not "
                                f"{describe(value)}")
            continue
        found[key] = template
    return found


_CHOICES = "; ".join(f"{kind}: {', '.join(formats)}" for kind, formats in DDS_FORMATS.items())
_LISTED = " or a mapping NAME: [layer, ...]"
#: Every setting, in the order help lists them: name, default, what it must be, reader, help.
SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting("description", "", "a line of text", _of_tag(STR), "what the preset is for"),
    Setting("convention", "gl", _ored(CONVENTIONS), _one_of(CONVENTIONS),
            "normal maps' green: gl (+Y up: Godot, Unity) or dx (Unreal)"),
    Setting("format", "png", _ored(FORMATS), _one_of(FORMATS), "the image files written"),
    Setting("bits", 8, "8 or 16", _one_of((8, 16)),
            "bits per channel of the images (masks are always 8)"),
    Setting("dither", True, "true or false", _of_tag(BOOL), "dither 8-bit normals and colour"),
    Setting("power_of_two", False, "true or false", _of_tag(BOOL),
            "refuse maps whose sides are not powers of two"),
    Setting("size", None, f"null or a size 1..{MAX_SIZE}", _size,
            "null keeps the rig's size; a number resizes (it must divide it)"),
    Setting("mips", False, "true or false", _of_tag(BOOL), "write every mip level"),
    Setting("toksvig", False, "true or false", _of_tag(BOOL),
            "write a base roughness map widened per mip by Toksvig"),
    Setting("roughness", 0.5, "a number 0..1", _number(0, 1),
            "the base roughness where the rig has no roughness map (Toksvig only)"),
    Setting("normal_channels", 3, "2 or 3", _one_of((2, 3)),
            "2: X and Y only, blue written 0 (BC5-ready)"),
    Setting("dds", {}, f"a list of {', '.join(DDS_KINDS)}, or a mapping of them to block "
                       f"formats ({_CHOICES})", _dds,
            "kinds also written as DDS, each in its default block format or the one named"),
    Setting("groups", "by_map", "'by_map'" + _LISTED, _assignment("by_map"),
            "the layers each wrinkle map serves: by_map makes one group per normal map"),
    Setting("masks", "auto", " or ".join(map(repr, MASK_PACKINGS)) + _LISTED,
            _assignment(*MASK_PACKINGS),
            "the RGBA textures masks pack into, four each: auto in stack order, by_group "
            "per group (a mask that layers of several groups share in a texture of its own)"),
    Setting("fps", 30.0, "a rate 0..1000", _number(0, 1000, open_low=True),
            "the frame rate of the curve tables"),
    Setting("shaders", ("glsl",), f"a list of {', '.join(SHADER_LANGUAGES)}", _shaders,
            "the shader snippets written"),
    Setting("names", {k: default for k, (default, _) in NAME_TEMPLATES.items()},
            "a mapping of templates", _templates,
            "file-name templates, merged template by template: " + ", ".join(NAME_TEMPLATES)),
)}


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


def setting_items(reader: TreeReader, root: Node, what: str,
           extra: tuple[str, ...]) -> dict[str, tuple[Node, Node]]:
    """The items of a file's top mapping that are settings or ``extra`` keys, by key; any
    other key is a problem that names the closest setting."""
    items = reader.mapping(root, what, ()) or {}
    known = (*extra, *SETTINGS)
    for key, (key_node, _) in list(items.items()):
        if key not in known:
            reader.error(key_node, f"unknown setting {key!r}{did_you_mean(key, known)} "
                                   f"(settings: {', '.join(SETTINGS)})")
            del items[key]
    return items


def _preset_layers(name: str) -> list[tuple[TreeReader, dict[str, tuple[Node, Node]]]]:
    """The settings written in preset ``name`` and in each it inherits, nearest first, each
    with the reader of its file; a cycle or an unknown parent is raised at once."""
    layers = []
    chain = [name]
    while True:
        path = PRESET_FOLDER / f"{name}.yaml"
        reader = TreeReader(path)
        text = read_bytes(path, "preset").decode("utf-8")
        items = setting_items(reader, compose(text, path), f"preset {name!r}", ("inherit",))
        layers.append((reader, items))
        if "inherit" not in items:
            return layers
        node = items.pop("inherit")[1]
        parent = reader.string(node, "inherit")
        if parent in chain:
            reader.error(node, f"preset {chain[0]!r} inherits itself: "
                               f"{' -> '.join([*chain, parent])}")
        elif parent is not None and parent not in preset_names():
            reader.error(node, f"inherit: {unknown_preset(parent)}")
        reader.raise_problems()
        chain.append(parent)
        name = parent


def unknown_preset(name: object) -> str:
    """Why ``name`` is no preset, with every preset's name."""
    names = preset_names()
    return (f"unknown preset {name!r}; presets: {', '.join(names)}"
            f"{did_you_mean(str(name), names)}")


def read_settings(preset: str, reader: TreeReader | None = None,
                  overrides: Mapping[str, tuple[Node, Node]] | None = None) -> Settings:
    """Preset ``preset`` with ``overrides`` (a config's setting nodes, read by ``reader``)
    laid over it, checked. Problems in the config are recorded in ``reader``, those of the
    preset files added to them; without a reader, any problem is raised.

    A setting written wrong takes its default, so the checks further on still run.
    """
    layers = _preset_layers(preset)
    if overrides:
        layers.insert(0, (reader or TreeReader("<overrides>"), dict(overrides)))
    values: dict[str, Any] = {}
    for name, setting in SETTINGS.items():
        found = [setting.read(r, items[name][1], name, setting.expected)
                 for r, items in layers if name in items]
        if name == "names":  # merged template by template, the nearest layer winning
            values[name] = {**setting.default}
            for templates in reversed(found):
                values[name].update(templates)
        else:
            values[name] = setting.default if not found or found[0] is None else found[0]
    problems = [p for r, _ in layers if r is not reader for p in r.problems]
    if reader is None:
        if problems:
            raise ProblemsError(problems)
    else:
        reader.problems += problems
    return Settings(preset=preset, **values)


def settings(preset: str = "generic") -> Settings:
    """A preset's settings as its files give them; an unknown name is refused."""
    if preset not in preset_names():
        raise InputError(unknown_preset(preset))
    return read_settings(preset)
