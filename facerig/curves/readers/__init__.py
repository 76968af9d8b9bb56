"""Curve files of every kind: one registry of formats by file extension, one dispatcher.

Each reader is a pure function ``reader(data, *, source, ...) -> {channel: Curve}`` over
the file's bytes; this module does the file I/O (with "does not exist" and "cannot be
read" kept apart) and passes on only the options a reader accepts. Each format's entry
says how the times of its keys are found, and which option of :func:`read_curves` gives
the rate where the file does not. Adding a format is one function and one line in
:data:`READERS`.
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

from facerig.curves.curve import Curve
from facerig.curves.readers.anim import parse_anim
from facerig.curves.readers.gltf import parse_gltf
from facerig.curves.readers.keyframes import parse_keyframes
from facerig.curves.readers.livelink import parse_livelink
from facerig.errors import InputError
from facerig.io.files import read_bytes

__all__ = ["CurveFormat", "READERS", "read_curves"]

Reader = Callable[..., dict[str, Curve]]


@dataclass(frozen=True)
class CurveFormat:
    """A curve file format: its name, its reader, and how its key times are found.

    ``rate_option`` is the :func:`read_curves` option that gives the rate where the file
    states none (``fps``, ``take_fps``), or None for a format whose times are seconds.
    """

    name: str
    reader: Reader
    rate: str
    rate_option: str | None


_KEYFRAMES_RATE = "keys in frames at its fps, else at the fps given"

#: Curve formats by lower-case file extension.
READERS: dict[str, CurveFormat] = {
    ".anim": CurveFormat("Maya .anim", parse_anim,
                         "key times in frames of its timeUnit, else of the fps given", "fps"),
    ".csv": CurveFormat("Live Link Face take", parse_livelink,
                        "its timecode rate: take_fps if given, else found from the timecode",
                        "take_fps"),
    ".yaml": CurveFormat("keyframes (YAML)", parse_keyframes, _KEYFRAMES_RATE, "fps"),
    ".yml": CurveFormat("keyframes (YAML)", parse_keyframes, _KEYFRAMES_RATE, "fps"),
    ".json": CurveFormat("keyframes (JSON)", partial(parse_keyframes, is_json=True),
                         _KEYFRAMES_RATE, "fps"),
    ".gltf": CurveFormat("glTF animation", parse_gltf, "key times in seconds", None),
    ".glb": CurveFormat("glTF animation", parse_gltf, "key times in seconds", None),
}


def _accepts(reader: Reader) -> set[str]:
    return set(inspect.signature(reader).parameters)


def read_curves(path: str | os.PathLike, *, fps: float | None = None,
                take_fps: float | None = None, gaps: str | None = None,
                animation: int | str | None = None,
                report: Callable[[str], None] | None = None) -> dict[str, Curve]:
    """The curves of a file, by channel name as the file writes it; times in seconds.

    The format is picked by extension (:data:`READERS`); its entry says which rate
    applies: ``fps`` for files in frames that do not state their rate (a ``.anim``
    without ``timeUnit``, keyframes without ``fps``), ``take_fps`` for a Live Link Face
    take's timecode rate (found from the timecode when not given). ``gaps`` (Live Link
    dropouts) and ``animation`` (glTF) apply to the formats that have them; given to
    another, they are refused. ``report`` receives what was found or assumed (the rate,
    dropouts, ignored columns; a reader that reports nothing gets its format's rule of
    time), one line each.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in READERS:
        raise InputError(f"{path}: unknown curve file type {suffix or '(none)'!r}; expected "
                         f"one of {', '.join(READERS)}")
    entry = READERS[suffix]
    accepted = _accepts(entry.reader)
    options: dict[str, object] = {"source": path}
    if take_fps is not None and entry.rate_option != "take_fps":
        raise InputError(f"{path}: a take's timecode rate (take_fps) was given, but a "
                         f"{entry.name} has no timecode")
    rate = {"fps": fps, "take_fps": take_fps}.get(entry.rate_option or "")
    if rate is not None:
        options["fps"] = rate
    for option, value in (("gaps", gaps), ("animation", animation)):
        if value is None:
            continue
        if option not in accepted:
            raise InputError(f"{path}: the option {option} does not apply to a {entry.name}")
        options[option] = value
    if "load_uri" in accepted:
        options["load_uri"] = lambda uri: read_bytes(path.parent / uri, "glTF buffer")
    if report is not None and "report" in accepted:
        options["report"] = report  # the reader says what it found
    elif report is not None:
        given = f" ({fps:g} fps given)" if entry.rate_option == "fps" and fps else ""
        report(f"{path}: {entry.name}, {entry.rate}{given}")
    return entry.reader(read_bytes(path, "curve file"), **options)
