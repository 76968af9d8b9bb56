"""Input channel names: ARKit's 52 blendshapes in every spelling, FACS action units, and
the head and eye rotations Live Link Face records.

ARKit names are canonical in Apple's camelCase (``browInnerUp``); Live Link Face writes
them in PascalCase (``BrowInnerUp``) and ARKit's raw strings use ``_L`` / ``_R``
(``eyeBlink_L``). Action units are canonical as ``AU1``, ``AU4_L``. The rotations are
canonical as the app names them (``HeadPitch``, ``LeftEyeYaw``); the app writes them
normalised, -1 to 1 (:data:`ROTATION_RANGE`), where blendshapes and action units run 0 to 1.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

__all__ = [
    "ARKIT_BLENDSHAPES",
    "canonical_arkit",
    "canonical_action_unit",
    "canonical_rotation",
    "canonical_input",
    "ROTATIONS",
    "ROTATION_RANGE",
    "standard_range",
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

#: Head and eye rotations, as Live Link Face names and orders them after the blendshapes.
ROTATIONS: tuple[str, ...] = (
    "HeadYaw", "HeadPitch", "HeadRoll",
    "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll",
    "RightEyeYaw", "RightEyePitch", "RightEyeRoll",
)
#: The range of a rotation input: normalised, as the app writes it.
ROTATION_RANGE: tuple[float, float] = (-1.0, 1.0)
#: The range of a blendshape or action unit input.
_UNIT_RANGE: tuple[float, float] = (0.0, 1.0)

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


_ROTATION_LOOKUP: dict[str, str] = {name.lower(): name for name in ROTATIONS}


def canonical_rotation(name: str) -> str | None:
    """The app's name of a head or eye rotation in any case (``headPitch`` -> ``HeadPitch``)."""
    return _ROTATION_LOOKUP.get(name.strip().lower())


def canonical_input(name: str, custom: Iterable[str] = ()) -> str | None:
    """The canonical spelling of an ARKit, FACS, rotation or declared custom input, or None."""
    if name in set(custom):
        return name
    return canonical_arkit(name) or canonical_action_unit(name) or canonical_rotation(name)


def standard_range(name: str) -> tuple[float, float]:
    """The range of a standard input (canonical name): -1..1 for a rotation, else 0..1."""
    return ROTATION_RANGE if name in ROTATIONS else _UNIT_RANGE

