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
import sys
from collections.abc import Mapping
from typing import Any

import yaml

from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from facerig.curves.curve import INFINITY_TYPES, Curve, CurveError, Key
from facerig.curves.timing import parse_fps
from facerig.errors import InputError, located
from facerig.io.yamltree import TreeReader, compose, describe

__all__ = ["parse_keyframes", "format_keyframes"]

_TOP = ("fps", "weighted", "tangent", "channels")
_CHANNEL = ("pre_infinity", "post_infinity", "weighted", "tangent", "keys")
_KEY = ("frame", "time", "value", "tangent", "in", "out", "in_angle", "in_weight",
        "out_angle", "out_weight")
_NUMBERS = ("frame", "time", "value", "in_angle", "in_weight", "out_angle", "out_weight")


class _Reader(TreeReader):
    """Reads the keyframe schema with :class:`~facerig.io.yamltree.TreeReader`'s readers,
    naming each field by its path (``channels.AU4.keys[0].value``)."""

    def field(self, node: Node, path: str, message: str) -> None:
        self.error(node, f"{path}: {message}")

    def fields(self, node: Node, path: str, allowed: tuple[str, ...]) -> dict[str, Node] | None:
        """The value nodes of a mapping of the ``allowed`` fields, by field."""
        items = self.mapping(node, path or "the file", allowed)
        return None if items is None else {key: value for key, (_, value) in items.items()}

    def channel(self, name: str, node: Node, defaults: dict[str, Any],
                fps: float | None) -> Curve | None:
        path = f"channels.{name}"
        spec = self.fields(node, path, _CHANNEL)
        if spec is None:
            return None
        options: dict[str, Any] = {"weighted": defaults["weighted"]}
        for field in ("pre_infinity", "post_infinity"):
            if field in spec:
                kind = self.string(spec[field], f"{path}.{field}")
                if kind is not None and kind not in INFINITY_TYPES:
                    self.field(spec[field], f"{path}.{field}", f"unknown infinity {kind!r}; "
                                                              f"expected one of {', '.join(INFINITY_TYPES)}")
                elif kind is not None:
                    options[field] = kind
        if "weighted" in spec:
            options["weighted"] = self.boolean(spec["weighted"], f"{path}.weighted")
        tangent = defaults["tangent"]
        if "tangent" in spec:
            tangent = self.string(spec["tangent"], f"{path}.tangent") or tangent
        keys = spec.get("keys")
        if not isinstance(keys, SequenceNode) or not keys.value:
            self.field(keys or node, f"{path}.keys", "expected a list of at least one key")
            return None
        records = [self.key(item, f"{path}.keys[{index}]", tangent, fps)
                   for index, item in enumerate(keys.value)]
        if any(record is None for record in records):
            return None
        try:
            return Curve.from_keys(records, **options, name=path)
        except CurveError as exc:
            at = keys.value[exc.index] if exc.index is not None else keys
            self.field(at, path, str(exc).removeprefix(f"{path}: "))
            return None

    def key(self, node: Node, where: str, tangent: str, fps: float | None) -> Key | None:
        key = self.fields(node, where, _KEY)
        if key is None:
            return None
        if ("frame" in key) == ("time" in key):
            self.field(node, where, "give exactly one of 'frame' or 'time'")
            return None
        if "value" not in key:
            self.field(node, where, "has no 'value'")
            return None
        number = {f: self.number(key[f], f"{where}.{f}") for f in _NUMBERS if f in key}
        if any(value is None for value in number.values()):
            return None
        if "frame" in number:
            if fps is None:
                self.field(key["frame"], f"{where}.frame",
                           "keys in frames need 'fps' at the top of the file")
                return None
            number["time"] = number["frame"] / fps
        both = self.string(key["tangent"], f"{where}.tangent") if "tangent" in key else tangent
        sides = {side: self.string(key[side], f"{where}.{side}") if side in key else both
                 for side in ("in", "out")}
        if None in sides.values():  # a bad name, reported
            return None
        tangents = {f: number[f] for f in _NUMBERS[3:] if f in number}
        return Key(number["time"], number["value"], sides["in"], sides["out"], **tangents)


def _check_json(text: str, source: str) -> None:
    try:
        json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{located(source, exc.lineno, exc.colno)}: not valid JSON "
                         f"({exc.msg})") from None
    except ValueError as exc:  # a number past Python's digit limit
        raise InputError(f"{source}: not valid JSON ({exc})") from None
    except RecursionError:
        raise InputError(f"{source}: JSON nested deeper than the limit of about "
                         f"{sys.getrecursionlimit()} levels the reader follows") from None


def parse_keyframes(data: bytes | str, *, source: str | os.PathLike = "<keyframes>",
                    fps: float | None = None, is_json: bool = False) -> dict[str, Curve]:
    """Curves of a YAML (or, with ``is_json``, JSON) keyframes file, keyed by channel name.

    ``fps`` applies when the file gives none. Every problem is reported at once, each at
    its line and column.
    """
    source = str(source)
    text = data.decode("utf-8-sig", errors="replace") if isinstance(data, bytes) else data
    if is_json:
        _check_json(text, source)
    root = compose(text, source, empty="is empty; expected keyframes with a 'channels' mapping")
    reader = _Reader(source)
    top = reader.fields(root, "", _TOP)
    reader.raise_problems()
    if "fps" in top:
        try:
            if not isinstance(top["fps"], ScalarNode):
                raise InputError(f"{describe(top['fps'])} is not a frame rate")
            fps = parse_fps(str(reader.value(top["fps"])))
        except InputError as exc:
            reader.field(top["fps"], "fps", str(exc))
    defaults: dict[str, Any] = {"weighted": False, "tangent": "auto"}
    if "weighted" in top:
        defaults["weighted"] = reader.boolean(top["weighted"], "weighted")
    if "tangent" in top:
        defaults["tangent"] = reader.string(top["tangent"], "tangent") or "auto"
    channels = top.get("channels")
    if not isinstance(channels, MappingNode) or not channels.value:
        reader.field(channels or root, "channels", "expected a mapping of channel names to keys")
    reader.raise_problems()  # the channels are read only with settings that are sound
    curves = {str(name.value): reader.channel(str(name.value), spec, defaults, fps)
              for name, spec in channels.value}
    reader.raise_problems()
    return curves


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
