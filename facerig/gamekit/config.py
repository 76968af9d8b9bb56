"""The prepare config: a YAML file naming a rig, a target preset and what to export.

Keys: ``rig`` (required), ``preset`` (default ``generic``), ``output`` (a folder, default
``prepared/<config name>``), ``take`` (a curve file whose layer weights are exported),
``poses`` (names, or ``all``), and any setting of :data:`~facerig.gamekit.presets.SETTINGS`,
which overrides the preset's. Paths are relative to the config's folder. The file is read
by :mod:`facerig.io.yamltree` (depth and alias-bomb guards); every problem is placed at
its line and column and all are returned together, so ``--check`` can list them.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from yaml.nodes import MappingNode, Node

from facerig.errors import InputError
from facerig.gamekit.presets import (Settings, _names, _scalar, preset_names, read_settings,
                                     setting_items, unknown_preset)
from facerig.io.files import read_bytes
from facerig.io.yamltree import STR, Problem, ProblemsError, TreeReader, compose, describe

__all__ = ["CONFIG_KEYS", "CONFIG_LIMIT", "PrepareConfig", "load_config"]

CONFIG_KEYS = ("rig", "preset", "output", "take", "poses")
#: The largest config read: the bundled ones are a few hundred bytes.
CONFIG_LIMIT = 2**20


@dataclass(frozen=True)
class PrepareConfig:
    """A read config: the rig, the checked settings, the output folder and the requests."""

    path: Path
    rig: Path
    settings: Settings
    output: Path
    take: Path | None
    poses: tuple[str, ...] | str


class _Reader(TreeReader):
    """Reads a config's own keys; its settings go to :func:`read_settings`."""

    def path_of(self, node: Node, key: str) -> Path | None:
        """A path the config names, against its folder (``..`` folded away)."""
        text = self.string(node, key)
        if text is None:
            return None
        return Path(os.path.normpath(self.path.parent / os.path.expanduser(text)))

    def poses(self, node: Node) -> tuple[str, ...] | str:
        """``all``, or a list of pose names."""
        if _scalar(node, STR) == "all":
            return "all"
        names = _names(node)
        if names is None:
            self.error(node, f"poses must be a list of pose names or 'all', not {describe(node)}")
            return ()
        return names


def load_config(path: str | os.PathLike) -> tuple[PrepareConfig | None, list[Problem]]:
    """Read a prepare config: the config (None when it names no usable rig) and every
    problem found in it, in file order."""
    path = Path(path)
    try:
        text = read_bytes(path, "prepare config", limit=CONFIG_LIMIT).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: exists but is not UTF-8 text ({exc.reason})") from None
    try:
        root = compose(text, path, empty="the config is empty; give rig: FILE, preset: NAME")
    except ProblemsError as exc:
        return None, exc.problems
    reader = _Reader(path)
    if not isinstance(root, MappingNode):
        reader.error(root, f"a prepare config must be a mapping (rig: FILE, preset: NAME, "
                           f"...), not {describe(root)}")
        return None, reader.problems
    items = setting_items(reader, root, "a prepare config", CONFIG_KEYS)
    if "rig" not in items:
        reader.error(root, "the config names no rig; add rig: FILE")
    node = {key: value for key, (_, value) in items.items()}
    preset = "generic"
    if "preset" in node:
        name = reader.string(node["preset"], "preset")
        if name in preset_names():
            preset = name
        elif name is not None:
            reader.error(node["preset"], unknown_preset(name))
    overrides = {key: item for key, item in items.items() if key not in CONFIG_KEYS}
    checked = read_settings(preset, reader, overrides)
    rig = reader.path_of(node["rig"], "rig") if "rig" in node else None
    output = reader.path_of(node["output"], "output") if "output" in node else None
    take = reader.path_of(node["take"], "take") if "take" in node else None
    poses = reader.poses(node["poses"]) if "poses" in node else ()
    config = None if rig is None else PrepareConfig(
        path, rig, checked, output or path.parent / "prepared" / path.stem, take, poses)
    return config, sorted(reader.problems, key=lambda p: (str(p.path), p.line, p.column))
