"""Wrinkles inside Blender: the rig's blend as a shader node group generated from the
methods' and modes' shader forms, its drivers as Blender drivers on shape keys, and the
script that builds both in Blender (:mod:`facerig.blender.inside`, which imports only
bpy, numpy and the standard library).

May import, of facerig: ``errors``, ``maps``, ``io``, ``curves``, ``rig``, ``engine`` and
``heads``.
"""

from facerig.blender.export import BlenderExport, plan_blender, write_blender

__all__ = ["BlenderExport", "plan_blender", "write_blender"]
