"""The YAML rig: inputs, named drivers, layers and poses, validated with source positions.

A rig file is read with :func:`yaml.compose`, which keeps every node's line and column,
and is checked as a whole: each problem (an unknown key or input, a layer with no normal
map, a driver cycle, a weight that can leave its range, ...) is collected with its
position, and all of them are raised together in one :class:`RigError`. The README's
"Rig files" section documents the schema; :mod:`facerig.rig.drivers` evaluates it.

This module reads only the YAML text; the files a rig names are checked by
:mod:`facerig.engine.rigfiles`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from facerig.maps.blend import resolve
from facerig.io.files import read_bytes
from facerig.rig.drivers import (
    COMBINERS,
    OPS,
    SIDES,
    Chain,
    Combine,
    Const,
    Expr,
    Interval,
    Mark,
    Op,
    Ref,
    bounds,
    evaluate_graph,
    evaluation_order,
    references,
)
from facerig.curves.names import ARKIT_BLENDSHAPES, canonical_input
from facerig.errors import InputError, did_you_mean
from facerig.maps.channels import CHANNEL_NAMES, channel_value, parse_mask_spec
from facerig.maps.modes import DEFAULT_MODE, MODES
from facerig.maps.normals import CONVENTIONS

__all__ = [
    "MAP_KINDS",
    "STANDARD_RANGE",
    "Problem",
    "RigError",
    "Asset",
    "Mask",
    "Layer",
    "Rig",
    "parse_rig",
    "load_rig",
]

#: The maps a layer or the base may name; ``normal`` is required.
MAP_KINDS = ("normal", "albedo", "roughness", "cavity")
#: The range of every ARKit and FACS input, and of a layer weight unless declared.
STANDARD_RANGE: Interval = (0.0, 1.0)

_TOP_KEYS = ("name", "method", "convention", "base", "custom_inputs", "drivers", "layers", "poses")
_LAYER_KEYS = ("name", "maps", "mask", "weight", "range", "order", "modes")
_MASK_KEYS = ("file", "channel")
_SOURCES = ("input", "value", *COMBINERS)
_TOLERANCE = 1e-9

_INT = "tag:yaml.org,2002:int"
_FLOAT = "tag:yaml.org,2002:float"
_STR = "tag:yaml.org,2002:str"
_BOOL = "tag:yaml.org,2002:bool"
_CONSTRUCT = yaml.constructor.SafeConstructor()


@dataclass(frozen=True)
class Problem:
    """One error in a rig file, at a 1-based line and column."""

    path: Path
    line: int
    column: int
    message: str

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}: {self.message}"


class RigError(InputError):
    """A rig file with problems; ``problems`` lists every one, in file order."""

    def __init__(self, problems: list[Problem]):
        self.problems = sorted(problems, key=lambda p: (str(p.path), p.line, p.column))
        if len(self.problems) == 1:
            text = str(self.problems[0])
        else:
            lines = "\n".join(f"  {p}" for p in self.problems)
            text = f"{len(self.problems)} problems in {self.problems[0].path}:\n{lines}"
        super().__init__(text)


@dataclass(frozen=True)
class Asset:
    """A file the rig names, resolved against the rig's folder, and where it was named."""

    path: Path
    mark: Mark = field(compare=False)


@dataclass(frozen=True)
class Mask:
    """A layer's region mask: a file and one of its channels (None: the first)."""

    file: Asset
    channel: str | int | None = None
    channel_mark: Mark | None = field(default=None, compare=False)

    @property
    def index(self) -> int:
        """The channel as an index (R, G, B, A are 0..3)."""
        if isinstance(self.channel, str):
            return CHANNEL_NAMES.index(self.channel)
        return self.channel or 0


@dataclass(frozen=True)
class Layer:
    """A wrinkle layer: its maps, region mask, weight expression and weight range."""

    name: str
    maps: dict[str, Asset]
    mask: Mask | None
    weight: Expr
    range: Interval = STANDARD_RANGE
    order: int = 0
    modes: dict[str, str] = field(default_factory=dict)

    def mode(self, kind: str) -> str:
        """How this layer's ``kind`` map (albedo, roughness, cavity) applies: its mode."""
        return self.modes.get(kind, DEFAULT_MODE)


@dataclass(frozen=True)
class Rig:
    """A parsed, valid rig. ``layers`` are in stack order, coarse to fine."""

    path: Path
    name: str
    method: str
    convention: str
    base: dict[str, Asset]
    custom_inputs: dict[str, Interval]
    drivers: dict[str, Expr]
    layers: tuple[Layer, ...]
    poses: dict[str, dict[str, float]]
    order: tuple[str, ...] = field(repr=False)

    @property
    def graph(self) -> dict[str, Expr]:
        """Every named expression: the named drivers and each layer's weight."""
        return {**self.drivers, **{layer.name: layer.weight for layer in self.layers}}

    @property
    def inputs(self) -> list[str]:
        """The input channels the rig reads, in the order first referred to by the drivers,
        then by the layer weights in stack order."""
        graph = self.graph
        seen = dict.fromkeys(
            ref.name for expr in graph.values() for ref in references(expr)
            if ref.name not in graph
        )
        return list(seen)

    def assets(self) -> list[tuple[str, str, Asset]]:
        """Every file the rig names as ``(what, kind, asset)``: the base's maps, then each
        layer's maps and mask in stack order; ``kind`` is a map kind or ``"mask"``."""
        named = [(f"base {kind}", kind, asset) for kind, asset in self.base.items()]
        for layer in self.layers:
            named += [(f"layer {layer.name!r} {kind}", kind, asset)
                      for kind, asset in layer.maps.items()]
            if layer.mask is not None:
                named.append((f"layer {layer.name!r} mask", "mask", layer.mask.file))
        return named

    @property
    def files(self) -> list[Path]:
        """Every file the rig names (maps and masks), once each: the base's, then each layer's
        in stack order."""
        return list(dict.fromkeys(asset.path for _, _, asset in self.assets()))

    def input_range(self, name: str) -> Interval:
        """The declared range of a custom input; 0..1 for ARKit and FACS inputs."""
        return self.custom_inputs.get(name, STANDARD_RANGE)

    def canonical(self, name: str) -> str | None:
        """The canonical spelling of an input in any of its spellings, or None."""
        return canonical_input(name, self.custom_inputs)

    def evaluate(self, inputs: Mapping[str, np.ndarray | float]) -> dict[str, np.ndarray]:
        """Each layer's weight per frame (stack order) from input values per frame.

        Input names may be in any spelling; names that are not inputs of this rig are
        ignored, inputs absent from ``inputs`` are 0. Weights are clipped to each layer's
        range.
        """
        values: dict[str, np.ndarray] = {}
        for name, value in inputs.items():
            key = self.canonical(name)
            if key is None:
                continue
            if key in values:
                raise InputError(f"input {key!r} is given twice (as {name!r} and another spelling)")
            values[key] = np.atleast_1d(np.asarray(value, dtype=np.float64))
        lengths = {len(v) for v in values.values()}
        if len(lengths) > 1:
            raise InputError(f"inputs have different frame counts: {sorted(lengths)}")
        frames = lengths.pop() if lengths else 1
        limits = {layer.name: layer.range for layer in self.layers}
        computed = evaluate_graph(self.graph, list(self.order), values, frames, limits)
        return {layer.name: computed[layer.name] for layer in self.layers}

    def pose_weights(self, pose: str) -> dict[str, float]:
        """Each layer's weight in a named pose; the error for an unknown pose lists them all."""
        if pose not in self.poses:
            valid = ", ".join(self.poses) or "(none)"
            raise InputError(
                f"{self.path}: unknown pose {pose!r} (poses: {valid})"
                f"{did_you_mean(pose, self.poses)}"
            )
        return {name: float(w[0]) for name, w in self.evaluate(self.poses[pose]).items()}


def _mark(node: Node) -> Mark:
    return Mark(node.start_mark.line + 1, node.start_mark.column + 1)


def _describe(node: Node) -> str:
    if isinstance(node, ScalarNode):
        return repr(node.value)
    return "a list" if isinstance(node, SequenceNode) else "a mapping"


class _Parser:
    """Walks the composed YAML tree, building the rig and collecting problems."""

    def __init__(self, path: Path):
        self.path = path
        self.folder = path.parent
        self.problems: list[Problem] = []
        self.custom: dict[str, Interval] = {}
        self.named: set[str] = set()  # driver and layer names

    def error(self, node: Node | Mark, message: str) -> None:
        mark = node if isinstance(node, Mark) else _mark(node)
        self.problems.append(Problem(self.path, mark.line, mark.column, message))

    # --- scalar shapes --------------------------------------------------------------

    def mapping(
        self, node: Node, what: str, keys: tuple[str, ...], required: tuple[str, ...] = ()
    ) -> dict[str, tuple[Node, Node]] | None:
        """The items of a mapping, by key, in the order written; unknown keys are errors."""
        if not isinstance(node, MappingNode):
            self.error(node, f"{what} must be a mapping, not {_describe(node)}")
            return None
        items: dict[str, tuple[Node, Node]] = {}
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, ScalarNode) else None
            if not isinstance(key, str):
                self.error(key_node, f"{what}: keys must be names, not {_describe(key_node)}")
            elif key in items:
                self.error(key_node, f"{what}: key {key!r} is given twice")
            elif keys and key not in keys:
                self.error(
                    key_node,
                    f"{what}: unknown key {key!r} (expected {', '.join(keys)})"
                    f"{did_you_mean(key, keys)}",
                )
            else:
                items[key] = (key_node, value_node)
        for key in required:
            if key not in items:
                self.error(node, f"{what} has no {key!r}")
        return items

    def number(self, node: Node, what: str) -> float | None:
        if isinstance(node, ScalarNode) and node.tag in (_INT, _FLOAT):
            value = float(_CONSTRUCT.construct_object(node))
            if math.isfinite(value):
                return value
        self.error(node, f"{what} must be a finite number, not {_describe(node)}")
        return None

    def string(self, node: Node, what: str) -> str | None:
        if isinstance(node, ScalarNode) and node.tag == _STR and node.value.strip():
            return node.value.strip()
        self.error(node, f"{what} must be a name or path, not {_describe(node)}")
        return None

    def flag(self, node: Node) -> bool | None:
        if isinstance(node, ScalarNode) and node.tag == _BOOL:
            return bool(_CONSTRUCT.construct_object(node))
        return None

    def pair(self, node: Node, what: str, *, ordered: bool = False,
             distinct: bool = False) -> Interval | None:
        """``[a, b]``; ``ordered`` asks a <= b, ``distinct`` asks a != b."""
        if not isinstance(node, SequenceNode) or len(node.value) != 2:
            self.error(node, f"{what} must be a pair [a, b], not {_describe(node)}")
            return None
        a, b = (self.number(item, what) for item in node.value)
        if a is None or b is None:
            return None
        if ordered and a > b:
            self.error(node, f"{what} [{a:g}, {b:g}] is reversed; expected [low, high]")
            return None
        if distinct and a == b:
            self.error(node, f"{what} [{a:g}, {b:g}] is empty; its ends must differ")
            return None
        return a, b

    def asset(self, node: Node, what: str) -> Asset | None:
        text = self.string(node, what)
        if text is None:
            return None
        return Asset(self.resolve(text), _mark(node))

    def resolve(self, text: str) -> Path:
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

    # --- names and expressions ------------------------------------------------------

    def input_name(self, node: Node, what: str) -> str | None:
        """The canonical spelling of an input name, or None after an error."""
        name = self.string(node, what)
        if name is None:
            return None
        canonical = canonical_input(name, self.custom)
        if canonical is None:
            candidates = [*ARKIT_BLENDSHAPES, *self.custom, *self.named]
            self.error(
                node,
                f"unknown input {name!r} (expected an ARKit blendshape, a FACS action unit "
                f"such as AU4_L, or a name in custom_inputs){did_you_mean(name, candidates)}",
            )
        return canonical

    def reference(self, node: Node) -> Expr:
        name = node.value.strip() if isinstance(node, ScalarNode) else None
        if name in self.named:
            return Ref(name, _mark(node))
        canonical = self.input_name(node, "an input")
        return Const(0.0, _mark(node)) if canonical is None else Ref(canonical, _mark(node))

    def expr(self, node: Node, what: str) -> Expr:
        """A driver expression; after an error, a zero constant so checking goes on."""
        zero = Const(0.0, _mark(node))
        if isinstance(node, ScalarNode):
            if node.tag in (_INT, _FLOAT):
                value = self.number(node, what)
                return zero if value is None else Const(value, _mark(node))
            if node.tag == _STR:
                return self.reference(node)
            self.error(node, f"{what} must be a number, an input name or a mapping, "
                             f"not {_describe(node)}")
            return zero
        if isinstance(node, SequenceNode):
            self.error(node, f"{what} is a list; combine terms with sum, max, min or product, "
                             f"e.g. {{max: [a, b]}}")
            return zero
        items = self.mapping(node, what, (*_SOURCES, *OPS))
        if items is None:
            return zero
        sources = [key for key in items if key in _SOURCES]
        if not sources:
            self.error(node, f"{what} has no source; give one of {', '.join(_SOURCES)}")
            return zero
        for extra in sources[1:]:
            self.error(items[extra][0], f"{what} has two sources ({sources[0]!r} and "
                                        f"{extra!r}); nest one inside the other")
        source = self.source(sources[0], items[sources[0]][1], what)
        ops = []
        for key, (key_node, value_node) in items.items():
            if key in OPS:
                op = self.op(key, key_node, value_node)
                if op is not None:
                    ops.append(op)
        return Chain(source, tuple(ops), _mark(node)) if ops else source

    def source(self, key: str, node: Node, what: str) -> Expr:
        if key == "input":
            if isinstance(node, ScalarNode) and node.tag == _STR:
                return self.reference(node)
            self.error(node, f"input must be a name, not {_describe(node)}")
            return Const(0.0, _mark(node))
        if key == "value":
            value = self.number(node, "value")
            return Const(0.0 if value is None else value, _mark(node))
        if not isinstance(node, SequenceNode) or not node.value:
            self.error(node, f"{key} takes a list of one or more terms, not {_describe(node)}")
            return Const(0.0, _mark(node))
        terms = tuple(self.expr(term, f"a {key} term") for term in node.value)
        return Combine(key, terms, _mark(node))

    def op(self, key: str, key_node: Node, node: Node) -> Op | None:
        """One chain operation with normalised parameters, or None (error, or switched off)."""
        mark = _mark(key_node)
        if key in ("gain", "offset"):
            value = self.number(node, key)
            return None if value is None else Op(key, (value,), mark)
        if key == "gamma":
            value = self.number(node, key)
            if value is not None and value <= 0:
                self.error(node, f"gamma must be above 0, not {value:g}")
                return None
            return None if value is None else Op(key, (value,), mark)
        if key in ("clamp", "ease"):
            flag = self.flag(node)
            if flag is not None:
                return Op(key, STANDARD_RANGE, mark) if flag else None
            ends = self.pair(node, key, ordered=key == "clamp", distinct=key == "ease")
            return None if ends is None else Op(key, ends, mark)
        if key == "remap":
            items = self.mapping(node, "remap", ("from", "to"), required=("from",))
            if not items or "from" not in items:
                return None
            source = self.pair(items["from"][1], "remap from", distinct=True)
            target = self.pair(items["to"][1], "remap to") if "to" in items else STANDARD_RANGE
            if source is None or target is None:
                return None
            return Op(key, (*source, *target), mark)
        if key == "side":
            if isinstance(node, ScalarNode) and node.value in SIDES:
                return Op(key, (node.value,), mark)
            self.error(node, f"side must be positive or negative, not {_describe(node)}")
            return None
        return self.curve(node, mark)

    def curve(self, node: Node, mark: Mark) -> Op | None:
        if not isinstance(node, SequenceNode) or len(node.value) < 2:
            self.error(node, f"curve takes two or more [x, y] points, not {_describe(node)}")
            return None
        points = [self.pair(point, "a curve point") for point in node.value]
        if any(p is None for p in points):
            return None
        xs = tuple(p[0] for p in points)
        for (x0, x1, point) in zip(xs, xs[1:], node.value[1:]):
            if x1 <= x0:
                self.error(point, f"curve x values must increase: {x1:g} follows {x0:g}")
                return None
        return Op("curve", (xs, tuple(p[1] for p in points)), mark)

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
            weight = Const(0.0, _mark(node))
        modes = self.modes(items["modes"][1], what) if "modes" in items else {}
        return Layer(name, maps, mask, weight, span, order, modes)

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
            mark = _mark(node)
            if channel is not None and node.style is None:  # plain scalar: point at the channel
                mark = Mark(mark.line, mark.column + text.rindex(":") + 1)
            return Mask(Asset(self.resolve(path), _mark(node)),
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
                                         f"0, 1, ..., not {_describe(channel_node)}")
        if asset is None:
            return None
        return Mask(asset, channel, _mark(channel_node) if channel_node else asset.mark)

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
                lo, hi = self.custom.get(name, STANDARD_RANGE)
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
                method = resolve(self.string(node["method"], "method") or method)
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
        rig = Rig(self.path, name, method, convention, base, dict(self.custom), drivers,
                  tuple(sorted(layers, key=lambda layer: layer.order)), poses, ())
        return replace(rig, order=tuple(self.check_graph(rig)))

    def layers(self, node: Node) -> list[Layer]:
        if not isinstance(node, SequenceNode) or not node.value:
            self.error(node, f"layers must be a list of one or more layers, not {_describe(node)}")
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


Check = Callable[["Rig"], list[Problem]]


def parse_rig(text: str, path: str | os.PathLike = "<rig>", *, check: Check | None = None) -> Rig:
    """A rig from YAML text; ``path`` names it in errors and anchors its relative paths.

    ``check`` adds problems of its own (:func:`facerig.engine.rigfiles.check_files` checks the
    files the rig names), so one :class:`RigError` lists every problem, each with its
    line and column.
    """
    path = Path(path)
    parser = _Parser(path)
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        raise RigError([Problem(path, line, column, f"not valid YAML: {exc.problem}")]) from None
    if root is None:
        raise RigError([Problem(path, 1, 1, "the rig file is empty")])
    rig = parser.rig(root)
    problems = parser.problems + (check(rig) if rig is not None and check else [])
    if problems or rig is None:
        raise RigError(problems)
    return rig


def load_rig(path: str | os.PathLike, *, check: Check | None = None) -> Rig:
    """Read a rig file and check it, as :func:`parse_rig` does."""
    try:
        text = read_bytes(path, "rig file").decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: exists but is not UTF-8 text ({exc.reason})") from None
    return parse_rig(text, path, check=check)
