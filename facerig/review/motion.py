"""The head a turntable shows: its surface at each frame, deformed by the frame's shape
weights (the same curves and frame clock as the layer weights), or still.

A head without shapes, a take that drives none of them, or ``still`` gives the neutral
surface every frame, as turntables drew before heads moved; :attr:`Motion.note` says why
once. The paint (which triangles wear the maps) is fixed per head.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from facerig.heads import Head, SurfaceMesh, deform, load_mesh, surface
from facerig.review.paint import Paint, paint

if TYPE_CHECKING:
    from facerig.review.frames import Take

__all__ = ["Motion", "take_weights"]


def take_weights(head: Head, take: Take) -> tuple[np.ndarray | None, list[str]]:
    """Each of ``head``'s shapes' weight at each of ``take``'s frames (FxS float32, from its
    curves, matched by :func:`facerig.heads.frames.shape_weights`, on the layer weights'
    clock), or None for a head that therefore holds still; and the notes to show once:
    why it holds still, or what is unmatched on either side."""
    from facerig.heads.frames import shape_weights

    if not len(head.shapes):
        return None, [f"{head.source} has no shapes: the head renders still"]
    table = shape_weights(head.shapes.names, take.curves or {}, take.fps, take.table.frames,
                          rig=take.rig, source=take.name or "the curves")
    if not np.any(table.weights):
        return None, [f"the take drives none of the {len(head.shapes)} shapes of "
                      f"{head.source}: the head renders still"]
    return table.weights, table.match.notes(head.source)


class Motion:
    """``head`` deformed by ``weights`` (FxS float32: one row per turntable frame, one
    column per shape of the head, or None for a head that holds still), its triangles
    painted for ``face_materials`` (see :func:`~facerig.review.paint.paint`)."""

    def __init__(self, head: Head | SurfaceMesh, weights: np.ndarray | None = None, *,
                 face_materials: Sequence[str] = (), note: str = "") -> None:
        if isinstance(head, SurfaceMesh):  # a bare surface: still, every triangle mapped
            self.neutral, self.head, self.paint = head, None, None
        else:
            self.head = head
            self.neutral = surface(head)
            self.paint: Paint | None = paint(head.uv, head.faces, head.face_material,
                                             head.materials, face_materials)
        self.weights = None if weights is None else np.asarray(weights, np.float32)
        if self.head is None or not len(self.head.shapes) or not np.any(self.weights):
            self.weights = None
        self.note = note
        self._last: tuple[bytes, SurfaceMesh] | None = None

    @classmethod
    def of(cls, mesh: Motion | SurfaceMesh | None) -> Motion:
        """``mesh`` itself where it is a motion, else a still one of the surface ``mesh``
        (the bundled head's when None)."""
        if isinstance(mesh, Motion):
            return mesh
        return cls(load_mesh() if mesh is None else mesh)

    def rows(self, indices: np.ndarray) -> Motion:
        """The same head over the frames ``indices`` of this motion's."""
        picked = copy.copy(self)
        picked._last = None
        if self.weights is not None:
            picked.weights = self.weights[np.asarray(indices)]
        return picked

    @property
    def moving(self) -> bool:
        """Whether any frame's surface differs from the neutral."""
        return self.weights is not None

    def surface(self, index: int, neutral: bool = False) -> SurfaceMesh:
        """The surface at turntable frame ``index`` (the neutral's where ``neutral``, or
        where the head holds still); the last one is kept, so a repeat costs nothing."""
        if self.weights is None or neutral:
            return self.neutral
        row = self.weights[index]
        key = row.tobytes()
        if self._last is None or self._last[0] != key:
            self._last = (key, surface(self.head, deform(self.head, row)))
        return self._last[1]
