"""What a head may hold: limits no real head comes near, each named in the error past it."""

from __future__ import annotations

from facerig.curves.readers.gltf import MAX_TARGETS
from facerig.errors import InputError

__all__ = ["MAX_VERTICES", "MAX_SHAPES", "MAX_DELTAS", "MAX_HEAD_FILE", "check_delta_budget"]

#: Vertices of a head (a film head has about a million; ICT-FaceKit's 26,719).
MAX_VERTICES = 10_000_000
#: Shapes of a head: a glTF mesh's morph-target limit.
MAX_SHAPES = MAX_TARGETS
#: Moved vertices stored over all shapes together (12 bytes each: 1.2 GB at the limit).
MAX_DELTAS = 100_000_000
#: Bytes of one head file (OBJ text or glTF/GLB).
MAX_HEAD_FILE = 1 << 30


def check_delta_budget(stored: int, source: str) -> int:
    """``stored`` moved vertices so far, refused past :data:`MAX_DELTAS`."""
    if stored > MAX_DELTAS:
        raise InputError(f"{source}: its shapes move more than {MAX_DELTAS:,} vertices in "
                         f"all, past the limit a head may hold")
    return stored
