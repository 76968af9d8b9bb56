"""Looking at results: pyrender views of the head, shading of flat maps, contact sheets
and weight plots.

May import, of facerig: ``engine`` and everything below it (``errors``, ``maps``, ``io``,
``curves``, ``rig``). Heavy libraries (pyrender, trimesh, matplotlib) are imported inside
the functions that need them.
"""
