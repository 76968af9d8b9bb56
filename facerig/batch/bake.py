"""``bake``: a performance's frames as map sequences, one file per frame and channel.

The plan (:mod:`facerig.batch.plan`) checks everything first, and a Dask cluster must
answer before anything is written; the manifest is written before the first frame and
again, atomically, as frames finish (at most every :data:`MANIFEST_EVERY` seconds, and at
the end). A frame finished but not yet in the
manifest when the bake is killed is baked again on ``--resume``: same inputs, same bytes.
The temporary file a killed worker was writing is removed at the end of the next bake.
A UDIM rig bakes one sequence per tile and channel, frame by frame within each tile.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Sequence
from contextlib import ExitStack, suppress
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

from facerig.batch.manifest import (
    FrameRecord,
    Manifest,
    frame_key,
    read_manifest,
    write_manifest,
)
from facerig.batch.plan import BakePlan, Chunk, frame_ranges, plan_bake
from facerig.batch.runners import Runner, cores, dask_runner, run_local
from facerig.batch.worker import FrameTask
from facerig.errors import FacerigError, InputError
from facerig.io.files import remove_stale_temps
from facerig.rig.weights import Weigh, rig_weights

__all__ = ["MANIFEST_EVERY", "BakeSummary", "bake", "run_plan"]

#: Seconds between two writes of the manifest while frames finish.
MANIFEST_EVERY = 0.5


@dataclass(frozen=True)
class BakeSummary:
    """What a bake did: frames baked and reused (from the manifest), files, time, where;
    ``finished`` holds the second (from the start) each baked frame finished at. For a UDIM
    rig (``tiles``) ``frames`` are the frame numbers, and a frame baked, reused or finished
    is one tile's."""

    frames: list[int]
    baked: int
    reused: int
    channels: tuple[str, ...]
    sequences: dict[str, str]
    manifest: Path
    seconds: float
    workers: int
    finished: tuple[float, ...] = ()
    notes: list[str] = field(default_factory=list)
    tiles: tuple[int, ...] = ()

    @property
    def rate(self) -> float:
        """Frames baked per second (reused frames left out)."""
        return self.baked / self.seconds if self.seconds > 0 else 0.0

    @property
    def steady_rate(self) -> float:
        """Frames per second once every worker has finished its first frame (its start:
        spawn, imports, the stack read); 0 where too few frames were baked to tell."""
        first = self.workers  # the frames that carried each worker's start
        if len(self.finished) <= first:
            return 0.0
        span = self.finished[-1] - self.finished[first - 1]
        return (len(self.finished) - first) / span if span > 0 else 0.0

    def lines(self) -> list[str]:
        """The summary a user reads at the end of a bake."""
        where = frame_ranges(self.frames)
        if self.tiles:
            where += f" in tiles {', '.join(map(str, self.tiles))}"
        unit = "tile frame(s)" if self.tiles else "frame(s)"
        lines = [f"baked {self.baked} of {len(self.frames) * max(1, len(self.tiles))} {unit} "
                 f"({where}) in {self.seconds:.1f} s, "
                 f"{self.rate:.2f} frames/s, {self.workers} worker(s); "
                 f"{self.baked * len(self.channels)} file(s) written"]
        if self.steady_rate:
            lines.append(f"  first frame after {self.finished[0]:.1f} s, then "
                         f"{self.steady_rate:.2f} frames/s")
        if self.reused:
            lines.append(f"  reused {self.reused} {unit} the manifest vouches for")
        lines += [f"  {channel:<9} {pattern}" for channel, pattern in self.sequences.items()]
        lines.append(f"  manifest  {self.manifest}")
        lines += [f"  note: {note}" for note in self.notes]
        return lines


def _clear_temporaries(plan: BakePlan) -> None:
    """Remove what writes interrupted by a dead worker left in the output folders."""
    folders = {p.parent for files in plan.outputs.values() for p in files.values()}
    for folder in sorted(folders | {plan.manifest.path.parent}):
        remove_stale_temps(folder)


def _runner(stack: ExitStack, tasks: Sequence[FrameTask], workers: int,
            dask: str | None) -> Runner:
    """What runs the tasks: local processes, or a Dask cluster that has answered."""
    workers = min(workers, max(1, len(tasks)))
    if dask is None or not tasks:  # every frame reused: no cluster to ask
        return partial(run_local, workers=workers)
    return stack.enter_context(dask_runner(dask, workers))


def run_plan(plan: BakePlan, *, workers: int | None = None, dask: str | None = None,
             resume: bool = False, progress: bool = True) -> BakeSummary:
    """Bake a checked plan: frames the previous manifest vouches for are kept (``resume``),
    the rest go to the workers; the manifest follows the frames as they finish."""
    workers = cores() if workers is None else workers
    if workers < 1:
        raise InputError(f"--workers {workers}: expected at least 1")
    start = time.perf_counter()
    manifest: Manifest = plan.manifest
    previous = read_manifest(manifest.path) if resume else None
    todo: list[FrameRecord] = []
    for record in plan.frames:
        kept = manifest.trusted(previous, record, plan.outputs[record.key])
        manifest.frames[record.key] = kept or record
        if kept is None:
            todo.append(record)
    reused = len(plan.frames) - len(todo)
    tasks = [plan.task(record) for record in todo]
    with ExitStack() as stack:  # the cluster answers before the manifest is touched
        run = _runner(stack, tasks, workers, dask)
        write_manifest(manifest)
        return _run_tasks(plan, run, tasks, reused, start, progress)


def _run_tasks(plan: BakePlan, run: Runner, tasks: list[FrameTask], reused: int,
               start: float, progress: bool) -> BakeSummary:
    """The frames of ``tasks`` through ``run``, the manifest following them."""
    from tqdm import tqdm

    manifest = plan.manifest
    used: set[str] = set()
    finished: list[float] = []
    bar = tqdm(total=len(plan.frames), initial=reused, unit="frame", desc="bake",
               disable=not progress, file=sys.stderr, dynamic_ncols=True, smoothing=0.1)
    written = time.monotonic()
    try:
        for result in run(plan.spec, plan.encoding, tasks):
            record = manifest.frames[frame_key(result.frame, result.tile)]
            files = {c: r.beside(manifest.folder) for c, r in result.files.items()}
            manifest.frames[record.key] = FrameRecord(record.frame, record.weights, files,
                                                      record.tile)
            used.add(result.worker)
            finished.append(time.perf_counter() - start)
            bar.update(1)
            if time.monotonic() - written >= MANIFEST_EVERY:
                write_manifest(manifest)
                written = time.monotonic()
    except BaseException:
        bar.close()
        with suppress(FacerigError):  # a full disk may refuse it too: report the first error
            write_manifest(manifest)  # what is done stays done, whatever stopped the bake
        raise
    bar.close()
    write_manifest(manifest)
    _clear_temporaries(plan)
    return BakeSummary(list(dict.fromkeys(r.frame for r in plan.frames)), len(tasks), reused,
                       plan.channels, {c: plan.sequence.pattern(c) for c in plan.channels},
                       manifest.path, time.perf_counter() - start, len(used), tuple(finished),
                       plan.notes, plan.rig.tiles)


def bake(
    rig: str | os.PathLike,
    curves: str | os.PathLike,
    template: str | os.PathLike,
    *,
    fps: float = 24.0,
    frames: str | None = None,
    channels: Sequence[str] = ("normal",),
    bits: str | None = None,
    compression: str | None = None,
    workers: int | None = None,
    dask: str | None = None,
    chunk: Chunk | None = None,
    resume: bool = False,
    repair: bool = False,
    mkdir: bool = False,
    manifest: str | os.PathLike | None = None,
    progress: bool = True,
    command: Sequence[str] = (),
    weigh: Weigh = rig_weights,
) -> BakeSummary:
    """Bake ``rig`` driven by ``curves`` over ``frames`` (default: the curves' span) into
    the sequence ``template`` names, one per channel; see :func:`plan_bake` for the checks
    and :func:`run_plan` for the running. ``workers`` defaults to the cores; ``dask`` is
    ``local`` or a scheduler's ``tcp://HOST:PORT``; ``weigh`` gives the layer weights
    (:func:`plan_bake`)."""
    plan = plan_bake(rig, curves, template, fps=fps, frames=frames, channels=channels,
                     bits=bits, compression=compression, chunk=chunk, repair=repair,
                     mkdir=mkdir, manifest=manifest, command=command, weigh=weigh)
    return run_plan(plan, workers=workers, dask=dask, resume=resume, progress=progress)
