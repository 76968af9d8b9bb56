"""One layer of a :class:`~facerig.engine.stack.LayerStack` as the engine holds it: its
maps cropped to its region, and how each colour map applies. Packing
(:mod:`facerig.engine.packed`) and the stack both read it; neither needs the other for it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from facerig.maps.modes import DEFAULT_MODE
from facerig.engine.regions import Region

__all__ = ["StackLayer"]


@dataclass(frozen=True, eq=False)
class StackLayer:
    """One layer of the stack: its name, region, maps cropped to the region, and modes.

    ``maps`` holds, per channel, the map inside ``region``'s box: ``normal`` unit OpenGL
    normals (float32 hxwx3), ``albedo`` linear light (hxwx3), ``roughness``/``cavity`` hxw.
    ``modes`` says how each colour map applies (see :mod:`facerig.maps.modes`).
    """

    name: str
    region: Region
    maps: dict[str, np.ndarray]
    modes: dict[str, str] = field(default_factory=dict)

    def mode(self, kind: str) -> str:
        """How this layer's ``kind`` map applies; multiply unless it names a mode."""
        return self.modes.get(kind, DEFAULT_MODE)
