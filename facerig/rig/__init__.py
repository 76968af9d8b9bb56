"""The YAML rig: its schema, parsing with source positions, driver expressions, and
sampling curves into per-frame layer-weight tables.

May import, of facerig: ``errors``, ``maps`` (names only), ``io`` and ``curves``.
"""

from facerig.rig.parse import (
    MAP_KINDS,
    Asset,
    Layer,
    Mask,
    Problem,
    Rig,
    RigError,
    load_rig,
    parse_rig,
)

__all__ = ["MAP_KINDS", "Asset", "Layer", "Mask", "Problem", "Rig", "RigError", "load_rig",
           "parse_rig"]
