"""Keyframes written by hand or by a script, in YAML or JSON: parse and write.

The schema (every field but ``channels`` and each key's value and time is optional)::

    fps: 24                # frames per second, needed when keys give `frame`
    weighted: false        # default for every channel
    tangent: auto          # default in and out tangent type for every key
    channels:
      AU12_L:              # channel name, kept as written
        pre_infinity: constant     # constant | linear | cycle | cycleRelative | oscillate
        post_infinity: constant
        weighted: false
        tangent: spline    # default for this channel's keys
        keys:
          - {frame: 0, value: 0}
          - {frame: 12, value: 0.8, tangent: flat}        # `tangent` sets in and out
          - {time: 1.5, value: 0.2, in: linear, out: step}
          - {frame: 48, value: 0, in: fixed, in_angle: -20, in_weight: 1}

A key gives its time as ``frame`` (at ``fps``) or ``time`` (seconds), never both. Tangent
types and their rules are those of :mod:`facerig.curves.curve`; ``*_angle`` is in degrees. JSON
files hold the same structure. Errors name the file, the line and the field path.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from typing import Any

import yaml

from facerig.curves.curve import INFINITY_TYPES, Curve, CurveError, Key
from facerig.errors import InputError
from facerig.curves.timing import parse_fps

__all__ = ["parse_keyframes", "format_keyframes"]

_TOP = ("fps", "weighted", "tangent", "channels")
_CHANNEL = ("pre_infinity", "post_infinity", "weighted", "tangent", "keys")
_KEY = ("frame", "time", "value", "tangent", "in", "out", "in_angle", "in_weight",
        "out_angle", "out_weight")


class _Map(dict):
    """A mapping that remembers the line of each of its keys (0 when unknown)."""

    line = 0
    lines: dict[str, int]


class _Seq(list):
    """A sequence that remembers the line of each item."""

    line = 0
    lines: list[int]


def _scalar(loader: yaml.SafeLoader, node: yaml.Node) -> Any:
    """A scalar's value; a value its tag cannot hold (``!!int abc``) is a YAML error at it."""
    try:
        return loader.construct_object(node)
    except (ValueError, TypeError) as exc:
        raise yaml.constructor.ConstructorError(
            None, None, f"{node.value!r} is not a valid {node.tag.rsplit(':', 1)[-1]} ({exc})",
            node.start_mark) from None


def _from_node(loader: yaml.SafeLoader, node: yaml.Node) -> Any:
    line = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        result = _Map()
        result.line, result.lines = line, {}
        for key_node, value_node in node.value:
            key = _scalar(loader, key_node)
            result[str(key)] = _from_node(loader, value_node)
            result.lines[str(key)] = key_node.start_mark.line + 1
        return result
    if isinstance(node, yaml.SequenceNode):
        items = _Seq(_from_node(loader, item) for item in node.value)
        items.line, items.lines = line, [item.start_mark.line + 1 for item in node.value]
        return items
    return _scalar(loader, node)


def _load(text: str, source: str, is_json: bool) -> Any:
    if is_json:
        try:
            json.loads(text)
        except json.JSONDecodeError as exc:
            raise InputError(f"{source}: line {exc.lineno}, column {exc.colno}: not valid "
                             f"JSON ({exc.msg})") from None
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            raise InputError(f"{source}: is empty; expected keyframes with a 'channels' mapping")
        return _from_node(loader, node)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise InputError(f"{source}: {where}not valid YAML ({problem})") from None
    finally:
        loader.dispose()


class _Reader:
    def __init__(self, source: str) -> None:
        self.source = source

    def error(self, line: int, path: str, message: str) -> InputError:
        where = f"line {line}: " if line else ""
        return InputError(f"{self.source}: {where}{path}: {message}")

    def mapping(self, value: Any, line: int, path: str, allowed: tuple[str, ...]) -> _Map:
        if not isinstance(value, _Map):
            raise self.error(line, path, f"expected a mapping, got {type(value).__name__}")
        for key in value:
            if key not in allowed:
                raise self.error(value.lines[key], f"{path}.{key}" if path else key,
                                 f"unknown field; expected one of {', '.join(allowed)}")
        return value

    def number(self, value: Any, line: int, path: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(line, path, f"{value!r} is not a number")
        return float(value)

    def boolean(self, value: Any, line: int, path: str) -> bool:
        if not isinstance(value, bool):
            raise self.error(line, path, f"{value!r} is not true or false")
        return value

    def word(self, value: Any, line: int, path: str) -> str:
        if not isinstance(value, str):
            raise self.error(line, path, f"{value!r} is not a name")
        return value


def _channel(reader: _Reader, name: str, spec: Any, line: int, defaults: dict[str, Any],
             fps: float | None) -> Curve:
    path = f"channels.{name}"
    spec = reader.mapping(spec, line, path, _CHANNEL)
    options: dict[str, Any] = {"weighted": defaults["weighted"]}
    tangent = defaults["tangent"]
    for field in ("pre_infinity", "post_infinity"):
        if field in spec:
            kind = reader.word(spec[field], spec.lines[field], f"{path}.{field}")
            if kind not in INFINITY_TYPES:
                raise reader.error(spec.lines[field], f"{path}.{field}",
                                   f"unknown infinity {kind!r}; expected one of "
                                   f"{', '.join(INFINITY_TYPES)}")
            options[field] = kind
    if "weighted" in spec:
        options["weighted"] = reader.boolean(spec["weighted"], spec.lines["weighted"],
                                             f"{path}.weighted")
    if "tangent" in spec:
        tangent = reader.word(spec["tangent"], spec.lines["tangent"], f"{path}.tangent")
    keys = spec.get("keys")
    if not isinstance(keys, _Seq) or not keys:
        raise reader.error(spec.lines.get("keys", spec.line), f"{path}.keys",
                           "expected a list of at least one key")
    records: list[Key] = []
    for index, (key, key_line) in enumerate(zip(keys, keys.lines)):
        where = f"{path}.keys[{index}]"
        key = reader.mapping(key, key_line, where, _KEY)
        if ("frame" in key) == ("time" in key):
            raise reader.error(key_line, where, "give exactly one of 'frame' or 'time'")
        if "value" not in key:
            raise reader.error(key_line, where, "has no 'value'")
        number = {f: reader.number(key[f], key.lines[f], f"{where}.{f}")
                  for f in ("frame", "time", "value", "in_angle", "in_weight", "out_angle",
                            "out_weight") if f in key}
        if "frame" in number:
            if fps is None:
                raise reader.error(key.lines["frame"], f"{where}.frame",
                                   "keys in frames need 'fps' at the top of the file")
            number["time"] = number["frame"] / fps
        both = key.get("tangent", tangent)
        tangents = {f: number[f] for f in ("in_angle", "in_weight", "out_angle", "out_weight")
                    if f in number}
        records.append(Key(number["time"], number["value"], key.get("in", both),
                           key.get("out", both), **tangents))
    try:
        return Curve.from_keys(records, **options, name=path)
    except CurveError as exc:
        at = keys.lines[exc.index] if exc.index is not None else keys.line
        raise reader.error(at, path, str(exc).removeprefix(f"{path}: ")) from None


def parse_keyframes(data: bytes | str, *, source: str | os.PathLike = "<keyframes>",
                    fps: float | None = None, is_json: bool = False) -> dict[str, Curve]:
    """Curves of a YAML (or, with ``is_json``, JSON) keyframes file, keyed by channel name.

    ``fps`` applies when the file gives none.
    """
    source = str(source)
    text = data.decode("utf-8-sig", errors="replace") if isinstance(data, bytes) else data
    reader = _Reader(source)
    top = reader.mapping(_load(text, source, is_json), 1, "", _TOP)
    if "fps" in top:
        try:
            fps = parse_fps(top["fps"])
        except InputError as exc:
            raise reader.error(top.lines["fps"], "fps", str(exc)) from None
    defaults = {"weighted": False, "tangent": "auto"}
    if "weighted" in top:
        defaults["weighted"] = reader.boolean(top["weighted"], top.lines["weighted"],
                                              "weighted")
    if "tangent" in top:
        defaults["tangent"] = reader.word(top["tangent"], top.lines["tangent"], "tangent")
    channels = top.get("channels")
    if not isinstance(channels, _Map) or not channels:
        raise reader.error(top.lines.get("channels", 1), "channels",
                           "expected a mapping of channel names to keys")
    return {name: _channel(reader, name, spec, channels.lines[name], defaults, fps)
            for name, spec in channels.items()}


def _key_record(key: Key, fps: float | None) -> dict[str, Any]:
    record: dict[str, Any] = ({"frame": _short(key.time * fps)} if fps
                              else {"time": _short(key.time)})
    record["value"] = _short(key.value)
    if key.in_type == key.out_type:
        if key.in_type != "auto":
            record["tangent"] = key.in_type
    else:
        record["in"], record["out"] = key.in_type, key.out_type
    for side in ("in", "out"):
        if getattr(key, f"{side}_type") == "fixed":
            record[f"{side}_angle"] = _short(getattr(key, f"{side}_angle"))
            record[f"{side}_weight"] = _short(getattr(key, f"{side}_weight"))
    return record


def _short(x: float) -> float | int:
    nearest = round(x)
    return int(nearest) if abs(x - nearest) < 1e-9 else float(x)


def format_keyframes(curves: Mapping[str, Curve], *, fps: float | None = None) -> str:
    """YAML keyframes of ``curves`` (times as frames of ``fps`` when given, else seconds)."""
    document: dict[str, Any] = {}
    if fps is not None:
        document["fps"] = _short(fps)
    channels: dict[str, Any] = {}
    for name, curve in curves.items():
        spec: dict[str, Any] = {}
        if curve.pre_infinity != "constant":
            spec["pre_infinity"] = curve.pre_infinity
        if curve.post_infinity != "constant":
            spec["post_infinity"] = curve.post_infinity
        if curve.weighted:
            spec["weighted"] = True
        spec["keys"] = [_key_record(key, fps) for key in curve.keys]
        channels[name] = spec
    document["channels"] = channels
    return yaml.safe_dump(document, sort_keys=False, default_flow_style=None, width=100)
