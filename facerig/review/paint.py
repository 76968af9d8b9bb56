"""Which triangles of a head wear the rig's maps, and the plain colour of the rest.

A rig's maps are painted for one material of a head (the face) in one UV tile: the first,
1001 (:mod:`facerig.heads.materials` holds the rule). Eyes, teeth,
lashes and every part whose UVs sit in another tile (ICT-FaceKit gives each part its own)
would sample the face's wrinkles where they do not belong, so they are drawn plain: the
vertex normal, no normal map, one constant albedo per material. The see-through shells
heads lay over the eyes (ICT-FaceKit's and MetaHuman's eye occlusion, lacrimal fluid, eye
blend and edge) are left out: opaque, they would hide the eyes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from facerig.heads.materials import face_material_indices, udim_tiles

__all__ = ["PLAIN_GREY", "Paint", "paint"]

#: Linear albedo of a plain material that no colour below names.
PLAIN_GREY = (0.45, 0.45, 0.45)

# linear albedo of plain materials by a word of their name (case ignored), first match wins
_COLOURS = (
    ("sclera", (0.75, 0.72, 0.68)), ("iris", (0.05, 0.03, 0.02)),
    ("pupil", (0.01, 0.01, 0.01)), ("teeth", (0.7, 0.65, 0.55)),
    ("tooth", (0.7, 0.65, 0.55)), ("gum", (0.45, 0.12, 0.12)),
    ("tongue", (0.45, 0.12, 0.12)), ("lash", (0.03, 0.025, 0.02)),
)

_SHELLS = ("occlusion", "lacrimal", "eyeblend", "eyeedge", "eyeshell")


@dataclass(frozen=True)
class Paint:
    """Per triangle: whether it is drawn (``shown``, F bool), whether it wears the maps
    (``mapped``) and, where not, its linear albedo (``colours``, Fx3 float32)."""

    mapped: np.ndarray
    colours: np.ndarray
    shown: np.ndarray

    @property
    def plain(self) -> bool:
        """Whether any triangle is drawn plain or left out."""
        return not bool(self.mapped.all())


def _colour(material: str) -> tuple[float, float, float]:
    name = material.lower()
    return next((colour for word, colour in _COLOURS if word in name), PLAIN_GREY)


def paint(uv: np.ndarray, faces: np.ndarray, face_material: np.ndarray,
          materials: Sequence[str], face_materials: Sequence[str] = ()) -> Paint:
    """The paint of a head: the triangles of ``face_materials`` (default: a material
    named like ``face``, else the first) whose UVs lie in tile 1001 wear the maps; the
    rest are plain. A name given that the head lacks is refused, listing its materials."""
    materials = list(materials)
    face_material = np.asarray(face_material)
    chosen = face_material_indices(materials, face_materials)
    faces = np.asarray(faces)
    mapped = np.isin(face_material, chosen) & (udim_tiles(np.asarray(uv)[faces]) == 1001)
    table = np.array([_colour(name) for name in materials] or [PLAIN_GREY], np.float32)
    index = np.clip(face_material, 0, len(table) - 1)
    shells = np.array([any(word in name.lower() for word in _SHELLS) for name in materials]
                      or [False])
    return Paint(mapped, table[index], ~shells[index] | mapped)
