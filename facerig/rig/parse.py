"""Rig files: the YAML sections (base, custom inputs, drivers, layers, poses) read with
their source positions, and the graph checks (cycles, weights that can leave their range).

A rig file is composed into a node tree (:mod:`facerig.io.yamltree`) and checked as a
whole: each problem is collected with its position and all are raised together in one
:class:`~facerig.rig.schema.RigError`. The README's "The rig file" section documents the
schema. This module reads the YAML text, and lists the tiles on disk of a map path that
holds ``<UDIM>`` (the UDIM rules: the base normal map holds every tile any layer has, and
each map of a layer every tile its normal map has); the files themselves are checked by
the engine.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from facerig.curves.names import canonical_input, standard_range
from facerig.errors import InputError, did_you_mean
from facerig.io.files import note_input, read_bytes
from facerig.io.sequences import TILES, UDIM, fill_tile, find_tiles
from facerig.io.yamltree import Mark, Problem, compose, describe, mark_of
from facerig.maps.blend import METHODS
from facerig.maps.channels import channel_value, parse_mask_spec
from facerig.maps.modes import MODES
from facerig.maps.normals import CONVENTIONS
from facerig.rig.drivers import Const, Interval, bounds, evaluation_order
from facerig.rig.expressions import ExpressionReader
from facerig.rig.schema import (MAP_KINDS, STANDARD_RANGE, WEIGHT_SOURCES, Asset, Layer, Mask,
                                Rig, RigError, Tension)

__all__ = ["RIG_LIMIT", "parse_rig", "load_rig"]

_TOP_KEYS = ("name", "method", "convention", "base", "custom_inputs", "drivers", "layers", "poses",
             "shapes", "head", "weights_from")
_LAYER_KEYS = ("name", "maps", "mask", "weight", "range", "order", "modes", "tension")
_TENSION_KEYS = ("gain",)
_MASK_KEYS = ("file", "channel")
_TOLERANCE = 1e-9
#: The largest rig file read: the bundled ones are a few KiB, a 1,000-layer rig under 1 MiB.
RIG_LIMIT = 16 * 2**20
#: Spellings of a tile token other than Mari's ``<UDIM>``, refused with a hint.
_OTHER_UDIM = re.compile(r"<udim>|%\(udim\)d", re.IGNORECASE)


class _Parser(ExpressionReader):
    """Walks the composed YAML tree, building the rig and collecting problems."""

    def __init__(self, path: Path):
        super().__init__(path)
        self.folder = path.parent

    def asset(self, node: Node, what: str) -> Asset | None:
        text = self.string(node, what)
        if text is None:
            return None
        return self.file(text, node)

    def file(self, text: str, node: Node) -> Asset:
        """The asset a path names; for a ``<UDIM>`` path, with the tiles found on disk."""
        path, mark = self.rig_path(text), mark_of(node)
        if UDIM not in text:
            if _OTHER_UDIM.search(text):
                self.error(node, f"{text}: write the UDIM tile as {UDIM}")
            return Asset(path, mark)
        try:
            tiles, strays = find_tiles(path)
        except InputError as exc:
            self.error(node, str(exc))
            return Asset(path, mark)
        if strays:
            self.error(node, f"{path}: {', '.join(strays)} is no UDIM tile; tiles are "
                             f"{TILES[0]} to {TILES[-1]}")
        if not tiles:
            self.error(node, f"{path}: no tile exists (looked for {fill_tile(path, TILES[0])} "
                             f"to {fill_tile(path, TILES[-1]).name})")
        return Asset(path, mark, tiles)

    def rig_path(self, text: str) -> Path:
        """A path named in the rig, against the rig's folder (``..`` folded away)."""
        return Path(os.path.normpath(self.folder / os.path.expanduser(text)))

    def maps(self, node: Node, what: str) -> dict[str, Asset]:
        items = self.mapping(node, what, MAP_KINDS)
        if items is None:
            return {}
        if "normal" not in items:
            self.error(node, f"{what} has no normal map; give normal: FILE")
        found = {}
        for kind, (_, value) in items.items():
            asset = self.asset(value, f"{what} {kind}")
            if asset is not None:
                found[kind] = asset
        return found

    # --- sections -------------------------------------------------------------------

    def custom_inputs(self, node: Node) -> None:
        """``custom_inputs``: a list of names (range 0..1) or a mapping name -> [low, high]."""
        if isinstance(node, SequenceNode):
            entries = [(item, None) for item in node.value]
        else:
            items = self.mapping(node, "custom_inputs", ())
            entries = [] if items is None else list(items.values())
        for name_node, range_node in entries:
            name = self.string(name_node, "a custom input")
            if name is None:
                continue
            known = canonical_input(name)
            if known is not None:
                self.error(name_node, f"custom input {name!r} is the standard input {known!r}; "
                                      f"remove it from custom_inputs")
            elif name in self.custom:
                self.error(name_node, f"custom input {name!r} is declared twice")
            else:
                span = (STANDARD_RANGE if range_node is None
                        else self.pair(range_node, f"range of {name!r}", ordered=True))
                self.custom[name] = span or STANDARD_RANGE

    def claim_names(self, drivers: Node | None, layers: Node | None) -> None:
        """Note driver and layer names first, so expressions may refer to them in any order.

        A name may not be an input's canonical spelling (``jawOpen``, ``AU4_L``); it may be
        another spelling (a MetaHuman region ``mouthStretch_L``), which then means the layer.
        """
        found: list[tuple[str, Node, str]] = []
        if isinstance(drivers, MappingNode):
            found += [(k.value, k, "driver") for k, _ in drivers.value if isinstance(k, ScalarNode)]
        if isinstance(layers, SequenceNode):
            for layer in layers.value:
                if isinstance(layer, MappingNode):
                    found += [(v.value, v, "layer") for k, v in layer.value
                              if getattr(k, "value", None) == "name" and isinstance(v, ScalarNode)]
        kinds: dict[str, str] = {}
        for name, node, kind in found:
            if not isinstance(name, str) or not name:
                continue
            if canonical_input(name, self.custom) == name:
                self.error(node, f"{kind} name {name!r} is also an input name; rename the {kind}")
            elif name in kinds:  # twice as the same kind is reported where it is parsed
                if kinds[name] != kind:
                    self.error(node, f"{kind} name {name!r} is already a {kinds[name]} name")
            else:
                kinds[name] = kind
        self.named = set(kinds)

    def layer(self, node: Node, index: int) -> Layer | None:
        items = self.mapping(node, f"layer {index + 1}", _LAYER_KEYS, required=("name",))
        if items is None or "name" not in items:
            return None
        name = self.string(items["name"][1], "layer name")
        if name is None:
            return None
        what = f"layer {name!r}"
        if "maps" in items:
            maps = self.maps(items["maps"][1], f"{what} maps")
        else:
            self.error(node, f"{what} has no maps; give maps: {{normal: FILE}}")
            maps = {}
        mask = self.mask(items["mask"][1], what) if "mask" in items else None
        span = STANDARD_RANGE
        if "range" in items:
            span = self.pair(items["range"][1], f"{what} range", ordered=True) or STANDARD_RANGE
        order = 0
        if "order" in items:
            value = self.number(items["order"][1], f"{what} order")
            if value is not None and value != int(value):
                self.error(items["order"][1], f"{what} order must be a whole number")
            order = int(value or 0)
        if "weight" in items:
            weight = self.expr(items["weight"][1], f"{what} weight")
        else:
            self.error(node, f"{what} has no 'weight'")
            weight = Const(0.0, mark_of(node))
        modes = self.modes(items["modes"][1], what) if "modes" in items else {}
        tension = self.tension(items["tension"][1], what) if "tension" in items else None
        return Layer(name, maps, mask, weight, span, order, modes, tension)

    def tension(self, node: Node, what: str) -> Tension | None:
        """``tension: {gain: G}``: the layer's weight in tension mode, G times the mean
        compression under its mask, clamped to 0..1."""
        items = self.mapping(node, f"{what} tension", _TENSION_KEYS, required=("gain",))
        if not items or "gain" not in items:
            return None
        gain_node = items["gain"][1]
        gain = self.number(gain_node, f"{what} tension gain")
        if gain is None:
            return None
        if gain <= 0:
            self.error(gain_node, f"{what} tension gain must be above 0 (the weight is gain "
                                  f"times the mean compression), not {gain:g}")
            return None
        return Tension(gain, mark_of(gain_node))

    def weight_source(self, node: dict[str, Node], layers: list[Layer]) -> str:
        """``weights_from``: drivers (the default) or tension, which needs ``head`` and a
        layer with ``tension``."""
        if "weights_from" not in node:
            return "drivers"
        where = node["weights_from"]
        source = self.string(where, "weights_from")
        if source is None:
            return "drivers"
        if source not in WEIGHT_SOURCES:
            self.error(where, f"weights_from {source!r} is not one of "
                              f"{', '.join(WEIGHT_SOURCES)}{did_you_mean(source, WEIGHT_SOURCES)}")
            return "drivers"
        if source == "tension":
            if "head" not in node:
                self.error(where, "weights_from: tension measures the strain of a head; give "
                                  "head: PATH (the head's folder or mesh file)")
            if layers and not any(layer.tension for layer in layers):
                self.error(where, "weights_from: tension, but no layer has tension: {gain: G}")
        return source

    def modes(self, node: Node, what: str) -> dict[str, str]:
        """``modes: {albedo: multiply, roughness: lerp}``: how each colour channel applies."""
        modes = {}
        kinds = tuple(kind for kind in MAP_KINDS if kind != "normal")
        for kind, (_, value) in (self.mapping(node, f"{what} modes", kinds) or {}).items():
            mode = self.string(value, f"{what} {kind} mode")
            if mode is None:
                continue
            if mode not in MODES:
                self.error(value, f"{what} {kind} mode {mode!r} is not one of "
                                  f"{', '.join(MODES)}{did_you_mean(mode, MODES)}")
                continue
            modes[kind] = mode
        return modes

    def mask(self, node: Node, what: str) -> Mask | None:
        """``mask: FILE``, ``mask: FILE:CHANNEL`` or ``mask: {file: FILE, channel: R}``."""
        if isinstance(node, ScalarNode):
            text = self.string(node, f"{what} mask")
            if text is None:
                return None
            path, channel = parse_mask_spec(text)
            mark = mark_of(node)
            if channel is not None and node.style is None:  # plain scalar: point at the channel
                mark = Mark(mark.line, mark.column + text.rindex(":") + 1)
            return Mask(self.file(path, node),
                        channel and channel_value(channel), mark)
        items = self.mapping(node, f"{what} mask", _MASK_KEYS, required=("file",))
        if not items or "file" not in items:
            return None
        asset = self.asset(items["file"][1], f"{what} mask file")
        channel_node = items.get("channel", (None, None))[1]
        channel = None
        if channel_node is not None:
            channel = channel_value(channel_node.value if isinstance(channel_node, ScalarNode)
                                    else None)
            if channel is None:
                self.error(channel_node, f"{what} mask channel must be R, G, B, A or an index "
                                         f"0, 1, ..., not {describe(channel_node)}")
        if asset is None:
            return None
        return Mask(asset, channel, mark_of(channel_node) if channel_node else asset.mark)

    def poses(self, node: Node) -> dict[str, dict[str, float]]:
        items = self.mapping(node, "poses", ())
        poses: dict[str, dict[str, float]] = {}
        for pose, (_, value_node) in (items or {}).items():
            entries = self.mapping(value_node, f"pose {pose!r}", ())
            values: dict[str, float] = {}
            seen: set[str] = set()
            for key_node, number_node in (entries or {}).values():
                name = self.input_name(key_node, f"an input of pose {pose!r}")
                value = self.number(number_node, f"pose {pose!r} value")
                if name is None or value is None:
                    continue
                lo, hi = self.custom.get(name) or standard_range(name)
                if name in seen:
                    self.error(key_node, f"pose {pose!r} sets {name!r} twice")
                elif not lo <= value <= hi:
                    self.error(number_node, f"pose {pose!r}: {name} = {value:g} is outside "
                                            f"its range [{lo:g}, {hi:g}]")
                else:
                    values[name] = value
                seen.add(name)
            poses[pose] = values
        return poses

    # --- the whole file -------------------------------------------------------------

    def rig(self, root: Node) -> Rig | None:
        items = self.mapping(root, "the rig", _TOP_KEYS, required=("base", "layers"))
        if items is None:
            return None
        node = {key: value for key, (_, value) in items.items()}
        if "custom_inputs" in node:
            self.custom_inputs(node["custom_inputs"])
        self.claim_names(node.get("drivers"), node.get("layers"))
        name = self.path.stem
        if "name" in node:
            name = self.string(node["name"], "name") or name
        method = "compound"
        if "method" in node:
            try:
                method = METHODS.resolve(self.string(node["method"], "method") or method)
            except InputError as exc:
                self.error(node["method"], str(exc))
        convention = "gl"
        if "convention" in node:
            convention = self.string(node["convention"], "convention") or convention
            if convention not in CONVENTIONS:
                self.error(node["convention"], f"convention {convention!r} is not one of "
                                               f"{', '.join(CONVENTIONS)}")
        base = self.maps(node["base"], "base") if "base" in node else {}
        drivers = {}
        if "drivers" in node:
            for key, (_, value) in (self.mapping(node["drivers"], "drivers", ()) or {}).items():
                drivers[key] = self.expr(value, f"driver {key!r}")
        layers = self.layers(node["layers"]) if "layers" in node else []
        poses = self.poses(node["poses"]) if "poses" in node else {}
        shapes = {}
        if "shapes" in node:  # head shape -> the expression that drives it
            for key, (_, value) in (self.mapping(node["shapes"], "shapes", ()) or {}).items():
                shapes[key] = self.expr(value, f"shape {key!r}")
        head = self.asset(node["head"], "head") if "head" in node else None
        weights_from = self.weight_source(node, layers)
        rig = Rig(self.path, name, method, convention, base, dict(self.custom), drivers,
                  tuple(sorted(layers, key=lambda layer: layer.order)), poses, (), shapes,
                  head, weights_from)
        if "normal" in base:
            self.check_tiles(rig)
        return replace(rig, order=tuple(self.check_graph(rig)))

    def check_tiles(self, rig: Rig) -> None:
        """The UDIM rules: a rig has tiles where its base normal map holds ``<UDIM>``; the
        base's other maps hold each of them, a layer's normal map only tiles the base has,
        and a layer's other maps (and mask) each tile where the layer is. A path without
        ``<UDIM>`` is the same file in every tile."""
        base = rig.base["normal"]
        if not base.tiles:
            tiled = [(what, asset) for what, _, asset in rig.assets() if asset.tiles]
            if tiled and UDIM not in str(base.path):  # else: its tiles' problem is told
                what, asset = tiled[0]
                self.error(asset.mark, f"{what} {asset.path} is per UDIM tile but the base "
                                       f"normal map {base.path} is not; name its tiles with "
                                       f"{UDIM} too")
            return
        for kind, asset in rig.base.items():
            self.cover(asset, f"base {kind}", base.tiles, "the base normal map")
        for layer in rig.layers:
            normal = layer.maps.get("normal")
            if normal is None:
                continue
            what = f"layer {layer.name!r}"
            for tile in (tile for tile in normal.tiles if tile not in base.tiles):
                self.error(normal.mark, f"{fill_tile(base.path, tile)}: does not exist: the "
                                        f"base normal map has no tile {tile}, which {what} "
                                        f"normal map {fill_tile(normal.path, tile)} has")
            where = [tile for tile in base.tiles if not normal.tiles or tile in normal.tiles]
            owner = "the layer's normal map" if normal.tiles else "the base normal map"
            others = [(f"{what} {kind}", asset) for kind, asset in layer.maps.items()
                      if kind != "normal"]
            if layer.mask is not None:
                others.append((f"{what} mask", layer.mask.file))
            for name, asset in others:
                self.cover(asset, name, where, owner)

    def cover(self, asset: Asset, what: str, tiles: list[int] | tuple[int, ...],
              owner: str) -> None:
        """Report each of ``tiles`` that a ``<UDIM>`` asset lacks, naming the file."""
        for tile in (tile for tile in tiles if asset.tiles and tile not in asset.tiles):
            self.error(asset.mark, f"{fill_tile(asset.path, tile)}: does not exist: {what} "
                                   f"has no tile {tile}, which {owner} has")

    def layers(self, node: Node) -> list[Layer]:
        if not isinstance(node, SequenceNode) or not node.value:
            self.error(node, f"layers must be a list of one or more layers, not {describe(node)}")
            return []
        layers, seen = [], set()
        for index, item in enumerate(node.value):
            layer = self.layer(item, index)
            if layer is None:
                continue
            if layer.name in seen:
                self.error(item, f"layer {layer.name!r} is defined twice")
                continue
            seen.add(layer.name)
            layers.append(layer)
        return layers

    def check_graph(self, rig: Rig) -> list[str]:
        """Report driver cycles and weights that can leave their range; the evaluation order."""
        graph = rig.graph
        order, cycles = evaluation_order(graph)
        for ref, names in cycles:
            self.error(ref.mark, f"driver cycle: {' -> '.join(names)}")
        if cycles:
            return order
        ranges: dict[str, Interval] = {name: rig.input_range(name) for name in rig.inputs}
        layers = {layer.name: layer for layer in rig.layers}
        for name in order:
            lo, hi = ranges[name] = bounds(graph[name], ranges)
            if not (math.isfinite(lo) and math.isfinite(hi)):
                self.error(graph[name].mark or Mark(1, 1),
                           f"{'layer' if name in layers else 'driver'} {name!r} can overflow "
                           f"(its values reach [{lo:g}, {hi:g}] in floating point); use smaller "
                           f"gains or constants, or clamp an inner term")
                ranges[name] = (0.0, 0.0)
                continue
            layer = layers.get(name)
            if layer is None:
                continue
            low, high = layer.range
            if lo < low - _TOLERANCE or hi > high + _TOLERANCE:
                self.error(layer.weight.mark,
                           f"layer {layer.name!r} weight can reach [{lo:g}, {hi:g}], outside its "
                           f"range [{low:g}, {high:g}]; add clamp: [{low:g}, {high:g}], lower "
                           f"the gain, or declare a wider range")
            ranges[name] = (min(max(lo, low), high), max(min(hi, high), low))
        return order


Check = Callable[[Rig], list[Problem]]


def parse_rig(text: str, path: str | os.PathLike = "<rig>", *, check: Check | None = None) -> Rig:
    """A rig from YAML text; ``path`` names it in errors and anchors its relative paths.

    ``check`` adds problems of its own (:func:`facerig.engine.rigfiles.check_files` checks the
    files the rig names), so one :class:`RigError` lists every problem, each with its
    line and column.
    """
    path = Path(path)
    parser = _Parser(path)
    rig = parser.rig(compose(text, path, error=RigError, empty="the rig file is empty"))
    problems = parser.problems + (check(rig) if rig is not None and check else [])
    if problems or rig is None:
        raise RigError(problems)
    return rig


def load_rig(path: str | os.PathLike, *, check: Check | None = None) -> Rig:
    """Read a rig file and check it, as :func:`parse_rig` does."""
    try:
        text = read_bytes(path, "rig file", limit=RIG_LIMIT).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: exists but is not UTF-8 text ({exc.reason})") from None
    rig = parse_rig(text, path, check=check)
    for what, _, asset in rig.tile_assets():  # no output of the command may replace them
        note_input(asset.path, f"the {what} map of {path}")
    return rig

