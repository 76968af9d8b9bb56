"""Frame-sequence paths: the padding tokens of the field, ``{channel}`` naming, and UDIM
tiles (``<UDIM>``, as Mari writes it).

A template names one file per frame through exactly one frame token in its file name:

* ``####`` (one digit per ``#``, Nuke and oiiotool), ``@@@@`` (the same with ``@``,
  RenderMan and Katana);
* ``%04d`` (printf: ``%d`` is unpadded), Nuke and ffmpeg;
* ``$F4`` (Houdini: ``$F`` is unpadded).

``{channel}`` anywhere in the template names the map a sequence holds (``normal``,
``albedo``...), so one template names every channel's sequence. A frame is written as
printf writes it: ``-5`` with ``####`` is ``-005``, and a frame wider than the padding
keeps all its digits.

``<UDIM>`` anywhere in a template names the UV tile a sequence holds, as Mari, Nuke,
RenderMan and Houdini number them: ``1001 + floor(u) + 10 floor(v)``. A map path holding
``<UDIM>`` names one file per tile; :func:`find_tiles` lists the tiles on disk, 1001 to
1100 (ten tiles across, ten up).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from facerig.errors import InputError, did_you_mean

__all__ = ["FRAME_TOKENS", "UDIM", "TILES", "SequencePath", "parse_sequence", "is_sequence",
           "frames_on_disk", "fill_tile", "find_tiles", "check_tile_output"]

#: The frame tokens a template may hold, as the user would write each.
FRAME_TOKENS = ("####", "%04d", "$F4", "@@@@")

_TOKEN = re.compile(r"#+|@+|%0?(\d*)d|\$F(\d*)")
_FIELD = re.compile(r"\{([^{}]*)\}")
_FIELDS = ("channel",)
_SEPARATORS = "._- "
#: The token a path names its UDIM tile by (Mari's spelling).
UDIM = "<UDIM>"
#: The tiles a map may have: u 0..9, v 0..9.
TILES = range(1001, 1101)


def fill_tile(path: str | os.PathLike, tile: int) -> Path:
    """``path`` with its ``<UDIM>`` made ``tile``'s number."""
    return Path(os.fspath(path).replace(UDIM, str(tile)))


def find_tiles(path: str | os.PathLike) -> tuple[tuple[int, ...], list[str]]:
    """The tiles of a ``<UDIM>`` path that exist on disk, in order, and the files that look
    like tiles but are not one (a number outside 1001-1100), by name. ``<UDIM>`` must be in
    the file name, once."""
    folder, name = os.path.split(os.fspath(path))
    if name.count(UDIM) != 1 or UDIM in folder:
        raise InputError(f"{path}: {UDIM} must be in the file name, once")
    head, tail = name.split(UDIM)
    pattern = re.compile(re.escape(head) + r"(\d{4})" + re.escape(tail))
    try:
        names = sorted(os.listdir(folder or "."))
    except OSError:
        names = []
    numbers = [(int(m.group(1)), n) for n in names if (m := pattern.fullmatch(n))]
    return (tuple(t for t, _ in numbers if t in TILES),
            [n for t, n in numbers if t not in TILES])


def check_tile_output(option: str, path: str | os.PathLike, tiles: tuple[int, ...],
                      source: str | os.PathLike, example: str) -> None:
    """Refuse an output ``path`` (given as ``option``) that lacks ``<UDIM>`` where the maps
    of ``source`` have ``tiles``, or that holds it where they have none; ``example`` is an
    output that would do."""
    text = os.fspath(path)
    if tiles and UDIM not in text:
        raise InputError(f"{option} {text}: {source}'s maps are UDIM tiles "
                         f"({', '.join(map(str, tiles))}); put {UDIM} where the tile goes "
                         f"(e.g. {example})")
    if not tiles and UDIM in text:
        raise InputError(f"{option} {text}: names a {UDIM} tile, but no map of {source} "
                         f"does; take {UDIM} out")


def _padding(token: re.Match) -> int:
    text = token.group(0)
    if text[0] in "#@":
        return len(text)
    digits = token.group(1) if text[0] == "%" else token.group(2)
    return int(digits) if digits else 0


@dataclass(frozen=True)
class SequencePath:
    """A parsed template: the text around its frame token, and the padding it asks for."""

    template: str
    head: str
    tail: str
    padding: int

    @property
    def suffix(self) -> str:
        """The file type of every frame (``.exr``), lower case."""
        return Path("0" + self.tail).suffix.lower()

    @property
    def has_channel(self) -> bool:
        """Whether the template names its channel (``{channel}``)."""
        return "{channel}" in self.template

    @property
    def has_tile(self) -> bool:
        """Whether the template names a UDIM tile (``<UDIM>``)."""
        return UDIM in self.template

    def path(self, frame: int, channel: str | None = None, tile: int | None = None) -> Path:
        """The file of ``frame`` (of ``channel``'s sequence, and ``tile``'s, where the
        template names them)."""
        if self.has_channel and channel is None:
            raise InputError(f"{self.template}: names a {{channel}}; say which")
        if self.has_tile and tile is None:
            raise InputError(f"{self.template}: names a {UDIM} tile; say which")
        number = f"{int(frame):0{self.padding}d}"
        return Path(self._fill(self.head, channel, tile) + number
                    + self._fill(self.tail, channel, tile))

    def pattern(self, channel: str | None = None) -> str:
        """The template of one channel's sequence, with its frame token as ``####``
        (``#`` for an unpadded one) and ``<UDIM>`` kept, as logs and the manifest show it."""
        token = "#" * max(1, self.padding)
        return self._fill(self.head, channel) + token + self._fill(self.tail, channel)

    def beside(self, suffix: str) -> Path:
        """A file beside the sequence, named for it without frame, channel or tile: the
        template ``out/face_{channel}.<UDIM>.####.exr`` and ``.manifest.json`` give
        ``out/face.manifest.json``."""
        text = (self.head + self.tail).replace("{channel}", "").replace(UDIM, "")
        folder, name = os.path.split(text)
        stem = name[: len(name) - len(self.suffix)]
        stem = re.sub(f"[{re.escape(_SEPARATORS)}]+", lambda m: m.group(0)[0], stem)
        stem = stem.strip(_SEPARATORS) or "sequence"
        return Path(folder or ".") / f"{stem}{suffix}"

    @staticmethod
    def _fill(text: str, channel: str | None, tile: int | None = None) -> str:
        if channel is not None:
            text = text.replace("{channel}", channel)
        return text if tile is None else text.replace(UDIM, str(tile))


def parse_sequence(template: str | os.PathLike) -> SequencePath:
    """Parse a template holding one frame token in its file name, only ``{channel}``
    between braces and ``<UDIM>`` where a tile goes; refuse any other with a message that
    says what was found."""
    text = os.fspath(template)
    for field in _FIELD.finditer(text):
        if field.group(1) not in _FIELDS:
            raise InputError(f"{text}: unknown field {field.group(0)!r}; a sequence template "
                             f"names only {{channel}}{did_you_mean(field.group(1), _FIELDS)}")
    tokens = list(_TOKEN.finditer(text))
    if not tokens:
        raise InputError(f"{text}: no frame number in the file name; put one of "
                         f"{', '.join(FRAME_TOKENS)} where the frame goes "
                         f"(e.g. face_normal.####.exr)")
    if len(tokens) > 1:
        found = ", ".join(f"{t.group(0)!r} at character {t.start() + 1}" for t in tokens)
        raise InputError(f"{text}: {len(tokens)} frame tokens ({found}); a sequence template "
                         f"holds exactly one")
    token = tokens[0]
    head, tail = text[: token.start()], text[token.end():]
    if os.sep in tail or (os.altsep and os.altsep in tail):
        raise InputError(f"{text}: the frame token {token.group(0)!r} is in a folder name; "
                         f"it must be in the file name")
    if not Path("0" + tail).suffix:
        raise InputError(f"{text}: no file type after the frame token; expected e.g. .exr")
    return SequencePath(text, head, tail, _padding(token))


def is_sequence(text: str | os.PathLike) -> bool:
    """Whether ``text`` holds a frame token in its file name (a template, not one file)."""
    return _TOKEN.search(os.path.basename(os.fspath(text))) is not None


def frames_on_disk(sequence: SequencePath) -> list[int]:
    """The frames of a template without ``{channel}`` or ``<UDIM>`` whose files exist,
    ascending: names with the template's text around a frame number that is written as
    :meth:`SequencePath.path` writes it."""
    if sequence.has_channel or sequence.has_tile:
        raise InputError(f"{sequence.template}: names a {{channel}} or {UDIM}; expected one "
                         f"file a frame")
    folder, stem = os.path.split(sequence.head)
    name = re.compile(re.escape(stem) + r"(-?\d+)" + re.escape(sequence.tail) + r"\Z")
    try:
        entries = os.listdir(folder or ".")
    except OSError as exc:
        raise InputError(f"{sequence.template}: cannot list {folder or '.'}: "
                         f"{exc.strerror or exc}") from None
    found = (name.match(entry) for entry in entries)
    frames = {int(m.group(1)) for m in found if m}
    return sorted(f for f in frames if sequence.path(f).is_file())
