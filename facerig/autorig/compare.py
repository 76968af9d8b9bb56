"""A fitted rig held to a hand-written one: each hand layer matched to the fitted layer
whose mask overlaps its own most, the overlap as intersection over union (both masks cut
at half their maximum; and soft, ``sum(min) / sum(max)``), and the matched layers'
weights at each of the hand rig's poses."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.autorig.masks import mask_iou
from facerig.autorig.regions import soft_iou
from facerig.io.mapfiles import read_mask
from facerig.rig.schema import Layer, Rig

__all__ = ["Match", "match_layers", "pose_weights"]


@dataclass(frozen=True)
class Match:
    """A hand layer, the fitted layer matched to it, and their masks' overlap."""

    hand: str
    fitted: str
    iou: float
    soft_iou: float


def _mask(layer: Layer, size: tuple[int, int]) -> np.ndarray:
    """A layer's mask at ``size`` (nearest texel: masks of one layout at two sizes)."""
    mask = read_mask(layer.mask.file.path, layer.mask.channel)
    rows = (np.arange(size[0]) + 0.5) * mask.shape[0] // size[0]
    cols = (np.arange(size[1]) + 0.5) * mask.shape[1] // size[1]
    return mask[rows.astype(int)[:, None], cols.astype(int)[None, :]]


def match_layers(fitted: Rig, hand: Rig) -> list[Match]:
    """Each masked hand layer's best match among ``fitted``'s layers, by mask IoU (at the
    hand masks' size)."""
    hands = [layer for layer in hand.layers if layer.mask is not None]
    if not hands:
        return []
    size = read_mask(hands[0].mask.file.path).shape
    ours = {layer.name: _mask(layer, size) for layer in fitted.layers if layer.mask is not None}
    matches = []
    for layer in hands:
        theirs = _mask(layer, size)
        scores = {name: (mask_iou(mask, theirs), soft_iou(mask, theirs))
                  for name, mask in ours.items()}
        best = max(scores, key=lambda name: scores[name])
        matches.append(Match(layer.name, best, *scores[best]))
    return matches


def pose_weights(fitted: Rig, hand: Rig, matches: list[Match]
                 ) -> dict[str, list[tuple[str, float, float]]]:
    """At each of ``hand``'s poses, each matched pair's weights (hand, fitted)."""
    table = {}
    for pose, values in hand.poses.items():
        theirs, ours = hand.evaluate(values), fitted.evaluate(values)
        table[pose] = [(m.hand, float(theirs[m.hand][0]), float(ours[m.fitted][0]))
                       for m in matches]
    return table
