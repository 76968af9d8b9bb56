"""The YAML rig: its schema, parsing with source positions, driver expressions, and
sampling curves into per-frame layer-weight tables.

May import, of facerig: ``errors``, ``maps`` (names and registries only: no map pixels
are read here), ``io`` and ``curves``.
"""

from facerig.io.yamltree import Problem
from facerig.rig.parse import load_rig, parse_rig
from facerig.rig.schema import MAP_KINDS, Asset, Layer, Mask, Rig, RigError

__all__ = ["MAP_KINDS", "Asset", "Layer", "Mask", "Problem", "Rig", "RigError", "load_rig",
           "parse_rig"]
