"""Where a head's shapes compress the skin: each shape's compression per triangle at full
strength, its patches (connected areas near its peak), and the regions they make (patches
of several shapes that cover the same skin, one layer each), split left and right where
the shapes are.

A shape's *peak* is a robust maximum of its compression: the area-weighted
``peak_quantile`` over the face skin it moves, so a few crushed slivers (an eyelid closing)
do not set the scale, and skin it leaves still (the rest of the head) does not lower it.
Its soft mask rises from 0 at ``edge`` times the peak to 1 at ``core`` times it; a *patch*
is one connected piece of the mask's support that holds some of its core. Patches join
into regions, the most overlapping pair of groups first, while two groups whose sides
agree overlap by ``merge`` (soft intersection over union, ``sum(min) / sum(max)``); a left
region and its mirror twin whose masks meet at the midline are one region too (the
glabella's lines are one fold, not two). A left shape's patches are left, a right one's
right, a midline shape's take the side they lie on, and a midline group stays midline
while its mask lies across the midline, whichever side's patches it takes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from functools import cached_property
from itertools import zip_longest

import numpy as np

from facerig.errors import InputError
from facerig.heads.head import Head, deform
from facerig.heads.materials import face_triangles
from facerig.heads.strain import Strain, StrainPlan, head_plan
from facerig.maps.ramps import smoothstep

__all__ = ["RegionParams", "Region", "FaceStrain", "side_of", "twin_of",
           "face_strain", "soft_iou", "find_regions"]

_SIDES = {"L": ("Left", "_L"), "R": ("Right", "_R")}
_DIRECTIONS = ("mouth", "jaw")


@dataclass(frozen=True)
class RegionParams:
    """How regions are found (see the module's docstring)."""

    peak_quantile: float = 0.995
    min_compression: float = 0.02  #: a shape whose peak is under this (2 %) folds nothing
    core: float = 0.5
    edge: float = 0.15
    merge: float = 0.4
    min_area: float = 0.1  #: a patch under this fraction of its shape's largest is dropped
    #: a shape drives a region it compresses this fraction as much as the strongest does
    share: float = 0.5
    #: twins are one region where, on the vertices both masks reach (within a triangle),
    #: the smaller's mean is this or more
    meet: float = 0.1
    #: a region its strongest input shortens by less than this on average (5 %) under
    #: its written mask is left out of a rig: it folds too little to rig, and its gain
    #: (over 20) would make the mesh's noise a fold
    min_mean: float = 0.05
    #: a region spanning fewer triangles than this (its mask's sum) is a sliver of the
    #: mesh, not a fold: left out
    min_triangles: float = 25.0

    def __post_init__(self) -> None:
        for item in fields(self):
            value = getattr(self, item.name)
            count = item.name == "min_triangles"  # a count; the rest are fractions
            top = math.inf if count else 1.0
            if not isinstance(value, (int, float)) or not 0.0 <= value <= top:
                expected = "a number >= 0" if count else "a number from 0 to 1"
                raise InputError(f"region {item.name} must be {expected}, not {value!r}")
        if self.edge >= self.core:
            raise InputError(f"region edge ({self.edge:g}) must be below core "
                             f"({self.core:g}): the mask rises from edge to core")


@dataclass(frozen=True)
class Region:
    """A region: its layer's name, its side (``"L"``, ``"R"`` or None: the midline or both
    sides), the shapes that compress it (strongest first) and its soft mask per triangle."""

    name: str
    side: str | None
    shapes: tuple[str, ...]
    mask: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class FaceStrain:
    """Every shape's strain at full strength over a head's face triangles (``face``, the
    others read 0): the plan, each triangle's rest area, and the strains by shape name."""

    head: Head
    plan: StrainPlan
    face: np.ndarray
    strains: dict[str, Strain]
    _combinations: dict[tuple, Strain] = field(default_factory=dict, repr=False)

    @cached_property
    def area(self) -> np.ndarray:
        return np.where(self.face, self.plan.area, 0.0)

    def compression(self, shape: str) -> np.ndarray:
        return np.where(self.face, self.strains[shape].compression, 0.0)

    def mean(self, values: np.ndarray, mask: np.ndarray) -> float:
        """The mask-weighted, area-weighted mean of per-triangle ``values``."""
        weight = self.area * mask
        total = weight.sum()
        return float((values * weight).sum() / total) if total > 0 else 0.0

    def combined(self, weights: dict[str, float]) -> Strain:
        """The strain of the head with its shapes at ``weights`` (others 0), measured once
        for each set of weights."""
        key = tuple(sorted(weights.items()))
        if key not in self._combinations:
            values = np.zeros(len(self.head.shapes), np.float32)
            for name, weight in weights.items():
                values[self.head.shape_index(name)] = weight
            self._combinations[key] = self.plan(deform(self.head, values))
        return self._combinations[key]


def side_of(shape: str) -> str | None:
    """``"L"`` for a left shape (``mouthSmileLeft``, ``mouthSmile_L``), ``"R"`` for a
    right one, None for the others, ARKit's ``mouthLeft`` and ``jawRight`` too: they move
    the whole mouth or jaw one way, not one side of the face."""
    for side, ends in _SIDES.items():
        end = next((e for e in ends if shape.endswith(e)), None)
        if end is not None and shape[: -len(end)].lower() not in _DIRECTIONS:
            return side
    return None


def twin_of(shape: str) -> str | None:
    """A sided shape's name on the other side (``mouthSmile_L``: ``mouthSmile_R``)."""
    side = side_of(shape)
    if side is None:
        return None
    other = "R" if side == "L" else "L"
    for end, twin in zip(_SIDES[side], _SIDES[other]):
        if shape.endswith(end):
            return shape[: -len(end)] + twin
    return None


def _moves_whole(shape: str) -> bool:
    """ARKit's ``mouthLeft``, ``jawRight`` and their kind: the whole mouth or jaw moved."""
    return any(shape.lower() == direction + side.lower() for direction in _DIRECTIONS
               for ends in _SIDES.values() for side in ends)


def _base_name(shape: str) -> str:
    side = side_of(shape)
    end = next(e for e in _SIDES[side] if shape.endswith(e)) if side else ""
    return shape[: len(shape) - len(end)]


def face_strain(head: Head, face_materials: tuple[str, ...] = ()) -> FaceStrain:
    """Each of ``head``'s shapes' strain at full strength over its face triangles."""
    if not len(head.shapes):
        raise InputError(f"{head.source}: the head has no blendshapes to fit a rig from")
    face = face_triangles(head, face_materials)
    if not face.any():
        raise InputError(f"{head.source}: no triangle of the face material lies in UV tile "
                         f"1001; expected the face's UVs within 0..1")
    strain = FaceStrain(head, head_plan(head), face, {})
    strain.strains.update((name, strain.combined({name: 1.0})) for name in head.shapes.names)
    return strain


def soft_iou(a: np.ndarray, b: np.ndarray, weight: np.ndarray | float = 1.0) -> float:
    """Soft intersection over union of two masks: ``sum(min) / sum(max)``, weighted."""
    union = float(np.sum(np.maximum(a, b) * weight))
    return float(np.sum(np.minimum(a, b) * weight)) / union if union > 0 else 0.0


def _quantile(values: np.ndarray, weight: np.ndarray, q: float) -> float:
    order = np.argsort(values)
    cumulative = np.cumsum(weight[order])
    return float(values[order][min(np.searchsorted(cumulative, q * cumulative[-1]),
                                   len(values) - 1)])


def _components(faces: np.ndarray, chosen: np.ndarray, vertex_count: int) -> np.ndarray:
    """A label per triangle: chosen triangles sharing a vertex have one; -1 unchosen."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    picked = faces[chosen]
    rows = picked[:, [0, 1, 2]].reshape(-1)
    cols = picked[:, [1, 2, 0]].reshape(-1)
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(vertex_count,) * 2)
    _, labels = connected_components(graph, directed=False)
    out = np.full(len(faces), -1, np.int64)
    out[chosen] = labels[picked[:, 0]]
    return out


@dataclass
class _Patch:
    shape: str
    side: str | None
    mask: np.ndarray
    peak: float


def _side_of_mask(strain: FaceStrain, mask: np.ndarray, share: float = 0.9) -> str | None:
    """``"L"`` for a mask lying on the character's left of the UV layout's centre line
    (u > 0.5), ``"R"`` for one on the right, None for one across it."""
    u = strain.head.uv[strain.head.faces][:, :, 0].mean(axis=1)
    weight = mask * strain.area
    left = float(weight[u > 0.5].sum() / weight.sum())
    return "L" if left >= share else "R" if left <= 1.0 - share else None


def _patches(strain: FaceStrain, params: RegionParams) -> list[_Patch]:
    """Every shape's patches, strongest shape first."""
    area, faces = strain.area, strain.plan.faces
    found = []
    for shape, indices in zip(strain.head.shapes.names, strain.head.shapes.indices):
        compression = strain.compression(shape)
        still = ~np.isin(faces, indices).any(axis=1)
        peak = _quantile(compression, np.where(still, 0.0, area), params.peak_quantile)
        if peak < params.min_compression:
            continue
        soft = smoothstep(compression / peak, params.edge, params.core)
        labels = _components(faces, soft > 0, strain.plan.vertex_count)
        core = compression >= params.core * peak
        sizes = {label: area[(labels == label) & core].sum()
                 for label in np.unique(labels[core])}
        largest = max(sizes.values(), default=0.0)
        for label, size in sizes.items():
            if size >= params.min_area * largest:
                mask = np.where(labels == label, soft, 0.0)
                found.append(_Patch(shape, side_of(shape) or _side_of_mask(strain, mask),
                                    mask, peak))
    return sorted(found, key=lambda p: -p.peak)


def _group(strain: FaceStrain, patches: list[_Patch], merge: float) -> list[list[_Patch]]:
    """Patches joined, the most overlapping pair of groups first, while two groups whose
    sides agree (a midline group joins either side's, and stays midline while its mask
    lies across the midline) overlap by ``merge``; a group's mask is the maximum of its
    patches', so no chain of small overlaps joins unlike skin."""
    area = strain.area
    groups = [[p] for p in patches]
    masks = [p.mask for p in patches]
    sides = [p.side for p in patches]
    scores: dict[tuple[int, int], float] = {}

    def score(i: int, j: int) -> float:
        if sides[i] and sides[j] and sides[i] != sides[j]:
            return 0.0
        return soft_iou(masks[i], masks[j], area)

    live = set(range(len(groups)))
    supports = [m > 0 for m in masks]
    for i in live:
        for j in live:
            if i < j and np.any(supports[i] & supports[j]):
                scores[i, j] = score(i, j)
    while scores:
        (i, j), best = max(scores.items(), key=lambda item: item[1])
        if best < merge:
            break
        groups[i] += groups[j]
        masks[i] = np.maximum(masks[i], masks[j])
        supports[i] = supports[i] | supports[j]
        # a midline group that takes one side's patch keeps lying across the midline
        # (the chin that both sides' shapes bunch) unless its mask has moved to that side
        sides[i] = sides[i] if sides[i] == sides[j] else _side_of_mask(strain, masks[i])
        live.discard(j)
        scores = {k: v for k, v in scores.items() if j not in k and i not in k}
        for k in live - {i}:
            if np.any(supports[i] & supports[k]):
                scores[min(i, k), max(i, k)] = score(i, k)
    return [groups[i] for i in sorted(live)]


def _region(strain: FaceStrain, group: list[_Patch], params: RegionParams) -> Region:
    mask = np.max([p.mask for p in group], axis=0)
    sides = {p.side for p in group} - {None}
    side = sides.pop() if len(sides) == 1 else None
    means = {shape: strain.mean(strain.compression(shape), mask)
             for shape in strain.head.shapes.names
             if side is None or side_of(shape) in (side, None)}
    strongest = max(means.values())
    members = {p.shape for p in group}
    shapes = tuple(sorted((s for s, m in means.items()
                           if s in members or m >= params.share * strongest),
                          key=lambda s: -means[s]))
    # named for what folds it: ARKit's mouthLeft or jawRight shifts the whole mouth or jaw,
    # and where another shape folds the skin too, the layer takes that one's name
    named = next((s for s in shapes if not _moves_whole(s)), shapes[0])
    return Region(_base_name(named), side, shapes, mask)


def _uv_centre(strain: FaceStrain, mask: np.ndarray) -> np.ndarray:
    weight = mask * strain.area
    centre = strain.head.uv[strain.head.faces].astype(np.float64).mean(axis=1)
    return (centre * weight[:, None]).sum(axis=0) / weight.sum()


def _twins(strain: FaceStrain, regions: list[Region]) -> dict[int, int]:
    """Left region -> its twin: the right region of its strongest shape's twin whose UV
    centre lies nearest its own mirrored across u = 0.5, each right region once."""
    centres = [_uv_centre(strain, r.mask) for r in regions]
    pairs: dict[int, int] = {}
    for i, left in enumerate(regions):
        if left.side != "L":
            continue
        mirrored = centres[i] * (-1, 1) + (1, 0)
        free = [j for j, r in enumerate(regions) if r.side == "R" and j not in pairs.values()
                and r.shapes[0] == twin_of(left.shapes[0])]
        if free:
            pairs[i] = min(free, key=lambda j: float(np.hypot(*(centres[j] - mirrored))))
    return pairs


def _near_vertices(strain: FaceStrain, mask: np.ndarray) -> np.ndarray:
    """A per-triangle mask at each vertex: the largest within a triangle of it, so two
    masks that a sided shape's fade thins at the midline meet on its row of vertices."""
    faces = strain.plan.faces
    at = np.zeros(strain.plan.vertex_count)
    for k in range(3):
        np.maximum.at(at, faces[:, k], mask)
    ring = at[faces].max(axis=1)
    out = np.zeros_like(at)
    for k in range(3):
        np.maximum.at(out, faces[:, k], ring)
    return out


def _join_twins(strain: FaceStrain, regions: list[Region], meet: float) -> list[Region]:
    """A left region and its twin that meet at the midline as one: on the vertices both
    masks reach (within a triangle: the row the two sides share), the smaller's mean is
    ``meet`` or more, so the fold runs on across it."""
    joined, dropped = list(regions), set()
    for i, j in _twins(strain, regions).items():
        left, right = regions[i], regions[j]
        at_left = _near_vertices(strain, left.mask)
        at_right = _near_vertices(strain, right.mask)
        touch = (at_left > 0) & (at_right > 0)
        if touch.any() and np.minimum(at_left, at_right)[touch].mean() >= meet:
            shapes = tuple(dict.fromkeys(s for pair in zip_longest(left.shapes, right.shapes)
                                         for s in pair if s is not None))
            joined[i] = Region(left.name, None, shapes, np.maximum(left.mask, right.mask))
            dropped.add(j)
    return [r for k, r in enumerate(joined) if k not in dropped]


def _paired(strain: FaceStrain, regions: list[Region]) -> list[Region]:
    """Regions strongest first, a left region and its twin together, left first."""
    partner = {}
    for i, j in _twins(strain, regions).items():
        partner[i], partner[j] = (i, j), (i, j)
    ordered: list[int] = []
    for k in range(len(regions)):
        ordered += [m for m in partner.get(k, (k,)) if m not in ordered]
    return [regions[k] for k in ordered]


def _place(centre: np.ndarray, first: np.ndarray) -> str:
    """Where a region centred at ``centre`` (UV) lies from its namesake's at ``first``:
    ``upper`` or ``lower`` (v), else ``outer`` or ``inner`` (from the midline u = 0.5),
    whichever it is further."""
    up = centre[1] - first[1]
    out = abs(centre[0] - 0.5) - abs(first[0] - 0.5)
    if abs(up) >= abs(out):
        return "upper" if up > 0 else "lower"
    return "outer" if out > 0 else "inner"


def _named(strain: FaceStrain, regions: list[Region]) -> list[Region]:
    """Layer names ``<shape>_fold[_L|_R]`` from the shape each region is named for (its
    strongest but a whole-mouth or jaw movement, :func:`_region`); a later region of the
    same name takes where it lies from the first (``mouthSmile_fold_L_lower``), and a
    number where that is taken too."""
    named, first, taken = [], {}, set()
    for region in regions:
        stem = f"{region.name}_fold" + (f"_{region.side}" if region.side else "")
        centre = _uv_centre(strain, region.mask)
        name = stem
        if stem in first:
            name = base = f"{stem}_{_place(centre, first[stem])}"
            count = 1
            while name in taken:
                count += 1
                name = f"{base}{count}"
        first.setdefault(stem, centre)
        taken.add(name)
        named.append(Region(name, region.side, region.shapes, region.mask))
    return named


def find_regions(strain: FaceStrain, params: RegionParams = RegionParams(),
                 report: Callable[[str], None] | None = None) -> list[Region]:
    """The regions where ``strain``'s shapes fold the skin, strongest first, a left region
    and its right twin together; the slivers left out are told to ``report``."""
    groups = _group(strain, _patches(strain, params), params.merge)
    regions = _join_twins(strain, [_region(strain, g, params) for g in groups], params.meet)
    spans = [float(r.mask.sum()) for r in regions]
    slivers = [f"{r.shapes[0]}'s ({span:.0f})" for r, span in zip(regions, spans)
               if span < params.min_triangles]
    if slivers and report is not None:
        report(f"left out, spanning under {params.min_triangles:g} triangles: "
               + ", ".join(slivers))
    regions = [r for r, span in zip(regions, spans) if span >= params.min_triangles]
    return _named(strain, _paired(strain, regions))
