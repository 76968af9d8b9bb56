"""A rig's maps loaded once: :class:`LayerStack` reads, decodes and checks every map and
mask a rig names, and keeps each layer cropped to its region.

A UDIM rig is composited tile by tile, one stack per tile: :meth:`LayerStack.from_rig`
takes the rig of one tile (:meth:`~facerig.rig.Rig.tile`), where a layer the tile lacks
has no maps and an empty region.

Every file is read once however many layers name it, and each problem (a file missing or
unreadable, a normal map that does not decode, a mask channel the file lacks, a size that
differs from the base normal map) is reported where the rig names the file; all of them
are raised together in one :class:`~facerig.rig.RigError`. Albedo is decoded from sRGB to
linear light here, once; roughness and cavity are the first channel, as data.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.io.mapfiles import mask_channel, read_normals
from facerig.maps.channels import channel_list
from facerig.maps.blend import resolve
from facerig.maps.colour import srgb_to_linear
from facerig.maps.modes import DEFAULT_MODE, MODES
from facerig.engine.layers import StackLayer
from facerig.engine.packed import pack_layers
from facerig.engine.regions import empty_region, region_of
from facerig.rig import MAP_KINDS, Asset, Layer, Problem, Rig, RigError

__all__ = ["LayerStack"]

#: The channels besides normals a rig may name; each layer applies them by its mode.
COLOUR_KINDS = tuple(kind for kind in MAP_KINDS if kind != "normal")


def _size(shape: tuple[int, ...]) -> str:
    return f"{shape[1]}x{shape[0]}"


class _Reader:
    """Reads each file once, keeps it while a later asset still needs it, and collects the
    problems, each placed where the rig names the file."""

    def __init__(self, rig: Rig, plan: Iterable[tuple[str, Asset]], repair: bool):
        self.rig = rig
        self.repair = repair
        self.problems: list[Problem] = []
        self.paths: dict[Path, None] = {}  # every file read, in order
        self._uses = Counter(self._key(kind, asset) for kind, asset in plan)
        self._read: dict[tuple[Path, bool], np.ndarray | str] = {}
        self.shape: tuple[int, int] | None = None
        self.reference: Path | None = None

    @staticmethod
    def _key(kind: str, asset: Asset) -> tuple[Path, bool]:
        return asset.path, kind == "normal"

    def report(self, mark: object, message: str) -> None:
        line, column = (mark.line, mark.column) if mark else (1, 1)
        self.problems.append(Problem(self.rig.path, line, column, message))

    def take(self, what: str, kind: str, asset: Asset) -> np.ndarray | None:
        """The pixels of ``asset`` (decoded normals for ``kind == "normal"``), size-checked
        against the base normal map; None, with the problem reported, when unusable."""
        key = self._key(kind, asset)
        if key not in self._read:
            self.paths[asset.path] = None
            try:
                if kind == "normal":
                    self._read[key] = read_normals(asset.path, convention=self.rig.convention,
                                                   repair=self.repair)
                else:
                    self._read[key] = read_image(asset.path)
            except InputError as exc:
                self._read[key] = str(exc)
        value = self._read[key]
        self._uses[key] -= 1
        if self._uses[key] <= 0 and not isinstance(value, str):
            self._read[key] = value[:0, :0]  # the last use: keep no pixels, only the failure
        if isinstance(value, str):
            self.report(asset.mark, value)
            return None
        if self.shape is None:
            self.shape, self.reference = value.shape[:2], asset.path
        elif value.shape[:2] != self.shape:
            self.report(asset.mark, f"{what} {asset.path} is {_size(value.shape)} but the base "
                                    f"normal map {self.reference} is {_size(self.shape)}")
            return None
        return value

    def channel(self, what: str, kind: str, asset: Asset) -> np.ndarray | None:
        """The ``kind`` map of ``asset`` as the engine holds it (see :class:`StackLayer`)."""
        pixels = self.take(what, kind, asset)
        if pixels is None or kind == "normal":
            return pixels
        if kind == "albedo":
            if pixels.shape[2] < 3:
                count = pixels.shape[2]
                self.report(asset.mark, f"{what} {asset.path} has {count} channel(s) "
                                        f"({channel_list(count)}); an albedo map needs R, G, B")
                return None
            return srgb_to_linear(np.ascontiguousarray(pixels[..., :3]))
        return np.ascontiguousarray(pixels[..., 0])

    def mask(self, layer: Layer) -> np.ndarray | None:
        """The layer's mask channel (float32 0..1); None when it has none or it is unusable."""
        mask = layer.mask
        pixels = self.take(f"layer {layer.name!r} mask", "mask", mask.file)
        if pixels is None:
            return None
        count = pixels.shape[2]
        if mask.index >= count:
            self.report(mask.channel_mark, f"layer {layer.name!r} mask channel {mask.channel!r} "
                                           f"does not exist: {mask.file.path} has {count} "
                                           f"({channel_list(count)})")
            return None
        try:
            return mask_channel(pixels, mask.index, mask.file.path)
        except InputError as exc:
            self.report(mask.file.mark, str(exc))
            return None


class LayerStack:
    """Every map of a rig, read and checked once: the base's, and each layer's cropped to
    its region. Build one with :meth:`from_rig` (or :meth:`from_maps` for arrays);
    :func:`~facerig.engine.composite` turns it and a frame's weights into that frame's maps.

    ``method`` is the blend method's canonical name, resolved once; ``rig`` is None for a
    stack built from arrays.
    """

    def __init__(self, base: dict[str, np.ndarray], layers: Sequence[StackLayer], *,
                 method: str, rig: Rig | None = None, files: Sequence[Path] = ()):
        self.rig = rig
        self.method = resolve(method)
        self.base = base
        self.shape: tuple[int, int] = base["normal"].shape[:2]
        layers, self.packed = pack_layers(layers, self.shape)
        self.layers = tuple(layers)
        self.channels: tuple[str, ...] = tuple(kind for kind in MAP_KINDS if kind in base)
        self._files = list(files)

    @property
    def source(self) -> str:
        """What the stack was built from, as errors name it."""
        return str(self.rig.path) if self.rig is not None else "the stack"

    @classmethod
    def from_maps(cls, base: np.ndarray, layers: Sequence[np.ndarray], *, method: str,
                  masks: Sequence[np.ndarray | None] | None = None,
                  names: Sequence[str] | None = None,
                  colour: Mapping[str, tuple[np.ndarray, Sequence[np.ndarray | None]]]
                  | None = None,
                  modes: Mapping[str, Sequence[str]] | None = None) -> LayerStack:
        """A stack of decoded arrays: a base normal map and layers of one size, masks HxW
        0..1 or None, named ``names`` (default ``"1"``, ``"2"``, ...).

        ``colour`` maps a colour channel (``albedo`` linear HxWx3, ``roughness``/``cavity``
        HxW) to its base map and each layer's map (None: that layer has none); ``modes``
        gives each layer's mode for it (default multiply).
        """
        count = len(layers)
        masks = [None] * count if masks is None else list(masks)
        names = [str(i + 1) for i in range(count)] if names is None else list(names)
        colour = dict(colour or {})
        modes = dict(modes or {})
        if len(masks) != count or len(names) != count:
            raise InputError(f"{count} layer(s) but {len(masks)} mask(s) and {len(names)} name(s)")
        unmapped = [kind for kind in modes if kind not in colour]
        if unmapped:
            raise InputError(f"modes for {unmapped[0]} but no {unmapped[0]} maps")
        for kind, (_, maps) in colour.items():
            if kind not in COLOUR_KINDS:
                raise InputError(f"{kind!r} is not a colour channel; channels: "
                                 f"{', '.join(COLOUR_KINDS)}")
            modes[kind] = list(modes.get(kind, [DEFAULT_MODE] * count))
            if len(maps) != count or len(modes[kind]) != count:
                raise InputError(f"{count} layer(s) but {len(maps)} {kind} map(s) and "
                                 f"{len(modes[kind])} mode(s)")
            unknown = [mode for mode in modes[kind] if mode not in MODES]
            if unknown:
                raise InputError(f"{kind} mode {unknown[0]!r} is not one of {', '.join(MODES)}")
        base = np.asarray(base, dtype=np.float32)
        shape = base.shape[:2]
        held = {"normal": base}
        for kind, (values, _) in colour.items():
            held[kind] = np.ascontiguousarray(values, dtype=np.float32)
            if held[kind].shape[:2] != shape:
                raise InputError(f"base {kind} is not the base's size {_size(shape)}")
        stacked = []
        for i, (name, layer, mask) in enumerate(zip(names, layers, masks)):
            layer = np.asarray(layer, dtype=np.float32)
            if layer.shape != base.shape or (mask is not None and np.shape(mask) != shape):
                raise InputError(f"layer {name!r} is not the base's size {_size(shape)}")
            mask = None if mask is None else np.clip(np.asarray(mask, dtype=np.float32), 0, 1)
            region = region_of(mask, shape)
            box = region.rows, region.cols
            maps = {"normal": np.ascontiguousarray(layer[box])}
            for kind, (values, layer_maps) in colour.items():
                if layer_maps[i] is not None:
                    values = np.asarray(layer_maps[i], dtype=np.float32)
                    if values.shape != held[kind].shape:
                        raise InputError(f"layer {name!r} {kind} is not the base {kind}'s shape "
                                         f"{held[kind].shape}")
                    maps[kind] = np.ascontiguousarray(values[box])
            stacked.append(StackLayer(name, region, maps,
                                      {kind: modes[kind][i] for kind in modes}))
        return cls(held, stacked, method=method)

    def files(self) -> list[Path]:
        """Every file read to build the stack, once each, in the order read."""
        return list(self._files)

    @property
    def nbytes(self) -> int:
        """Bytes the stack holds: base maps, cropped layer maps and regions."""
        held = sum(array.nbytes for array in self.base.values())
        for layer in self.layers:
            held += layer.region.nbytes + sum(array.nbytes for array in layer.maps.values())
        return held

    def check_channels(self, channels: Sequence[str] | None) -> tuple[str, ...]:
        """``channels`` (None: all held) as a tuple; the error names any the stack lacks."""
        if channels is None:
            return self.channels
        missing = [kind for kind in channels if kind not in self.channels]
        if missing:
            raise InputError(f"{self.source}: the base has no {', '.join(missing)} map; "
                             f"channels it has: {', '.join(self.channels)}")
        return tuple(dict.fromkeys(channels))

    @classmethod
    def from_rig(cls, rig: Rig, *, channels: Sequence[str] | None = None,
                 repair: bool = False) -> LayerStack:
        """Load ``rig``'s maps for ``channels`` (default: normal and every kind the base
        names); ``repair`` fixes unusable normal texels instead of refusing them. A UDIM
        rig is refused: a stack holds one tile, ``rig.tile(number)``'s."""
        if rig.tiles:
            raise InputError(f"{rig.path}: its maps are UDIM tiles "
                             f"({', '.join(map(str, rig.tiles))}); this reads one map per "
                             f"channel, as yet: bake, pose and validate read UDIM rigs, tile "
                             f"by tile")
        if channels is None:
            kinds = ["normal", *(kind for kind in COLOUR_KINDS if kind in rig.base)]
        else:
            unknown = [kind for kind in channels if kind not in MAP_KINDS]
            if unknown:
                raise InputError(f"unknown channel {unknown[0]!r}; channels: "
                                 f"{', '.join(MAP_KINDS)}")
            lacking = [kind for kind in channels if kind not in rig.base]
            if lacking:
                raise InputError(f"{rig.path}: the base has no {', '.join(lacking)} map; "
                                 f"channels it has: {', '.join(rig.base)}")
            kinds = ["normal", *(kind for kind in COLOUR_KINDS if kind in channels)]
        stack, problems = cls._load(rig, kinds, repair)
        if problems:
            raise RigError(problems)
        return stack

    @classmethod
    def check(cls, rig: Rig) -> list[Problem]:
        """Every problem with the files ``rig`` names (all kinds, the layers' included even
        where the base lacks that kind), in file order, each once (a file every UDIM tile
        shares is read in each); none when all are usable."""
        problems: dict[Problem, None] = {}
        for tile_rig in rig.per_tile().values():
            problems.update(dict.fromkeys(cls._load(tile_rig, list(MAP_KINDS), repair=False)[1]))
        return sorted(problems, key=lambda p: (p.line, p.column))

    @classmethod
    def _load(cls, rig: Rig, kinds: Sequence[str],
              repair: bool) -> tuple[LayerStack | None, list[Problem]]:
        named = [(kind, rig.base[kind]) for kind in MAP_KINDS if kind in kinds and kind in rig.base]
        plan = list(named)  # the base normal map first: every size is checked against it
        for layer in rig.layers:
            if layer.mask is not None:
                plan.append(("mask", layer.mask.file))
            plan += [(kind, asset) for kind, asset in layer.maps.items() if kind in kinds]
        reader = _Reader(rig, plan, repair)
        base = {kind: reader.channel(f"base {kind}", kind, asset) for kind, asset in named}
        layers = []
        for layer in rig.layers:
            if not layer.maps:  # absent from this UDIM tile: changes nothing
                if reader.shape is not None:
                    layers.append(StackLayer(layer.name, empty_region(reader.shape), {}))
                continue
            mask = None if layer.mask is None else reader.mask(layer)
            region = None if reader.shape is None else region_of(mask, reader.shape)
            maps = {}
            for kind, asset in layer.maps.items():
                if kind not in kinds:
                    continue
                full = reader.channel(f"layer {layer.name!r} {kind}", kind, asset)
                if full is not None and region is not None:
                    maps[kind] = np.ascontiguousarray(full[region.rows, region.cols])
            if region is not None:
                modes = {kind: layer.mode(kind) for kind in maps if kind != "normal"}
                layers.append(StackLayer(layer.name, region, maps, modes))
        if reader.problems or base.get("normal") is None:
            return None, reader.problems
        base = {kind: array for kind, array in base.items() if array is not None}
        return (cls(base, layers, method=rig.method, rig=rig, files=list(reader.paths)),
                reader.problems)
