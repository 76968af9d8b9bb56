"""The files a rig names, through the engine: checking them all, and the normal maps of
its poses (in each UDIM tile, for a rig with tiles).

:func:`check_files` loads every map and mask a rig names as :class:`LayerStack` does (so
"readable" means the pixels decode, not only the header) and reports, at the line and
column where the file is named, a file that is missing or unreadable, a normal map that
does not decode, a mask channel the file lacks, and a size that differs from the base
normal map.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from facerig.engine.composite import Compositor
from facerig.engine.stack import LayerStack
from facerig.rig import Problem, Rig, load_rig

__all__ = ["check_files", "validate_rig", "poses_normals", "pose_normals", "pose_tiles"]


def check_files(rig: Rig) -> list[Problem]:
    """Every problem with the files ``rig`` names, each placed where the file is named."""
    return LayerStack.check(rig)


def validate_rig(path: str | os.PathLike) -> Rig:
    """Load a rig and check every file it names; one error lists every problem found."""
    return load_rig(path, check=check_files)


def poses_normals(
    rig: Rig, poses: Sequence[str], *, repair: bool = False
) -> dict[str, np.ndarray]:
    """The composited normal map of each named pose: the base with each layer over it, in
    stack order, weighted by the pose's layer weight times the layer's mask, with the rig's
    method. Every map is read once, however many poses use it."""
    weights = {pose: rig.pose_weights(pose) for pose in poses}
    frames = Compositor(LayerStack.from_rig(rig, channels=["normal"], repair=repair))
    return {pose: np.array(frames(w)["normal"]) for pose, w in weights.items()}


def pose_normals(rig: Rig, pose: str, *, repair: bool = False) -> np.ndarray:
    """The composited normal map of one named pose (see :func:`poses_normals`)."""
    return poses_normals(rig, [pose], repair=repair)[pose]


def pose_tiles(rig: Rig, pose: str, *, repair: bool = False) -> dict[int | None, np.ndarray]:
    """The composited normal map of one named pose in each UDIM tile of ``rig``, by tile
    (``{None: map}`` for a rig of one tile); each tile is a stack of its own."""
    return {tile: pose_normals(tile_rig, pose, repair=repair)
            for tile, tile_rig in rig.per_tile().items()}
