"""Curve files of every kind: one registry of readers by file extension, one dispatcher.

Each reader is a pure function ``reader(data, *, source, ...) -> {channel: Curve}`` over
the file's bytes; this module does the file I/O (with "does not exist" and "cannot be
read" kept apart) and passes on only the options a reader accepts. Adding a format is
one function and one line in :data:`READERS`.
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Callable
from functools import partial
from pathlib import Path

from facerig.curves.readers.anim import parse_anim
from facerig.curves.curve import Curve
from facerig.errors import InputError
from facerig.io.files import read_bytes
from facerig.curves.readers.gltf import parse_gltf
from facerig.curves.readers.keyframes import parse_keyframes
from facerig.curves.readers.livelink import parse_livelink

__all__ = ["READERS", "read_curves", "formats"]

Reader = Callable[..., dict[str, Curve]]

#: Curve readers by lower-case file extension.
READERS: dict[str, Reader] = {
    ".anim": parse_anim,
    ".csv": parse_livelink,
    ".yaml": parse_keyframes,
    ".yml": parse_keyframes,
    ".json": partial(parse_keyframes, is_json=True),
    ".gltf": parse_gltf,
    ".glb": parse_gltf,
}


def formats() -> list[str]:
    """The file extensions :func:`read_curves` reads."""
    return list(READERS)


def _accepts(reader: Reader) -> set[str]:
    return set(inspect.signature(reader).parameters)


def read_curves(path: str | os.PathLike, *, fps: float | None = None) -> dict[str, Curve]:
    """The curves of a file, by channel name as the file writes it; times in seconds.

    The reader is picked by extension (:data:`READERS`). ``fps`` is the frame rate for
    files that need one and do not say (a ``.anim`` without ``timeUnit``, keyframes in
    frames without ``fps``, a Live Link take's timecode rate); glTF times are seconds.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in READERS:
        raise InputError(f"{path}: unknown curve file type {suffix or '(none)'!r}; expected "
                         f"one of {', '.join(READERS)}")
    reader = READERS[suffix]
    options: dict[str, object] = {"source": path}
    accepted = _accepts(reader)
    if fps is not None and "fps" in accepted:
        options["fps"] = fps
    if "load_uri" in accepted:
        options["load_uri"] = lambda uri: read_bytes(path.parent / uri, "glTF buffer")
    return reader(read_bytes(path, "curve file"), **options)
