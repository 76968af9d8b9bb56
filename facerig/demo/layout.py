"""The demo face's UV layout: where the face, its landmarks and its wrinkle layers lie
(pure numpy; the maps made on it are written by ``tools/make_demo_assets.py``).

UV layout: cylindrical about the vertical axis with the face centred at u = 0.5 and the
character's left (+X) at u > 0.5; ``u = 0.5 + (theta + A sin theta) / 2 pi`` gives the face
more texels than the back of the head. v grows upward with elevation, from the bottom of the
neck (v = 0) to the crown (v = 1), through knots that give the face and the front of the neck
about as many texels per unit length as u does (fewer to the neck base and under the jaw).
The mesh (:mod:`facerig.demo.head`) is displaced in UV space around the same
:data:`LANDMARKS` the wrinkle maps use, so each wrinkle sits on its feature. Heights are in UV units (slopes ``h_u = dh/du``,
``h_v = dh/dv``); texel (row, col) lies at ``u = (col + 0.5) / W``, ``v = 1 - (row + 0.5) / H``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["FACE_WINDOW", "face_crop", "LANDMARKS", "LAYERS", "METAHUMAN_MAPS", "METAHUMAN_MASKS",
           "METAHUMAN_ZONES", "gauss", "metahuman_mask"]

#: Landmark UV positions (u, v) of the layout; _L is the character's left (u > 0.5).
#: The square of the UV layout that frames the face: left u, top v, side (u 0.12..0.88,
#: v 0.1..0.86).
FACE_WINDOW = (0.12, 0.86, 0.76)


def face_crop(image: np.ndarray) -> np.ndarray:
    """The :data:`FACE_WINDOW` of a square map in this UV layout (rows grow downward)."""
    size = image.shape[0]
    u0, v1, side = FACE_WINDOW
    r0, c0, n = int((1.0 - v1) * size), int(u0 * size), int(side * size)
    return image[r0:r0 + n, c0:c0 + n]


LANDMARKS: dict[str, tuple[float, float]] = {
    "crown": (0.5, 1.0),
    "hairline": (0.5, 0.84),
    "forehead": (0.5, 0.765),
    "brow_L": (0.6, 0.69), "brow_R": (0.4, 0.69),
    "glabella": (0.5, 0.675),
    "eye_L": (0.6, 0.635), "eye_R": (0.4, 0.635),
    "eye_inner_L": (0.548, 0.633), "eye_inner_R": (0.452, 0.633),
    "eye_outer_L": (0.652, 0.637), "eye_outer_R": (0.348, 0.637),
    "nose_bridge": (0.5, 0.615),
    "nose_tip": (0.5, 0.53),
    "nose_wing_L": (0.536, 0.522), "nose_wing_R": (0.464, 0.522),
    "subnasale": (0.5, 0.505),
    "temple_L": (0.73, 0.7), "temple_R": (0.27, 0.7),
    "cheek_L": (0.61, 0.555), "cheek_R": (0.39, 0.555),
    "mouth": (0.5, 0.455),
    "mouth_corner_L": (0.556, 0.455), "mouth_corner_R": (0.444, 0.455),
    "chin": (0.5, 0.37),
    "jaw_L": (0.7, 0.42), "jaw_R": (0.3, 0.42),
    "ear_L": (0.869, 0.6), "ear_R": (0.131, 0.6),
    "neck": (0.5, 0.19),
    "neck_base": (0.5, 0.07),
}

#: The wrinkle layers of the demo rig, in the contract's order.
LAYERS: tuple[str, ...] = (
    "forehead_raise", "brow_furrow", "crows_feet_L", "crows_feet_R", "nose_wrinkle",
    "nasolabial_L", "nasolabial_R", "lip_purse", "chin", "neck",
)

#: MetaHuman's three wrinkle maps: the demo regions whose heights each one sums.
METAHUMAN_MAPS: dict[str, tuple[str, ...]] = {
    "wm1": ("forehead_raise", "eyelid_L", "eyelid_R", "squint_inner_L", "squint_inner_R",
            "chin", "jaw_open", "lip_purse", "lips"),
    "wm2": ("brow_furrow", "brow_lateral_L", "brow_lateral_R", "nose_wrinkle",
            "mouth_stretch_L", "mouth_stretch_R", "neck"),
    "wm3": ("cheek_raise_L", "cheek_raise_R", "crows_feet_L", "crows_feet_R",
            "nasolabial_L", "nasolabial_R", "lips_stretch"),
}

#: MetaHuman's animated-map zones per wrinkle map, as Epic's MetaHuman-DNA-Calibration names
#: them (its multipliers read ``head_wm1_normal_head_wm1_blink_L``): 19 + 10 + 12 = 41.
#: The four ``lips`` zones of wm1 and wm3 share one mask each (``head_wm13_lips_UL``).
METAHUMAN_ZONES: dict[str, tuple[str, ...]] = {
    "wm1": ("blink_L", "blink_R", "browsRaiseInner_L", "browsRaiseInner_R", "browsRaiseOuter_L",
            "browsRaiseOuter_R", "squintInner_L", "squintInner_R", "chinRaise_L", "chinRaise_R",
            "jawOpen", "purse_UL", "purse_UR", "purse_DL", "purse_DR",
            "lips_UL", "lips_UR", "lips_DL", "lips_DR"),
    "wm2": ("browsDown_L", "browsDown_R", "browsLateral_L", "browsLateral_R", "noseWrinkler_L",
            "noseWrinkler_R", "mouthStretch_L", "mouthStretch_R", "neckStretch_L",
            "neckStretch_R"),
    "wm3": ("cheekRaiseInner_L", "cheekRaiseInner_R", "cheekRaiseOuter_L", "cheekRaiseOuter_R",
            "cheekRaiseUpper_L", "cheekRaiseUpper_R", "smile_L", "smile_R",
            "lips_UL", "lips_UR", "lips_DL", "lips_DR"),
}


def metahuman_mask(wm: str, zone: str) -> str:
    """The mask a zone of wrinkle map ``wm`` reads, named as MetaHuman's mask files are
    (``head_<name>_msk``): ``wm1_blink_L``, or ``wm13_lips_UL`` for the shared lips."""
    return f"wm13_{zone}" if zone.startswith("lips_") else f"{wm}_{zone}"


#: MetaHuman's 37 single-region masks, in zone order.
METAHUMAN_MASKS: tuple[str, ...] = tuple(dict.fromkeys(
    metahuman_mask(wm, zone) for wm, zones in METAHUMAN_ZONES.items() for zone in zones))


def gauss(u: np.ndarray, v: np.ndarray, centre: tuple[float, float], su: float,
           sv: float) -> np.ndarray:
    """An axis-aligned Gaussian bump of UV widths ``su``, ``sv``, 1 at ``centre``."""
    return np.exp(-(((u - centre[0]) / su) ** 2 + ((v - centre[1]) / sv) ** 2))
