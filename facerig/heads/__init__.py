"""Heads: meshes with blendshapes (OBJ sets, glTF morph targets), shape-name matching,
per-frame deformation and each frame's render surface (normals, MikkTSpace tangents).

May import, of facerig: ``errors``, ``maps``, ``io``, ``curves`` (input names).
"""

from facerig.heads.head import Head, Shapes, deform, surface
from facerig.heads.readers import READERS, load_head, load_mesh
from facerig.heads.readers.meshfile import head_of_trimesh
from facerig.heads.surface import SurfaceMesh, tangent_mesh, vertex_normals

__all__ = ["Head", "Shapes", "deform", "surface", "READERS", "load_head", "load_mesh",
           "head_of_trimesh", "SurfaceMesh", "tangent_mesh", "vertex_normals"]
