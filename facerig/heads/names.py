"""Which take input drives which head shape.

A head names its shapes as its exporter does (ICT-FaceKit and three.js's facecap
``eyeBlink_L``, a Blender or MetaHuman head ``eyeBlinkLeft`` or ``EyeBlinkLeft``); a take
names its channels likewise. Both sides are compared by their canonical input name
(:func:`facerig.curves.names.canonical_input`: case-insensitive, ``Left``/``Right`` and
``_L``/``_R`` alike), else by the name itself in any case. A head shape split in halves
where ARKit has one (``browInnerUp_L`` and ``_R``, ``cheekPuff_L`` and ``_R``) takes the
one input. A rig's ``shapes:`` section overrides any pairing.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from facerig.curves.names import canonical_input, canonical_rotation
from facerig.errors import InputError

__all__ = ["ShapeMatch", "shape_key", "check_distinct", "match_shapes"]

_HALVES = ("_l", "_r", "left", "right")


def shape_key(name: str, custom: Iterable[str] = ()) -> str:
    """The name an input or shape is matched by: its canonical input name, else its own
    name in lower case."""
    return canonical_input(name, custom) or name.strip().lower()


def check_distinct(names: Sequence[str], source: str,
                   labels: Sequence[str] | None = None) -> None:
    """Refuse a head with two shapes that are one input (``jawOpen`` and ``JawOpen``,
    ``eyeBlink_L`` and ``eyeBlinkLeft``): one take channel would drive both. ``labels``
    (the shapes' files) name them in the message where given."""
    labels = names if labels is None else labels
    seen: dict[str, int] = {}
    for i, name in enumerate(names):
        first = seen.setdefault(shape_key(name), i)
        if first != i:
            raise InputError(f"{source}: the shape {names[first]!r} is named twice "
                             f"({labels[first]} and {labels[i]}); shape names are told apart "
                             f"as input names are, without regard to case or to Left/_L")


def _half_of(name: str, custom: Iterable[str]) -> str | None:
    """The canonical input a half shape (``browInnerUp_L``) takes, or None."""
    lower = name.strip().lower()
    for suffix in _HALVES:
        if lower.endswith(suffix) and len(lower) > len(suffix):
            whole = canonical_input(name.strip()[: -len(suffix)], custom)
            if whole is not None:
                return whole
    return None


@dataclass(frozen=True)
class ShapeMatch:
    """Each head shape's driver: the input (as the take names it) whose values it takes,
    else ``None``; the shapes whose weight the rig's ``shapes`` section gives instead; and
    what is left unmatched on each side, listed once."""

    shapes: tuple[str, ...]
    drivers: tuple[str | None, ...]
    by_rig: tuple[str, ...]
    unmatched_shapes: tuple[str, ...]
    unmatched_inputs: tuple[str, ...]

    def notes(self, source: str = "the head") -> list[str]:
        """One line per side with something unmatched: a warning, not an error."""
        lines = []
        if self.unmatched_shapes:
            lines.append(f"{source}: {len(self.unmatched_shapes)} shapes no input drives, "
                         f"held at 0: {', '.join(self.unmatched_shapes)}")
        if self.unmatched_inputs:
            lines.append(f"{source}: {len(self.unmatched_inputs)} inputs with no shape of "
                         f"theirs: {', '.join(self.unmatched_inputs)}")
        return lines


def match_shapes(shapes: Sequence[str], inputs: Iterable[str], *,
                 overridden: Iterable[str] = (), custom: Iterable[str] = ()) -> ShapeMatch:
    """Pair each head shape with the input that drives it.

    ``inputs`` are the take's channel names (any spelling); ``overridden`` are the shapes
    a rig drives itself; ``custom`` are the rig's custom input names. Head and eye
    rotations are never listed as unmatched: no head has a shape for them.
    """
    custom = tuple(custom)
    by_key: dict[str, str] = {}
    for name in inputs:
        by_key.setdefault(shape_key(name, custom), name)
    by_rig = tuple(shape for shape in shapes if shape in set(overridden))
    drivers: list[str | None] = []
    used: set[str] = set()
    for shape in shapes:
        if shape in by_rig:
            drivers.append(None)
            continue
        key = shape_key(shape, custom)
        if key not in by_key:
            half = _half_of(shape, custom)
            key = half if half is not None and half in by_key else key
        driver = by_key.get(key)
        drivers.append(driver)
        if driver is not None:
            used.add(key)
    unmatched_inputs = tuple(name for key, name in by_key.items()
                             if key not in used and canonical_rotation(name) is None)
    return ShapeMatch(tuple(shapes), tuple(drivers), by_rig,
                      tuple(s for s, d in zip(shapes, drivers) if d is None and s not in by_rig),
                      unmatched_inputs)
