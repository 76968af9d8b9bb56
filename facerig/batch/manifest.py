"""The bake manifest: a JSON file beside the sequence that says what made each frame.

It records the tool and its version, the command, the sha256 of the rig, of the curves
and of every map file read, the encoding, and for each frame its layer weights and, once
written, each channel's file (size, modification time, sha256); a UDIM rig's frames are
recorded tile by tile, and resume so. ``--resume`` trusts a
frame only where the version, the rig's and maps' hashes, the encoding and the frame's
weights match the bake about to run, and its files are whole (the curves' hash is kept
for the record: a frame whose weights did not change is the same frame). The manifest is
rewritten atomically as frames finish, so it is whole or the previous one.

The hashes are those of the bytes the frames are made from. A frame is its weights (kept
as numbers) composited over a stack of maps, and each worker process reads the rig and
its maps for its stack after the plan hashed them, maybe much later (a worker that starts
late, a Dask worker started again). So each worker, once its stack is read, hashes the
rig and every map again (:func:`check_unchanged`): equal hashes before and after the read
mean the read saw the recorded bytes (short of a file changed and changed back in
between), and a file that differs stops the bake, named, before any frame is made from
it; the frames other workers made from checked stacks stay recorded, and a ``--resume``
trusts them only while every file hashes as recorded. A stack once read and checked is
what every later frame of its process is made of: a file changed after that changes no
frame, so the bake does not hash again at its end.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from facerig.errors import InputError
from facerig.io.files import sha256_file, write_text

__all__ = [
    "MANIFEST_KIND",
    "SOURCE_KEYS",
    "FileRecord",
    "FrameKey",
    "FrameRecord",
    "frame_key",
    "Manifest",
    "check_unchanged",
    "record_file",
    "read_manifest",
    "write_manifest",
]

MANIFEST_KIND = "facerig bake manifest"
#: The fields that say what a frame is made of; a resume trusts frames where all are equal.
SOURCE_KEYS = ("version", "rig_sha256", "inputs", "settings")
_FORMAT = 1


def check_unchanged(hashes: Mapping[str, str]) -> None:
    """Refuse the files (path: sha256 when the bake was planned) whose bytes differ now:
    read in between, they may not be what the manifest records. One error names each."""
    changed = []
    for path, planned in hashes.items():
        now = sha256_file(path)
        if now != planned:
            changed.append(f"{path}: changed since the bake was planned (sha256 "
                           f"{planned[:12]} then, {now[:12]} now)")
    if changed:
        it, they = ("it", "it is") if len(changed) == 1 else ("them", "they are")
        raise InputError(f"{'; '.join(changed)}; no frame was made from {it}: bake again "
                         f"once {they} final")


@dataclass(frozen=True)
class FileRecord:
    """One written file, as the manifest keeps it: its path relative to the manifest's
    folder, size, modification time (ns) and sha256."""

    path: str
    size: int
    mtime_ns: int
    sha256: str

    def beside(self, folder: Path) -> FileRecord:
        """The same record with its path relative to ``folder`` (the manifest's)."""
        return FileRecord(os.path.relpath(self.path, folder), self.size, self.mtime_ns,
                          self.sha256)

    def whole(self, folder: Path) -> bool:
        """Whether the file on disk is the one recorded: same size and time, or, where the
        time differs (a copy), the same bytes."""
        path = folder / self.path
        try:
            stat = path.stat()
        except OSError:
            return False
        if stat.st_size != self.size:
            return False
        return stat.st_mtime_ns == self.mtime_ns or sha256_file(path) == self.sha256


def record_file(path: Path) -> FileRecord:
    """The record of a file just written (its path as given: see :meth:`FileRecord.beside`)."""
    stat = path.stat()
    return FileRecord(str(path), stat.st_size, stat.st_mtime_ns, sha256_file(path))


@dataclass(frozen=True)
class FrameRecord:
    """A frame (of one UDIM tile, for a rig with tiles): its layer weights and, once
    written, each channel's file."""

    frame: int
    weights: dict[str, float]
    files: dict[str, FileRecord] = field(default_factory=dict)
    tile: int | None = None

    @property
    def key(self) -> FrameKey:
        """What the manifest knows it by (:func:`frame_key`)."""
        return frame_key(self.frame, self.tile)


#: A frame's number, or for a UDIM tile's frame ``(number, tile)``.
FrameKey = int | tuple[int, int]


def frame_key(frame: int, tile: int | None) -> FrameKey:
    """The key of ``frame`` of ``tile`` in :attr:`Manifest.frames`: the frame's number
    where the rig has no tiles (``frames[61]``), ``(frame, tile)`` where it has."""
    return frame if tile is None else (frame, tile)


@dataclass
class Manifest:
    """What a bake is made of (``source``, :data:`SOURCE_KEYS`: compared whole on resume),
    what else it records (``info``: the command, the curves, the frame rate) and what it
    has made (``frames`` by :attr:`FrameRecord.key`, in bake order)."""

    path: Path
    source: dict
    info: dict
    frames: dict[FrameKey, FrameRecord]

    @property
    def folder(self) -> Path:
        return self.path.parent

    def trusted(self, previous: Manifest | None, frame: FrameRecord,
                outputs: Mapping[str, Path]) -> FrameRecord | None:
        """``previous``'s record of ``frame`` (the manifest this one replaces, at the same
        path) where it can stand for a fresh bake of it writing ``outputs`` (channel: file):
        same source, same weights, every channel's file recorded at that path and whole on
        disk; else None."""
        if previous is None or previous.source != self.source:
            return None
        old = previous.frames.get(frame.key)
        if old is None or old.weights != frame.weights:
            return None
        for channel, path in outputs.items():
            record = old.files.get(channel)
            if record is None or record.path != os.path.relpath(path, self.folder) \
                    or not record.whole(self.folder):
                return None
        return FrameRecord(old.frame, old.weights, {c: old.files[c] for c in outputs}, old.tile)

    def to_json(self) -> str:
        """The manifest's text: kind and format, the tool, ``info``, ``source``, frames."""
        frames = [{"frame": r.frame, **({} if r.tile is None else {"tile": r.tile}),
                   "weights": r.weights, "files": {c: vars(f) for c, f in r.files.items()}}
                  for r in self.frames.values()]
        document = {"kind": MANIFEST_KIND, "format": _FORMAT, "tool": "facerig",
                    **self.info, **self.source, "frames": frames}
        return json.dumps(document, indent=1) + "\n"


def read_manifest(path: Path) -> Manifest | None:
    """The manifest at ``path``, or None where there is none or it is not a bake manifest
    of this format (a resume then rebuilds every frame)."""
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(document, dict) or document.get("kind") != MANIFEST_KIND \
            or document.get("format") != _FORMAT:
        return None
    try:
        frames = {}
        for item in document["frames"]:
            files = {c: FileRecord(**f) for c, f in item["files"].items()}
            tile = item.get("tile")
            record = FrameRecord(int(item["frame"]), dict(item["weights"]), files,
                                 None if tile is None else int(tile))
            frames[record.key] = record
        source = {key: document[key] for key in SOURCE_KEYS}
    except (KeyError, TypeError, ValueError):
        return None
    return Manifest(path, source, {}, frames)


def write_manifest(manifest: Manifest) -> None:
    """Write the manifest atomically (whole, or the previous one left in place)."""
    write_text(manifest.path, manifest.to_json())
