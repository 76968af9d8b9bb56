"""What a rig is once read: its layers, their maps and masks (per UDIM tile where their
paths hold ``<UDIM>``), named drivers and poses.

These are plain frozen records; :mod:`facerig.rig.parse` builds them from YAML and
:mod:`facerig.rig.drivers` evaluates their expressions.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from facerig.curves.names import canonical_input, standard_range
from facerig.errors import InputError, did_you_mean
from facerig.io.sequences import fill_tile
from facerig.io.yamltree import Mark, ProblemsError
from facerig.maps.channels import CHANNEL_NAMES
from facerig.maps.modes import DEFAULT_MODE
from facerig.rig.drivers import Expr, Interval, evaluate, evaluate_graph, references

__all__ = ["MAP_KINDS", "STANDARD_RANGE", "WEIGHT_SOURCES", "RigError", "Asset", "Mask",
           "Tension", "Layer", "Rig"]

#: The maps a layer or the base may name; ``normal`` is required.
MAP_KINDS = ("normal", "albedo", "roughness", "cavity")
#: The range of every ARKit and FACS input, and of a layer weight unless declared.
STANDARD_RANGE: Interval = (0.0, 1.0)
#: Where a rig's layer weights come from (``weights_from``): its drivers (the default), or
#: the strain of each frame's deformed head for every layer with ``tension``.
WEIGHT_SOURCES = ("drivers", "tension")


class RigError(ProblemsError):
    """A rig file with problems; ``problems`` lists every one, in file order."""


@dataclass(frozen=True)
class Asset:
    """A file the rig names, resolved against the rig's folder, and where it was named;
    ``tiles`` are the UDIM tiles on disk of a path holding ``<UDIM>`` (none: one file)."""

    path: Path
    mark: Mark = field(compare=False)
    tiles: tuple[int, ...] = ()

    def in_tile(self, tile: int) -> Asset:
        """The asset as tile ``tile`` reads it: its tile's file, or itself without tiles."""
        if not self.tiles:
            return self
        return Asset(fill_tile(self.path, tile), self.mark)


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
class Tension:
    """A layer's weight measured from the deformed head (tension mode): ``gain`` times the
    area- and mask-weighted mean compression of the frame's triangles, clamped to 0..1
    (docs/folds-and-tension.md)."""

    gain: float
    mark: Mark = field(compare=False)


@dataclass(frozen=True)
class Layer:
    """A wrinkle layer: its maps, region mask, weight expression and weight range. In the
    rig of one UDIM tile (:meth:`Rig.tile`), a layer the tile lacks has no maps.
    ``tension``, where given, weighs the layer from the head's strain in tension mode."""

    name: str
    maps: dict[str, Asset]
    mask: Mask | None
    weight: Expr
    range: Interval = STANDARD_RANGE
    order: int = 0
    modes: dict[str, str] = field(default_factory=dict)
    tension: Tension | None = None

    def mode(self, kind: str) -> str:
        """How this layer's ``kind`` map (albedo, roughness, cavity) applies: its mode."""
        return self.modes.get(kind, DEFAULT_MODE)

    def in_tile(self, tile: int) -> Layer:
        """The layer in UDIM tile ``tile``: its maps and mask that tile's files, or, where
        its normal map has no such tile, no maps and no mask (absent: it changes nothing)."""
        normal = self.maps.get("normal")
        if normal is not None and normal.tiles and tile not in normal.tiles:
            return replace(self, maps={}, mask=None)
        mask = None if self.mask is None else replace(self.mask,
                                                      file=self.mask.file.in_tile(tile))
        return replace(self, maps={k: a.in_tile(tile) for k, a in self.maps.items()}, mask=mask)


@dataclass(frozen=True)
class Rig:
    """A parsed, valid rig. ``layers`` are in stack order, coarse to fine; ``shapes`` are
    the head shapes whose weight the rig gives itself, each an expression (the others
    follow the take's input of their name). A rig whose base normal map holds ``<UDIM>``
    has :attr:`tiles`, and :meth:`tile` gives the one-tile rig of each. ``head`` is the
    head the rig is made for, and ``weights_from`` one of :data:`WEIGHT_SOURCES`: in
    ``tension`` mode a layer with :class:`Tension` is weighed from that head's strain."""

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
    shapes: dict[str, Expr] = field(default_factory=dict)
    head: Asset | None = None
    weights_from: str = "drivers"

    @property
    def tension_layers(self) -> tuple[Layer, ...]:
        """The layers with ``tension``, in stack order."""
        return tuple(layer for layer in self.layers if layer.tension is not None)

    @property
    def tiles(self) -> tuple[int, ...]:
        """The rig's UDIM tiles, its base normal map's; none for a rig of one tile."""
        return self.base["normal"].tiles

    def tile(self, tile: int) -> Rig:
        """The one-tile rig of UDIM tile ``tile``: every ``<UDIM>`` path made that tile's
        file, each layer as :meth:`Layer.in_tile` has it. Weights and drivers are the rig's."""
        if tile not in self.tiles:
            raise InputError(f"{self.path}: no tile {tile}; its tiles are "
                             f"{', '.join(map(str, self.tiles)) or '(none: no <UDIM> maps)'}")
        return replace(self, base={k: a.in_tile(tile) for k, a in self.base.items()},
                       layers=tuple(layer.in_tile(tile) for layer in self.layers))

    def per_tile(self) -> dict[int | None, Rig]:
        """Each UDIM tile's rig (:meth:`tile`) by tile; ``{None: self}`` for a rig of one
        tile, so callers treat both alike."""
        return {tile: self.tile(tile) for tile in self.tiles} if self.tiles else {None: self}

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
            ref.name for expr in (*graph.values(), *self.shapes.values())
            for ref in references(expr) if ref.name not in graph
        )
        return list(seen)

    def assets(self) -> list[tuple[str, str, Asset]]:
        """Every file the rig names as ``(what, kind, asset)``: the base's maps, then each
        layer's maps and mask in stack order; ``kind`` is a map kind or ``"mask"``. Paths
        keep their ``<UDIM>``: ``tile(N).assets()`` names tile N's files."""
        named = [(f"base {kind}", kind, asset) for kind, asset in self.base.items()]
        for layer in self.layers:
            named += [(f"layer {layer.name!r} {kind}", kind, asset)
                      for kind, asset in layer.maps.items()]
            if layer.mask is not None:
                named.append((f"layer {layer.name!r} mask", "mask", layer.mask.file))
        return named

    def tile_assets(self) -> list[tuple[str, str, Asset]]:
        """:meth:`assets` of each UDIM tile's rig in turn (:meth:`per_tile`), each naming
        its tile's files; the rig's own for a rig of one tile."""
        return [item for rig in self.per_tile().values() for item in rig.assets()]

    @property
    def files(self) -> list[Path]:
        """Every file the rig names (maps and masks), once each: the base's, then each layer's
        in stack order, tile by tile for a UDIM rig."""
        return list(dict.fromkeys(asset.path for _, _, asset in self.tile_assets()))

    def input_range(self, name: str) -> Interval:
        """The declared range of a custom input; 0..1 for ARKit and FACS inputs, -1..1 for
        head and eye rotations."""
        return self.custom_inputs.get(name) or standard_range(name)

    def canonical(self, name: str) -> str | None:
        """The canonical spelling of an input in any of its spellings, or None."""
        return canonical_input(name, self.custom_inputs)

    def _values(self, inputs: Mapping[str, np.ndarray | float]
                ) -> tuple[dict[str, np.ndarray], int]:
        """Inputs by canonical name, each checked finite, and their frame count."""
        values: dict[str, np.ndarray] = {}
        for name, value in inputs.items():
            key = self.canonical(name)
            if key is None:
                continue
            if key in values:
                raise InputError(f"input {key!r} is given twice (as {name!r} and another spelling)")
            values[key] = np.atleast_1d(np.asarray(value, dtype=np.float64))
            bad = np.flatnonzero(~np.isfinite(values[key]))
            if bad.size:
                raise InputError(f"input {name!r} is {values[key][bad[0]]} at frame index "
                                 f"{bad[0]} ({bad.size} such); expected finite numbers")
        lengths = {len(v) for v in values.values()}
        if len(lengths) > 1:
            raise InputError(f"inputs have different frame counts: {sorted(lengths)}")
        return values, lengths.pop() if lengths else 1

    def _graph(self, values: dict[str, np.ndarray], frames: int) -> dict[str, np.ndarray]:
        limits = {layer.name: layer.range for layer in self.layers}
        with np.errstate(over="ignore", invalid="ignore"):
            computed = evaluate_graph(self.graph, list(self.order), values, frames, limits)
        for layer in self.layers:
            bad = np.flatnonzero(~np.isfinite(computed[layer.name]))
            if bad.size:  # inputs outside the ranges the rig was proved on can overflow
                raise InputError(f"{self.path}: layer {layer.name!r} weight overflows at frame "
                                 f"index {bad[0]} ({bad.size} such): its inputs leave their "
                                 f"declared ranges")
        return computed

    def evaluate(self, inputs: Mapping[str, np.ndarray | float]) -> dict[str, np.ndarray]:
        """Each layer's weight per frame (stack order) from input values per frame.

        Input names may be in any spelling; names that are not inputs of this rig are
        ignored, inputs absent from ``inputs`` are 0. Weights are clipped to each layer's
        range.
        """
        values, frames = self._values(inputs)
        computed = self._graph(values, frames)
        return {layer.name: computed[layer.name] for layer in self.layers}

    def evaluate_shapes(self, inputs: Mapping[str, np.ndarray | float]
                        ) -> dict[str, np.ndarray]:
        """The weight per frame of each head shape in :attr:`shapes`, from input values per
        frame (as :meth:`evaluate` takes them); a shape's expression may name inputs,
        drivers and layers (their clipped weights). Not clipped: a shape may overshoot."""
        values, frames = self._values(inputs)
        known = {**values, **self._graph(values, frames)}
        shapes = {}
        for name, expr in self.shapes.items():
            with np.errstate(over="ignore", invalid="ignore"):
                shapes[name] = evaluate(expr, known, frames)
            bad = np.flatnonzero(~np.isfinite(shapes[name]))
            if bad.size:
                raise InputError(f"{self.path}: shape {name!r} weight overflows at frame "
                                 f"index {bad[0]} ({bad.size} such)")
        return shapes

    def pose_weights(self, pose: str) -> dict[str, float]:
        """Each layer's weight in a named pose; the error for an unknown pose lists them all."""
        if pose not in self.poses:
            valid = ", ".join(self.poses) or "(none)"
            raise InputError(
                f"{self.path}: unknown pose {pose!r} (poses: {valid})"
                f"{did_you_mean(pose, self.poses)}"
            )
        return {name: float(w[0]) for name, w in self.evaluate(self.poses[pose]).items()}

