"""Per-frame composites of a rig's maps: every map loaded and checked once
(:class:`LayerStack`), each frame's normal and colour maps composited over it
(:func:`composite`, :class:`Compositor`), and the fused kernels that do it fast.

May import, of facerig: ``errors``, ``maps``, ``io``, ``curves`` and ``rig``. numba is
imported only when a frame is first composited, never on ``facerig --help``.
"""

from facerig.engine.composite import Compositor, composite
from facerig.engine.layers import StackLayer
from facerig.engine.stack import LayerStack

__all__ = ["LayerStack", "StackLayer", "composite", "Compositor"]
