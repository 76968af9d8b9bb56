"""The wrinkle regions of the demo face as soft UV masks, one per layer, and the
MetaHuman-style packed masks."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.demo.layout import LANDMARKS, METAHUMAN_MASKS
from facerig.errors import InputError
from facerig.maps.ramps import smoothstep

__all__ = ["Region", "REGIONS", "face_region", "region_mask", "metahuman_masks"]


@dataclass(frozen=True)
class Region:
    """A soft ellipse in UV (rotated by ``angle`` degrees), optionally with an elliptic hole.

    The mask is 1 inside ``1 - edge`` of the ellipse's normalised radius and falls to 0 at 1.
    """

    centre: tuple[float, float]
    radii: tuple[float, float]
    angle: float = 0.0
    edge: float = 0.5
    hole: tuple[float, float] | None = None  # inner radii, the same soft edge inward

    def mask(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        cu, cv = self.centre
        a = np.radians(self.angle)
        x = (u - cu) * np.cos(a) + (v - cv) * np.sin(a)
        y = -(u - cu) * np.sin(a) + (v - cv) * np.cos(a)
        rho = np.hypot(x / self.radii[0], y / self.radii[1])
        out = 1.0 - smoothstep(rho, 1.0 - self.edge, 1.0)
        if self.hole is not None:
            inner = np.hypot(x / self.hole[0], y / self.hole[1])
            out = out * smoothstep(inner, 1.0, 1.0 + self.edge)
        return out


def _mirror(region: Region) -> Region:
    return Region((1.0 - region.centre[0], region.centre[1]), region.radii, -region.angle,
                  region.edge, region.hole)


_LEFT_REGIONS = {
    "crows_feet": Region((0.685, 0.628), (0.042, 0.052), edge=0.55),
    "nasolabial": Region((0.558, 0.484), (0.07, 0.024), angle=-70.0, edge=0.6),
    "squint_inner": Region((0.592, 0.6), (0.05, 0.016), angle=-6.0, edge=0.6),
    "cheek_raise": Region((0.615, 0.568), (0.06, 0.026), angle=-12.0, edge=0.6),
    "mouth_stretch": Region((0.583, 0.415), (0.024, 0.038), angle=15.0, edge=0.6),
    "eyelid": Region((0.6, 0.648), (0.034, 0.011), edge=0.6),
    "brow_lateral": Region((0.655, 0.697), (0.03, 0.017), angle=-15.0, edge=0.6),
}
_LIPS = Region(LANDMARKS["mouth"], (0.055, 0.022), edge=0.35)

#: Every wrinkle region of the layout: the LAYERS and the extra MetaHuman ones.
REGIONS: dict[str, Region] = {
    **{f"{name}_{side}": region if side == "L" else _mirror(region)
       for name, region in _LEFT_REGIONS.items() for side in ("L", "R")},
    "forehead_raise": Region((0.5, 0.768), (0.165, 0.055), edge=0.5),
    "brow_furrow": Region(LANDMARKS["glabella"], (0.03, 0.036), edge=0.6),
    "nose_wrinkle": Region((0.5, 0.606), (0.045, 0.026), edge=0.6),
    "lip_purse": Region(LANDMARKS["mouth"], (0.095, 0.058), edge=0.35, hole=(0.055, 0.022)),
    "chin": Region((0.5, 0.378), (0.055, 0.04), edge=0.5),
    "neck": Region((0.5, 0.175), (0.16, 0.055), edge=0.5),
    "jaw_open": Region((0.5, 0.29), (0.085, 0.028), edge=0.5),
    "lips": _LIPS,  # wm1's lip lines (purse) and wm3's (stretch) share MetaHuman's lips masks
    "lips_stretch": _LIPS,
}


def face_region(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """1 inside the face region (forehead to chin, temple to temple, and the front of the
    neck, which every wrinkle region lies within), 0 outside (float64, binary)."""
    face = np.hypot((u - 0.5) / 0.27, (v - 0.59) / 0.30)
    neck = (np.abs((u - 0.5) / 0.2) ** 4 + np.abs((v - 0.2) / 0.12) ** 4) ** 0.25
    return (np.minimum(face, neck) < 1.0).astype(np.float64)


def region_mask(name: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The soft mask (0..1) of a wrinkle region named in :data:`REGIONS`."""
    if name not in REGIONS:
        raise InputError(f"unknown wrinkle region {name!r}; expected one of {', '.join(REGIONS)}")
    return REGIONS[name].mask(u, v)


def _left(u: np.ndarray) -> np.ndarray:
    """Weight of the character's left half; the right half is 1 minus it."""
    return smoothstep(u, 0.49, 0.51)


def metahuman_masks(u: np.ndarray, v: np.ndarray) -> dict[str, np.ndarray]:
    """MetaHuman's 37 single-region masks (:data:`~facerig.demo.layout.METAHUMAN_MASKS`),
    each HxW 0..1, cut from the demo regions: a region MetaHuman splits (the forehead into
    inner and outer, left and right; the mouth into quadrants) is cut into parts that sum
    back to it."""
    left = _left(u)
    halves = {"L": left, "R": 1.0 - left}
    above = smoothstep(v, LANDMARKS["mouth"][1] - 0.004, LANDMARKS["mouth"][1] + 0.004)
    quarters = {f"{h}{s}": half * side for h, half in (("U", above), ("D", 1.0 - above))
                for s, side in halves.items()}
    side = np.abs(u - 0.5)
    brow_inner = 1.0 - smoothstep(side, 0.04, 0.08)
    cheek_inner = 1.0 - smoothstep(side, 0.095, 0.125)
    r = {name: region_mask(name, u, v) for name in
         ("forehead_raise", "brow_furrow", "nose_wrinkle", "chin", "neck", "jaw_open",
          "lip_purse", "lips")}
    masks: dict[str, np.ndarray] = {"wm1_jawOpen": r["jaw_open"]}
    for s, half in halves.items():
        masks |= {
            f"wm1_blink_{s}": region_mask(f"eyelid_{s}", u, v),
            f"wm1_browsRaiseInner_{s}": r["forehead_raise"] * brow_inner * half,
            f"wm1_browsRaiseOuter_{s}": r["forehead_raise"] * (1.0 - brow_inner) * half,
            f"wm1_squintInner_{s}": region_mask(f"squint_inner_{s}", u, v),
            f"wm1_chinRaise_{s}": r["chin"] * half,
            f"wm2_browsDown_{s}": r["brow_furrow"] * half,
            f"wm2_browsLateral_{s}": region_mask(f"brow_lateral_{s}", u, v),
            f"wm2_noseWrinkler_{s}": r["nose_wrinkle"] * half,
            f"wm2_mouthStretch_{s}": region_mask(f"mouth_stretch_{s}", u, v),
            f"wm2_neckStretch_{s}": r["neck"] * half,
            f"wm3_cheekRaiseInner_{s}": region_mask(f"cheek_raise_{s}", u, v) * cheek_inner,
            f"wm3_cheekRaiseOuter_{s}": region_mask(f"cheek_raise_{s}", u, v) * (1 - cheek_inner),
            f"wm3_cheekRaiseUpper_{s}": region_mask(f"crows_feet_{s}", u, v),
            f"wm3_smile_{s}": region_mask(f"nasolabial_{s}", u, v),
        }
    for q, part in quarters.items():
        masks[f"wm1_purse_{q}"] = r["lip_purse"] * part
        masks[f"wm13_lips_{q}"] = r["lips"] * part
    return {name: masks[name] for name in METAHUMAN_MASKS}
