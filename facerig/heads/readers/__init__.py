"""Head files of every kind: one registry of formats, one dispatcher.

A folder is a set of OBJ files (the ICT-FaceKit layout: a neutral and one OBJ per
shape); a file is picked by its extension. Each reader takes a path and returns a
:class:`~facerig.heads.head.Head`; this module tells "does not exist" from "cannot be
read" first. Adding a format is one function and one line in :data:`READERS`.
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from facerig.errors import InputError
from facerig.heads.head import Head, surface
from facerig.heads.readers.gltf import read_gltf
from facerig.heads.readers.meshfile import read_meshfile
from facerig.heads.readers.obj import read_obj, read_obj_folder
from facerig.heads.surface import SurfaceMesh
from facerig.io.bundled import BUNDLED_HEAD
from facerig.io.files import check_readable

__all__ = ["HeadFormat", "FOLDER", "READERS", "head_format", "load_head", "load_mesh"]


@dataclass(frozen=True)
class HeadFormat:
    """A head format: its name (for messages) and its reader."""

    name: str
    reader: Callable[..., Head]


#: The format of a folder.
FOLDER = HeadFormat("folder of OBJ files (a neutral and one per shape)", read_obj_folder)
#: Head formats by lower-case file extension.
READERS: dict[str, HeadFormat] = {
    ".obj": HeadFormat("OBJ mesh", read_obj),
    ".ply": HeadFormat("PLY mesh", read_meshfile),
    ".glb": HeadFormat("glTF binary", read_gltf),
    ".gltf": HeadFormat("glTF", read_gltf),
}


def _accepts(reader: Callable[..., Head]) -> set[str]:
    return set(inspect.signature(reader).parameters)


def head_format(path: str | os.PathLike) -> HeadFormat:
    """The format of the head at ``path``; the error for an unknown one lists them all."""
    path = Path(path)
    if path.is_dir():
        return FOLDER
    fmt = READERS.get(path.suffix.lower())
    if fmt is None:
        raise InputError(f"{path}: unknown head format {path.suffix!r}; expected a folder of "
                         f"OBJ files or a file ending {', '.join(READERS)}")
    return fmt


def load_head(path: str | os.PathLike | None = None, *, neutral: str | None = None,
              report: Callable[[str], None] | None = None) -> Head:
    """The head at ``path``, a file or a folder (the bundled head when None).

    ``neutral`` names a folder's neutral file; ``report`` receives what was left out (a
    texture that is not read). Each option goes to the formats that have it; given to
    another, it is refused.
    """
    path = Path(BUNDLED_HEAD if path is None else path)
    if not path.is_dir():
        check_readable(path, "head")
    fmt = head_format(path)
    options = {"neutral": neutral, "report": report}
    given = {key: value for key, value in options.items() if value is not None}
    wrong = [key for key in given if key not in _accepts(fmt.reader) and key != "report"]
    if wrong:
        raise InputError(f"{path}: the option {wrong[0]!r} does not apply to this format "
                         f"({fmt.name})")
    return fmt.reader(path, **{k: v for k, v in given.items() if k in _accepts(fmt.reader)})


def load_mesh(path: str | os.PathLike | None = None) -> SurfaceMesh:
    """The neutral surface of the head at ``path`` (the bundled head when None), ready to
    draw."""
    return surface(load_head(path))
