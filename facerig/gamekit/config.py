"""The prepare config: a YAML file naming a rig, a target preset and what to export.

Keys: ``rig`` (required), ``preset`` (default ``generic``), ``output`` (a folder, default
``prepared/<config name>``), ``take`` (a curve file whose layer weights are exported),
``poses`` (names, or ``all``), and any preset field, which overrides the preset's.
Paths are relative to the config's folder. Problems are collected, each placed at its
line and column, so ``--check`` can report them all.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, ScalarNode

from facerig.errors import InputError, located
from facerig.gamekit.presets import Settings, preset_fields, preset_names, settings
from facerig.io.files import read_bytes

__all__ = ["CONFIG_KEYS", "PrepareConfig", "load_config"]

CONFIG_KEYS = ("rig", "preset", "output", "take", "poses")


@dataclass(frozen=True)
class PrepareConfig:
    """A read config: the rig, the checked settings, the output folder and the requests."""

    path: Path
    rig: Path
    settings: Settings
    output: Path
    take: Path | None
    poses: tuple[str, ...] | str


def _positions(root: MappingNode) -> dict[str, tuple[int, int]]:
    return {key.value: (value.start_mark.line + 1, value.start_mark.column + 1)
            for key, value in root.value if isinstance(key, ScalarNode)}


def load_config(path: str | os.PathLike, problems: list[str]) -> PrepareConfig | None:
    """Read a prepare config; each problem is appended to ``problems`` as
    ``FILE:LINE:COLUMN: message``. None when it cannot be read as a config at all."""
    path = Path(path)
    try:
        text = read_bytes(path, "prepare config").decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: exists but is not UTF-8 text ({exc.reason})") from None
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = located(path, mark.line + 1, mark.column + 1) if mark else str(path)
        problems.append(f"{where}: not valid YAML: {exc.problem}")
        return None
    if not isinstance(root, MappingNode) or not isinstance(data, dict):
        problems.append(f"{located(path, 1, 1)}: a prepare config must be a mapping "
                        f"(rig: FILE, preset: NAME, ...)")
        return None
    marks = _positions(root)

    def report(key: str, message: str) -> None:
        problems.append(f"{located(path, *marks.get(key, (1, 1)))}: {message}")

    folder = path.parent
    if "rig" not in data:
        problems.append(f"{located(path, 1, 1)}: the config names no rig; add rig: FILE")
    preset = data.get("preset", "generic")
    if not isinstance(preset, str) or preset not in preset_names():
        try:
            preset_fields(str(preset))
        except InputError as exc:
            report("preset", str(exc))
        preset = "generic"
    overrides = {k: v for k, v in data.items() if k not in CONFIG_KEYS}
    found: list[tuple[str, str]] = []
    checked = settings(preset, overrides, found)
    for key, message in found:
        report(key, f"{message} (preset {preset!r})")

    def resolve(key: str) -> Path | None:
        value = data.get(key)
        if value is None:
            return None
        if not isinstance(value, str) or not value.strip():
            report(key, f"{key} must be a path, not {value!r}")
            return None
        return Path(os.path.normpath(folder / os.path.expanduser(value)))

    poses: Any = data.get("poses", [])
    if poses != "all":
        if not isinstance(poses, list) or not all(isinstance(p, str) for p in poses):
            report("poses", f"poses must be a list of pose names or 'all', not {poses!r}")
            poses = ()
        poses = tuple(poses)
    output = resolve("output") or folder / "prepared" / path.stem
    rig = resolve("rig")
    if rig is None:
        return None
    return PrepareConfig(path, rig, checked, output, resolve("take"), poses)
