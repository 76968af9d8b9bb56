"""Automatic rigs fitted from a head's own blendshapes: regions where the shapes compress
the skin, their masks, gains and maps, fold maps synthesised from strain, and layer
weights measured from each frame's deformation (tension mode).

May import, of facerig: ``errors``, ``maps``, ``io``, ``curves``, ``rig``, ``heads``.
"""
