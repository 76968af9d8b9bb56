"""Head files of every kind: one registry of formats, one dispatcher.

A folder is a set of OBJ files (the ICT-FaceKit layout: a neutral and one OBJ per
shape); a file is picked by its extension. Each reader takes a path and returns a
:class:`~facerig.heads.head.Head`; this module tells "does not exist" from "cannot be
read" first. Adding a format is one function and one line in :data:`READERS`.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from facerig.errors import InputError
from facerig.heads.head import Head, surface
from facerig.heads.readers.meshfile import read_meshfile
from facerig.heads.surface import SurfaceMesh
from facerig.io.bundled import BUNDLED_HEAD
from facerig.io.files import check_readable

__all__ = ["HeadFormat", "READERS", "load_head", "load_mesh"]


@dataclass(frozen=True)
class HeadFormat:
    """A head format: its name, its reader, and whether it carries blendshapes."""

    name: str
    reader: Callable[[Path], Head]
    shapes: bool


#: Head formats by lower-case file extension.
READERS: dict[str, HeadFormat] = {
    ".obj": HeadFormat("OBJ mesh", read_meshfile, False),
    ".ply": HeadFormat("PLY mesh", read_meshfile, False),
    ".glb": HeadFormat("glTF binary", read_meshfile, False),
    ".gltf": HeadFormat("glTF", read_meshfile, False),
}


def load_head(path: str | os.PathLike | None = None) -> Head:
    """The head at ``path``, a file or a folder (the bundled head when None)."""
    if path is None:
        path = BUNDLED_HEAD
    given = Path(path)
    if given.is_dir():
        raise InputError(f"{given}: is a folder, and no folder format is known yet")
    checked = check_readable(given, "head")
    fmt = READERS.get(checked.suffix.lower())
    if fmt is None:
        raise InputError(f"{checked}: unknown head format {checked.suffix!r}; expected a "
                         f"folder of OBJ files or one of {', '.join(READERS)}")
    return fmt.reader(checked)


def load_mesh(path: str | os.PathLike | None = None) -> SurfaceMesh:
    """The neutral surface of the head at ``path`` (the bundled head when None), ready to
    draw."""
    return surface(load_head(path))
