"""Where a bake's frames run: in this process, in local worker processes, or as tasks on
a Dask cluster (a ``LocalCluster`` started for the bake, or a scheduler already running),
through :mod:`facerig.workers`. Each runner yields frames as they finish, in any order; the
bytes do not depend on it. A Dask runner connects before the bake writes anything.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from functools import partial

from facerig import workers as pool
from facerig.batch.outputs import FrameFormat
from facerig.batch.worker import FrameResult, FrameTask, StackSpec, run_frame
from facerig.workers import CONNECT_TIMEOUT, cores, threads_per_worker

__all__ = ["CONNECT_TIMEOUT", "Runner", "cores", "run_local", "dask_runner"]

#: Runs a bake's frame tasks (a stack's spec, the encoding, the tasks), yielding each
#: frame as it finishes.
Runner = Callable[[StackSpec, FrameFormat, Sequence[FrameTask]], Iterator[FrameResult]]

#: What a bake whose worker died tells its user.
_RESUME = "the frames written are whole: rerun with --resume"


def _frame(job: tuple[StackSpec, FrameFormat], task: FrameTask) -> FrameResult:
    return run_frame(*job, task)


def run_local(spec: StackSpec, encoding: FrameFormat, tasks: Sequence[FrameTask],
              workers: int) -> Iterator[FrameResult]:
    """Frames in this process (one worker) or in ``workers`` spawned processes, each
    building its stack once. A worker that dies ends the bake (``--resume`` goes on)."""
    if workers > 1 and len(tasks) > 1:
        spec = replace(spec, threads=threads_per_worker(workers))
    yield from pool.run_local(_frame, tasks, workers, shared=(spec, encoding), hint=_RESUME)


@contextmanager
def dask_runner(address: str, workers: int) -> Iterator[Runner]:
    """A runner of frames as tasks on a Dask cluster (:func:`facerig.workers.dask_client`:
    ``local`` or ``tcp://HOST:PORT``), connected on entry."""
    with pool.dask_client(address, workers, verb="bake") as client:
        threads = threads_per_worker(workers) if address == "local" else None
        yield partial(_run_on_client, client, threads)


def _run_on_client(client, threads: int | None, spec: StackSpec, encoding: FrameFormat,
                   tasks: Sequence[FrameTask]) -> Iterator[FrameResult]:
    if threads is not None:
        spec = replace(spec, threads=threads)
    bake_id = uuid.uuid4().hex[:8]
    names = [f"facerig-bake-{bake_id}-frame-{t.frame}" + ("" if t.tile is None else f"-{t.tile}")
             for t in tasks]  # a task's key is unique: a frame has a task per UDIM tile
    yield from pool.run_dask(client, _frame, tasks, names, shared=(spec, encoding), hint=_RESUME)
