"""A contact sheet of strain maps: each shape's compression over the UV layout, on one
colour scale shared by every card so shapes compare at a glance, and a last card with
the scale's ramp."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from facerig.heads.strainmaps import HeadStrainMaps, WrittenMaps, thumbnail
from facerig.review.contactsheet import Card, contact_sheet

__all__ = ["heat", "strain_sheet", "write_strain_sheet"]

#: The grey of a covered texel with no compression: the UV layout shows through.
_LAYOUT = 0.22


def heat(t: np.ndarray) -> np.ndarray:
    """Black through red and yellow to white for ``t`` 0..1 (clipped): HxWx3."""
    t = np.clip(np.asarray(t, np.float32), 0, 1)[..., None]
    return np.clip(3 * t - np.array([0, 1, 2], np.float32), 0, 1)


def strain_sheet(images: Mapping[str, np.ndarray], coverage: np.ndarray, *,
                 peaks: Mapping[str, float] | None = None, scale: float | None = None,
                 columns: int = 8, tile: int = 128) -> np.ndarray:
    """Each shape's compression (``images``: name to HxW, log strain) over ``coverage``
    (HxW, the fraction of each texel a triangle covers) as a card titled with its name
    and its peak (``peaks``, else the image's largest value); full scale is ``scale`` or,
    when None, the 99.5th percentile of every covered texel of every image (so a few
    creased texels do not wash out the rest)."""
    covered = np.asarray(coverage) > 0
    if scale is None:
        values = np.concatenate([image[covered] for image in images.values()] or [np.zeros(1)])
        scale = float(np.percentile(values, 99.5)) if values.size else 0.0
    scale = scale if scale > 0 else 1.0
    layout = (_LAYOUT * np.asarray(coverage, np.float32))[..., None]
    peaks = peaks or {}
    cards = [Card(name, [np.maximum(heat(image / scale), layout)],
                  [f"peak {peaks.get(name, image.max()):.3f}"]) for name, image in images.items()]
    ramp = np.broadcast_to(np.linspace(0, 1, tile, dtype=np.float32), (tile, tile))
    cards.append(Card("scale", [heat(ramp)], [f"0 .. {scale:.3f} (ln)"]))
    return contact_sheet(cards, columns=columns, tile=tile, font=13)


def write_strain_sheet(path: str | os.PathLike, maps: HeadStrainMaps, written: WrittenMaps, *,
                       tile: int = 128) -> Path:
    """The :func:`strain_sheet` of what :func:`~facerig.heads.strainmaps.write_strain_maps`
    wrote from ``maps`` (its thumbnails, ``tile`` texels a side, each titled with the
    sidecar's peak, over the layout's coverage), as an 8-bit sRGB PNG at ``path``."""
    from facerig.io.images import write_image

    coverage = thumbnail(maps.raster.coverage.astype(np.float32), tile)
    peaks = {name: entry["max_compression"] for name, entry in written.record["shapes"].items()}
    sheet = strain_sheet(written.thumbnails, coverage, peaks=peaks, tile=tile)
    return write_image(path, sheet, bits=8, colorspace="sRGB")
