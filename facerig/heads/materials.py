"""Which of a head's triangles a rig's maps cover: the face material in UV tile 1001.

A rig's maps are painted for one material of a head (the face) in one UV tile, 1001
(docs/conventions.md, "UDIM": tile = 1001 + floor(u) + 10 floor(v) of a triangle's UV
centroid). The review renderer, the automatic rig and the strain maps all read this rule.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np

from facerig.errors import InputError
from facerig.heads.head import Head

__all__ = ["udim_tiles", "face_material_indices", "face_triangles"]

_FACE = re.compile(r"(^|[^a-z])face")  # M_Face, face_skin; not surface


def udim_tiles(uv_faces: np.ndarray) -> np.ndarray:
    """The UDIM tile (1001, 1002, ... 1011 above 1001) of each triangle's UV centroid,
    from its corners' UVs (Fx3x2)."""
    centre = np.asarray(uv_faces, np.float64).mean(axis=1)
    return (1001 + np.floor(centre[:, 0]) + 10 * np.floor(centre[:, 1])).astype(np.int64)


def face_material_indices(materials: Sequence[str],
                          face_materials: Sequence[str] = ()) -> list[int]:
    """The indices of the materials that wear the maps: ``face_materials`` where given
    (a name the head lacks is refused, listing its materials), else the first material
    named like ``face`` (``M_Face``, ``face_skin``, not ``surface``), else the first."""
    materials = list(materials)
    if face_materials:
        missing = [name for name in face_materials if name not in materials]
        if missing:
            raise InputError(f"--face-materials {', '.join(missing)}: the head has no such "
                             f"material (it has {', '.join(materials) or 'none'})")
        return [materials.index(name) for name in face_materials]
    named = [i for i, name in enumerate(materials) if _FACE.search(name.lower())]
    return named[:1] or [0]


def face_triangles(head: Head, face_materials: Sequence[str] = ()) -> np.ndarray:
    """Per triangle (F bool), whether it wears the rig's maps: of the face materials
    (:func:`face_material_indices`) with its UV centroid in tile 1001."""
    chosen = face_material_indices(head.materials, face_materials)
    return (np.isin(head.face_material, chosen)
            & (udim_tiles(head.uv[head.faces]) == 1001))
