"""Input channel names: ARKit's 52 blendshapes in every spelling, and FACS action units.

ARKit names are canonical in Apple's camelCase (``browInnerUp``); Live Link Face writes
them in PascalCase (``BrowInnerUp``) and ARKit's raw strings use ``_L`` / ``_R``
(``eyeBlink_L``). Action units are canonical as ``AU1``, ``AU4_L``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

__all__ = [
    "ARKIT_BLENDSHAPES",
    "canonical_arkit",
    "canonical_action_unit",
    "canonical_input",
    "livelink_name",
    "apple_raw_name",
]

#: ARKit's 52 blendshape locations, in the order ARKit and Live Link Face list them.
ARKIT_BLENDSHAPES: tuple[str, ...] = (
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft",
    "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight",
    "jawForward", "jawRight", "jawLeft", "jawOpen",
    "mouthClose", "mouthFunnel", "mouthPucker", "mouthRight", "mouthLeft",
    "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight",
    "mouthUpperUpLeft", "mouthUpperUpRight",
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight",
    "noseSneerLeft", "noseSneerRight",
    "tongueOut",
)

_SIDE_SUFFIX = {"Left": "_L", "Right": "_R"}


def apple_raw_name(name: str) -> str:
    """ARKit's raw string for a canonical name (``eyeBlinkLeft`` -> ``eyeBlink_L``)."""
    for side, suffix in _SIDE_SUFFIX.items():
        if name.endswith(side):
            return name[: -len(side)] + suffix
    return name


def livelink_name(name: str) -> str:
    """The Live Link Face CSV column for a canonical ARKit name (``EyeBlinkLeft``)."""
    return name[:1].upper() + name[1:]


_ARKIT_LOOKUP: dict[str, str] = {}
for _name in ARKIT_BLENDSHAPES:
    for _spelling in (_name, livelink_name(_name), apple_raw_name(_name)):
        _ARKIT_LOOKUP[_spelling.lower()] = _name

_AU = re.compile(r"^au0*(\d+)(?:_([lr]))?$", re.IGNORECASE)


def canonical_arkit(name: str) -> str | None:
    """The camelCase ARKit name for any of its spellings, or None."""
    return _ARKIT_LOOKUP.get(name.strip().lower())


def canonical_action_unit(name: str) -> str | None:
    """``AU<n>`` or ``AU<n>_L`` / ``_R`` for a FACS action unit in any case, or None."""
    match = _AU.match(name.strip())
    if match is None or int(match.group(1)) == 0:
        return None
    side = f"_{match.group(2).upper()}" if match.group(2) else ""
    return f"AU{int(match.group(1))}{side}"


def canonical_input(name: str, custom: Iterable[str] = ()) -> str | None:
    """The canonical spelling of an ARKit, FACS or declared custom input, or None."""
    if name in set(custom):
        return name
    return canonical_arkit(name) or canonical_action_unit(name)

