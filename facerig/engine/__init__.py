"""Per-frame composites of a rig's maps: every map loaded and checked once, each frame
compounded over the stack.

May import, of facerig: ``errors``, ``maps``, ``io``, ``curves`` and ``rig``.
"""
