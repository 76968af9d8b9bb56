"""Tension mode: layer weights measured from each frame's deformed head, not through
drivers, so the strain of the actual combination of shapes decides how far a layer folds.

A layer with ``tension: {gain: G}`` weighs ``clamp(G m, 0, 1)``, where ``m`` is the mean
compression (``max(0, -ln s2)``, :mod:`facerig.heads.strain`) over the head's triangles,
each weighted by its rest area times the layer's mask at its UV centroid
(docs/folds-and-tension.md, "Tension mode"). Everything that does not change from frame
to frame (each triangle's rest frame, its mask weight per layer, which triangles any
shape can move) is found once, so a frame costs one deformation and one strain pass over
the triangles a masked layer can see.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

import numpy as np

from facerig.curves.curve import Curve
from facerig.errors import InputError, located
from facerig.heads import Head, deform, load_head
from facerig.heads.frames import shape_weights
from facerig.heads.materials import udim_tiles
from facerig.heads.strain import StrainPlan, head_plan
from facerig.io.mapfiles import read_mask
from facerig.io.sequences import frames_on_disk, parse_sequence
from facerig.rig.schema import Layer, Rig
from facerig.rig.weights import Weigh, WeightTable, rig_weights

__all__ = ["FACE_TILE", "centroid_mask", "rig_masks", "TensionPlan", "fit_gains", "rig_head",
           "read_rig_head", "tension_table", "mesh_sequence_table", "weigher"]

#: The UDIM tile a rig without tiles covers: u and v in 0..1.
FACE_TILE = 1001


def _centroids(head: Head) -> tuple[np.ndarray, np.ndarray]:
    """Each triangle's UV centroid and its UDIM tile number."""
    corners = head.uv[head.faces]
    return corners.astype(np.float64).mean(axis=1), udim_tiles(corners)


def centroid_mask(head: Head, mask: np.ndarray | None, tile: int = FACE_TILE) -> np.ndarray:
    """Per triangle of ``head``, ``mask`` (HxW, 0..1) read bilinearly at the triangle's UV
    centroid, for the triangles whose centroid lies in UDIM tile ``tile`` (0 elsewhere);
    texel centres, rows growing downward, v up. No mask is 1 across the tile."""
    from scipy.ndimage import map_coordinates

    centre, tiles = _centroids(head)
    inside = tiles == tile
    values = np.zeros(len(head.faces))
    if mask is None:
        values[inside] = 1.0
        return values
    mask = np.asarray(mask, np.float64)
    height, width = mask.shape
    local = centre[inside] - np.floor(centre[inside])
    rows = (1.0 - local[:, 1]) * height - 0.5
    cols = local[:, 0] * width - 0.5
    values[inside] = map_coordinates(mask, [rows, cols], order=1, mode="nearest")
    return np.clip(values, 0.0, 1.0)


def _layer_mask(head: Head, layer: Layer, tile: int) -> np.ndarray:
    if layer.maps.get("normal") is None:  # the layer is absent from this tile
        return np.zeros(len(head.faces))
    pixels = None if layer.mask is None else read_mask(layer.mask.file.path, layer.mask.channel)
    return centroid_mask(head, pixels, tile)


def rig_masks(rig: Rig, head: Head) -> dict[str, np.ndarray]:
    """Per layer with ``tension``, its mask's value at each of ``head``'s triangles: read in
    each triangle's UDIM tile for a rig with tiles, in tile 1001 for one without."""
    masks = {}
    for layer in rig.tension_layers:
        if rig.tiles:
            masks[layer.name] = sum(
                _layer_mask(head, next(item for item in rig.tile(tile).layers
                                       if item.name == layer.name), tile)
                for tile in rig.tiles)
        else:
            masks[layer.name] = _layer_mask(head, layer, FACE_TILE)
    return masks


class TensionPlan:
    """The tension weights of one head's frames for a set of layers.

    ``masks`` gives each layer's mask value per triangle (:func:`centroid_mask`) and
    ``gains`` its gain. Built once; :meth:`compression` and :meth:`weights` then cost a
    strain pass over only the triangles that some shape moves and some mask covers (the
    rest keep their rest shape: zero compression, still counted in each mean's area), or
    with ``moving_only`` False every triangle a mask covers (frames of a mesh sequence,
    which may move any vertex).
    """

    def __init__(self, head: Head, masks: Mapping[str, np.ndarray],
                 gains: Mapping[str, float], *, moving_only: bool = True):
        if set(masks) != set(gains):
            raise InputError(f"tension layers {sorted(masks)} and gains {sorted(gains)} differ")
        self.head, self.names = head, tuple(masks)
        self.gains = np.array([gains[name] for name in self.names], np.float64)
        rest = head_plan(head)
        weight = np.stack([np.asarray(masks[name], np.float64) for name in self.names]) \
            if self.names else np.zeros((0, len(head.faces)))
        if weight.shape[1:] != (len(head.faces),):
            raise InputError(f"{head.source}: a mask has {weight.shape[1]} triangle values for "
                             f"{len(head.faces)} triangles")
        weight = weight * (rest.area * rest.rest_valid)
        total = weight.sum(axis=1)
        empty = [name for name, t in zip(self.names, total) if t <= 0]
        if empty:
            raise InputError(f"{head.source}: the mask of layer {empty[0]!r} covers none of "
                             f"the head's triangles (in its UV tiles), so it has no "
                             f"compression to measure")
        moved = np.zeros(len(head.positions), bool)
        for indices in head.shapes.indices:
            moved[indices] = True
        moving = moved[rest.faces].any(axis=1) if moving_only else True
        self.triangles = np.flatnonzero(moving & (weight > 0).any(axis=0))
        self.matrix = weight[:, self.triangles] / total[:, None]
        self.plan = StrainPlan(head.positions, rest.faces[self.triangles],
                               head.uv[head.faces[self.triangles]])

    def compression(self, vertices: np.ndarray) -> np.ndarray:
        """Each layer's area- and mask-weighted mean compression of one frame's deformed
        source vertices (Vx3)."""
        if not len(self.triangles):
            return np.zeros(len(self.names))
        return self.matrix @ self.plan(vertices).compression

    def weights(self, shape_weights: np.ndarray) -> dict[str, np.ndarray]:
        """Each layer's tension weight, ``clip(gain * m, 0, 1)``, at each frame of
        ``shape_weights`` (frames x shapes, in the head's shape order)."""
        frames = np.atleast_2d(np.asarray(shape_weights, np.float32))
        means = np.array([self.compression(deform(self.head, row)) for row in frames])
        means = means.reshape(len(frames), len(self.names))
        weights = np.clip(means * self.gains, 0.0, 1.0)
        return {name: weights[:, k] for k, name in enumerate(self.names)}

    @classmethod
    def of_rig(cls, rig: Rig, head: Head, *, moving_only: bool = True) -> TensionPlan:
        """The plan of ``rig``'s layers with ``tension`` on ``head``; a layer whose mask
        covers none of the head's triangles is told at its ``tension`` line."""
        masks = rig_masks(rig, head)
        for layer in rig.tension_layers:
            if not masks[layer.name].any():
                mark = layer.tension.mark
                raise InputError(f"{located(rig.path, mark.line, mark.column)}: layer "
                                 f"{layer.name!r} has tension, but its mask covers none of "
                                 f"{head.source}'s triangles (read at their UV centroids)")
        return cls(head, masks, {layer.name: layer.tension.gain for layer in rig.tension_layers},
                   moving_only=moving_only)


def fit_gains(head: Head, masks: Mapping[str, np.ndarray],
              shapes: Mapping[str, Sequence[str]]) -> dict[str, float]:
    """Each layer's tension gain, ``1 / m``, where ``m`` is its mean compression with the
    strongest of its ``shapes`` (head shape names) at weight 1 and the others at 0: the
    layer reaches weight 1 where its shape reaches full strength."""
    plan = TensionPlan(head, masks, dict.fromkeys(masks, 1.0))
    strongest = dict.fromkeys(masks, 0.0)
    for shape in dict.fromkeys(name for names in shapes.values() for name in names):
        weights = np.zeros(len(head.shapes), np.float32)
        weights[head.shape_index(shape)] = 1.0
        means = dict(zip(plan.names, plan.compression(deform(head, weights))))
        for layer in strongest:
            if shape in shapes.get(layer, ()):
                strongest[layer] = max(strongest[layer], float(means[layer]))
    for layer, m in strongest.items():
        if m <= 0:
            named = ", ".join(shapes.get(layer, ())) or "(no shape)"
            raise InputError(f"{head.source}: none of {named} compresses the skin under "
                             f"layer {layer!r}'s mask")
    return {layer: 1.0 / m for layer, m in strongest.items()}


def rig_head(rig: Rig, head: str | os.PathLike | None = None) -> Head:
    """The head tension mode measures: ``head`` where given (a path as the user wrote
    it), else the rig's ``head``; a rig with no layer to weigh that way is refused first."""
    if not rig.tension_layers:
        raise InputError(f"{rig.path}: no layer has tension: {{gain: G}}, so there is no "
                         f"weight to measure from the head")
    if head is not None:
        return load_head(head)
    if rig.head is None:
        raise InputError(f"{rig.path}: the rig names no head (head: PATH); give the head "
                         f"to measure")
    return read_rig_head(rig)


def read_rig_head(rig: Rig) -> Head:
    """The head the rig's ``head`` names, read; a problem with it is told at that line."""
    try:
        return load_head(rig.head.path)
    except InputError as exc:
        mark = rig.head.mark
        raise InputError(f"{located(rig.path, mark.line, mark.column)}: head: {exc}") from None


def tension_table(rig: Rig, head: Head, curves: Mapping[str, Curve], fps: float, *,
                  frames: np.ndarray | None = None, source: str = "the curves",
                  plan: TensionPlan | None = None) -> WeightTable:
    """:func:`~facerig.rig.weights.rig_weights`' table with each layer that has
    ``tension`` weighed from ``head`` deformed by the curves (the head's shapes pair with
    the curves by name, or follow the rig's ``shapes``); the other layers keep their
    drivers."""
    table = rig_weights(rig, curves, fps, frames=frames, source=source)
    shapes = shape_weights(head.shapes.names, curves, fps, table.frames, rig=rig,
                           source=source)
    if not any(shapes.match.drivers) and not shapes.match.by_rig:
        raise InputError(f"{source}: none of its curves drives a shape of {head.source}, so "
                         f"the head never moves and every tension weight is 0")
    measured = (plan or TensionPlan.of_rig(rig, head)).weights(shapes.weights)
    return replace(table, weights={name: measured.get(name, weight)
                                   for name, weight in table.weights.items()})


def mesh_sequence_table(rig: Rig, head: Head, meshes: str | os.PathLike, fps: float, *,
                        frames: Sequence[int] | None = None,
                        report: Callable[[str], None] | None = None) -> WeightTable:
    """Each tension layer's weight at each frame of a mesh sequence (``meshes``, a template
    such as ``head.####.obj``: one OBJ, PLY or glTF file a frame, the vertices ``head``'s
    neutral numbers, in its order), measured against ``head``'s neutral: no curves, no
    shapes. ``frames`` defaults to those on disk; ``seconds`` are frame / ``fps``. A layer
    without ``tension`` has no curves to be driven by and weighs 0, which ``report`` is
    told."""
    sequence = parse_sequence(meshes)
    if frames is None:
        frames = frames_on_disk(sequence)
        if not frames:
            raise InputError(f"{meshes}: no frame of the sequence is on disk")
    frames = list(frames)
    missing = [f for f in frames if not sequence.path(f).is_file()]
    if missing:
        raise InputError(f"{sequence.path(missing[0])}: frame {missing[0]} of {meshes} is "
                         f"missing ({len(missing)} of {len(frames)} frames are)")
    plan = TensionPlan.of_rig(rig, head, moving_only=False)
    means = np.zeros((len(frames), len(plan.names)))
    for row, frame in enumerate(frames):
        path = sequence.path(frame)
        mesh = load_head(path)
        if mesh.positions.shape != head.positions.shape:
            raise InputError(f"{path}: {len(mesh.positions):,} vertices, but {head.source} "
                             f"has {len(head.positions):,}; a mesh sequence keeps the "
                             f"head's vertices, in its order")
        means[row] = plan.compression(mesh.positions)
    measured = np.clip(means * plan.gains, 0.0, 1.0)
    driven = [layer.name for layer in rig.layers if layer.name not in plan.names]
    if driven and report is not None:
        report(f"{meshes}: {len(driven)} layer(s) without tension weigh 0, with no curves to "
               f"drive them: {', '.join(driven)}")
    frame_numbers = np.asarray(frames, np.int64)
    weights = {layer.name: (measured[:, plan.names.index(layer.name)]
                            if layer.name in plan.names else np.zeros(len(frames)))
               for layer in rig.layers}
    return WeightTable(frame_numbers, frame_numbers / float(fps), {}, weights)


def weigher(head: str | os.PathLike | None = None, *, as_the_rig_asks: bool = False
            ) -> Weigh:
    """A function of :func:`~facerig.rig.weights.rig_weights`' arguments that weighs a rig
    by :func:`tension_table` where the rig has ``weights_from: tension`` or ``head`` is given
    (measured on that head, else the rig's), else by its drivers. With ``as_the_rig_asks``
    a given ``head`` is only where to measure: a rig weighed by drivers keeps them (the
    review verbs measure the head they draw). Stages that may not import the autorig (a
    bake) take it from the command line."""

    def weigh(rig: Rig, curves: Mapping[str, Curve], fps: float, *,
              frames: np.ndarray | None = None, source: str = "the curves") -> WeightTable:
        if rig.weights_from != "tension" and (head is None or as_the_rig_asks):
            return rig_weights(rig, curves, fps, frames=frames, source=source)
        return tension_table(rig, rig_head(rig, head), curves, fps, frames=frames,
                             source=source)

    return weigh
