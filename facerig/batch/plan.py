"""Everything a bake checks and decides before its first frame: the sequence and its
encoding, the rig and every file it needs (all missing ones named at once), the frames
and their weights (a farm chunk of them), the output folders (writable), the hashes the
manifest records and each worker checks once it has read its stack
(:mod:`facerig.batch.manifest` says why).

The frames are the range given, or else the curves' span; only the span is held to the
limit on a take's length, so a range within a take of days is baked. A UDIM rig's frames
are planned tile by tile (every frame of tile 1001, then of 1002, ...), one sequence per
tile and channel, its template holding ``<UDIM>``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from facerig import __version__
from facerig.batch.manifest import FrameKey, FrameRecord, Manifest, frame_key
from facerig.batch.outputs import FrameFormat, check_encoding
from facerig.batch.worker import FrameTask, StackSpec
from facerig.curves.curve import Curve
from facerig.curves.timing import parse_frame_range
from facerig.errors import InputError
from facerig.io.files import (
    check_readable,
    check_writable,
    ensure_folder,
    inputs_kept,
    sha256_file,
)
from facerig.io.sequences import UDIM, SequencePath, check_tile_output, parse_sequence
from facerig.rig import Problem, Rig, RigError, load_rig
from facerig.rig.weights import Weigh, curve_frames, load_curves, rig_weights

__all__ = ["Chunk", "BakePlan", "plan_bake", "chunk_frames", "frame_ranges"]

#: How near (in frames) to a curve's end a frame counts as on it, as ``curve_frames`` counts.
_FRAME_SLACK = 1e-6


@dataclass(frozen=True)
class Chunk:
    """Frames ``index * size`` to ``(index + 1) * size - 1`` of the range (0-based index),
    as a farm manager hands one task its share."""

    size: int
    index: int


@dataclass
class BakePlan:
    """A checked bake: its sequence, channels and encoding, each frame's record (weights)
    and files (by :attr:`FrameRecord.key`), the manifest it will write, and
    what workers need to build their stacks."""

    rig: Rig
    sequence: SequencePath
    channels: tuple[str, ...]
    encoding: FrameFormat
    frames: list[FrameRecord]
    outputs: dict[FrameKey, dict[str, Path]]
    manifest: Manifest
    spec: StackSpec
    notes: list[str] = field(default_factory=list)

    def task(self, record: FrameRecord) -> FrameTask:
        """The worker's task for one frame."""
        outputs = self.outputs[record.key]
        return FrameTask(record.frame, tuple(record.weights.items()),
                         tuple((c, str(p)) for c, p in outputs.items()), record.tile)


def frame_ranges(frames: Sequence[int]) -> str:
    """Frames as ranges of consecutive numbers: ``1001-1240``, ``1-3,7,9-10``."""
    parts: list[str] = []
    start = previous = None
    for frame in [*frames, None]:
        if start is not None and (frame is None or frame != previous + 1):
            parts.append(str(start) if start == previous else f"{start}-{previous}")
            start = None
        if frame is not None and start is None:
            start = frame
        previous = frame
    return ",".join(parts) or "(none)"


def chunk_frames(frames: np.ndarray, chunk: Chunk | None) -> np.ndarray:
    """The frames of one chunk of the range (all of them for None)."""
    if chunk is None:
        return frames
    if chunk.size < 1:
        raise InputError(f"--chunk {chunk.size}: a chunk holds at least 1 frame")
    count = math.ceil(len(frames) / chunk.size)
    if not 0 <= chunk.index < count:
        raise InputError(f"--chunk-index {chunk.index}: the range's {len(frames)} frames make "
                         f"{count} chunk(s) of {chunk.size}, indexed 0 to {count - 1}")
    return frames[chunk.index * chunk.size:(chunk.index + 1) * chunk.size]


def _check_files(rig: Rig, channels: Sequence[str]) -> list[Path]:
    """The files a bake of ``channels`` reads (the normal maps and masks always), each
    checked readable; one error names every file that is not, where the rig names it."""
    lacking = [channel for channel in channels if channel not in rig.base]
    if lacking:
        raise InputError(f"{rig.path}: the base has no {', '.join(lacking)} map to bake; "
                         f"it has {', '.join(rig.base)}")
    problems, files = [], {}
    for _, kind, asset in rig.tile_assets():
        if kind not in (*channels, "normal", "mask") or asset.path in files:
            continue
        files[asset.path] = None
        try:
            check_readable(asset.path)
        except InputError as exc:
            problems.append(Problem(rig.path, asset.mark.line, asset.mark.column, str(exc)))
    if problems:
        raise RigError(problems)
    return list(files)


def _check_outputs(paths: Sequence[Path], mkdir: bool) -> None:
    """Refuse outputs in a folder that is missing (unless ``mkdir``) or not writable, and
    outputs that are folders, before any frame is composited."""
    for folder in dict.fromkeys(path.parent for path in paths):
        if not folder.is_dir():
            if not mkdir:
                raise InputError(f"{folder}: output folder does not exist; create it or pass "
                                 f"--mkdir")
            ensure_folder(folder)
        check_writable(folder)
    for path in paths:
        if path.is_dir():
            raise InputError(f"{path}: cannot write a frame there, it is a folder")


def _weights(rig: Rig, curves_path: Path, fps: float, frames: str | None, chunk: Chunk | None,
             notes: list[str], weigh: Weigh) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The frames to bake (the range, or the curves' span, or a chunk of either) and each
    layer's weight there, by ``weigh``; a note where they reach past the curves (the
    curves' infinity rules give the weights there: held, by default)."""
    source = str(curves_path)
    curves = load_curves(curves_path, fps)
    if frames is None:
        numbers = curve_frames(curves, fps, source=source)
    else:
        numbers = parse_frame_range(frames)
        unique, counts = np.unique(numbers, return_counts=True)
        if (counts > 1).any():
            raise InputError(f"--frames {frames}: frame {unique[counts > 1][0]} is in the "
                             f"range twice")
    numbers = chunk_frames(numbers, chunk)
    table = weigh(rig, curves, fps, frames=numbers, source=source)
    notes += _outside_curves(curves, fps, numbers)
    return numbers, table.weights


def _outside_curves(curves: Mapping[str, Curve], fps: float, frames: np.ndarray) -> list[str]:
    """A note for the frames before the curves start and one for those after they end,
    from the curves' ends alone (a range given is not held to the limit of a span)."""
    start = min(curve.start for curve in curves.values()) * fps
    end = max(curve.end for curve in curves.values()) * fps
    notes = []
    for side, outside in (("before the curves start", frames < start - _FRAME_SLACK),
                          ("after the curves end", frames > end + _FRAME_SLACK)):
        if outside.any():
            notes.append(f"frames {frame_ranges(frames[outside].tolist())} lie {side} "
                         f"(frames {start:.10g}-{end:.10g} at {fps:g} fps): the curves' "
                         f"infinity gives their weights")
    return notes


def plan_bake(
    rig_path: str | os.PathLike,
    curves_path: str | os.PathLike,
    template: str | os.PathLike,
    *,
    fps: float,
    frames: str | None = None,
    channels: Sequence[str] = ("normal",),
    bits: str | None = None,
    compression: str | None = None,
    chunk: Chunk | None = None,
    repair: bool = False,
    mkdir: bool = False,
    manifest: str | os.PathLike | None = None,
    command: Sequence[str] = (),
    weigh: Weigh = rig_weights,
) -> BakePlan:
    """Check a bake and decide its frames and files; nothing is written but the output
    folders ``mkdir`` allows. Errors come in the order a user fixes them: the template and
    encoding, the rig, its files (every missing one at once), the curves and range, the
    outputs (none may be a file the bake reads). ``weigh`` gives the layer weights, as
    :func:`~facerig.rig.weights.rig_weights` does (tension mode passes its own)."""
    sequence = parse_sequence(template)
    channels = tuple(channels)
    if len(channels) > 1 and not sequence.has_channel:
        raise InputError(f"{template}: names one sequence but {len(channels)} channels are "
                         f"baked; put {{channel}} in it (e.g. face_{{channel}}.####.exr)")
    with inputs_kept() as read:  # the rig, its maps and the curves, as they are read
        rig = load_rig(rig_path)
        check_tile_output("-o", template, rig.tiles, rig.path,
                          f"face_{{channel}}.{UDIM}.####.exr")
        tiles = rig.tiles or (None,)
        encoding = check_encoding(sequence.path(0, channels[0], tiles[0]), channels,
                                  bits=bits, compression=compression, convention=rig.convention)
        inputs = _check_files(rig, channels)
        notes: list[str] = []
        numbers, weights = _weights(rig, Path(curves_path), fps, frames, chunk, notes, weigh)
    outputs = {frame_key(int(f), tile): {c: sequence.path(int(f), c, tile).absolute()
                                         for c in channels}
               for tile in tiles for f in numbers}
    name = ".manifest.json" if chunk is None else f".chunk{chunk.index}.manifest.json"
    manifest_path = Path(manifest) if manifest is not None else sequence.beside(name)
    for tile in tiles:
        of = "" if tile is None else f" of tile {tile}"
        for frame in numbers:
            for channel, path in outputs[frame_key(int(frame), tile)].items():
                read.refuse(path, f"-o {template}: frame {frame}{of}'s {channel} file {path}")
    read.refuse(manifest_path, f"the manifest {manifest_path}")
    _check_outputs([p for files in outputs.values() for p in files.values()]
                   + [manifest_path.absolute()], mkdir)

    rig_sha = sha256_file(rig.path)
    maps = {path: sha256_file(path) for path in inputs}
    hashes = {os.path.relpath(path, rig.path.parent): sha for path, sha in maps.items()}
    settings = {"format": encoding.suffix, "bits": encoding.bits,
                "compression": encoding.compression, "convention": encoding.convention,
                "repair": repair}
    source = {"version": __version__, "rig_sha256": rig_sha, "inputs": hashes,
              "settings": settings}
    info = {"command": list(command), "rig": str(rig_path), "curves": str(curves_path),
            "curves_sha256": sha256_file(curves_path), "fps": fps, "channels": list(channels),
            "sequences": {c: sequence.pattern(c) for c in channels},
            "range": frame_ranges(numbers.tolist()), **({"tiles": list(rig.tiles)}
                                                        if rig.tiles else {})}
    layer_weights = [{layer: float(w[i]) for layer, w in weights.items()}
                     for i in range(len(numbers))]
    records = [FrameRecord(int(f), layer_weights[i], tile=tile)
               for tile in tiles for i, f in enumerate(numbers)]
    planned = {rig.path: rig_sha, **maps}  # what each worker checks once it has read them
    spec = StackSpec(str(rig.path.absolute()), channels, repair,
                     tuple((str(path.absolute()), sha) for path, sha in planned.items()))
    return BakePlan(rig, sequence, channels, encoding, records, outputs,
                    Manifest(manifest_path, source, info, {}), spec, notes)
