"""Where a bake's frames run: in this process, in local worker processes, or as tasks on
a Dask cluster (a ``LocalCluster`` started for the bake, or a scheduler already running).
Each runner yields frames as they finish, in any order; the bytes do not depend on it.
A Dask runner connects before the bake writes anything.

Dask is optional (``pip install 'facerig[farm]'``) and imported only here, when asked for.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import uuid
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack, contextmanager
from dataclasses import replace
from functools import partial
from typing import TYPE_CHECKING

from facerig.batch.outputs import FrameFormat
from facerig.batch.worker import FrameResult, FrameTask, StackSpec, run_frame
from facerig.errors import FacerigError, InputError, require

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["CONNECT_TIMEOUT", "Runner", "cores", "run_local", "dask_runner"]

#: Seconds a bake waits for a Dask scheduler to answer: one on a farm's network answers
#: in well under one; a wrong or dead address fails the bake soon after.
CONNECT_TIMEOUT = 5

#: Runs a bake's frame tasks (a stack's spec, the encoding, the tasks), yielding each
#: frame as it finishes.
Runner = Callable[[StackSpec, FrameFormat, Sequence[FrameTask]], Iterator[FrameResult]]

def cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _threads(workers: int) -> int:
    return max(1, cores() // workers)


def run_local(spec: StackSpec, encoding: FrameFormat, tasks: Sequence[FrameTask],
              workers: int) -> Iterator[FrameResult]:
    """Frames in this process (one worker) or in ``workers`` spawned processes, each
    building its stack once. A worker that dies ends the bake (``--resume`` goes on)."""
    if workers <= 1 or len(tasks) <= 1:
        for task in tasks:
            yield run_frame(spec, encoding, task)
        return
    spec = replace(spec, threads=_threads(workers))
    context = multiprocessing.get_context("spawn")  # OpenImageIO and numba threads: no fork
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        pending = {pool.submit(run_frame, spec, encoding, task) for task in tasks}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    yield future.result()
        except BrokenProcessPool:
            raise FacerigError("a worker process died (killed, or out of memory); the frames "
                               "written are whole: rerun with --resume") from None
        finally:
            for future in pending:
                future.cancel()


@contextmanager
def dask_runner(address: str, workers: int) -> Iterator[Runner]:
    """A runner of frames as tasks on a Dask cluster, connected on entry, so that a bake
    whose cluster does not answer fails (within :data:`CONNECT_TIMEOUT` seconds) before it
    writes anything. ``address`` ``local`` starts a ``LocalCluster`` of ``workers``
    processes (one thread each) for the bake; ``tcp://HOST:PORT`` uses a running scheduler
    whose workers see the same files. The scheduler runs again a task whose worker died
    (``distributed.scheduler.allowed-failures`` times)."""
    require("distributed", "bake --dask")
    from distributed import Client, LocalCluster

    threads = None
    with ExitStack() as stack:
        if address == "local":
            threads = _threads(workers)
            cluster = stack.enter_context(LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True,
                dashboard_address=None, silence_logs=logging.ERROR))
            client = stack.enter_context(Client(cluster))
        else:
            try:
                client = stack.enter_context(Client(address, timeout=f"{CONNECT_TIMEOUT}s"))
            except ValueError as exc:  # no port, an unknown scheme: the address is wrong
                raise InputError(f"--dask {address}: not a scheduler address ({exc}); "
                                 f"expected local or tcp://HOST:PORT") from None
            except (OSError, TimeoutError) as exc:
                raise FacerigError(f"--dask {address}: no Dask scheduler answered there "
                                   f"within {CONNECT_TIMEOUT} s ({exc}); nothing was "
                                   f"written") from None
        yield partial(_run_on_client, client, threads)


def _run_on_client(client: Client, threads: int | None, spec: StackSpec, encoding: FrameFormat,
                   tasks: Sequence[FrameTask]) -> Iterator[FrameResult]:
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    if threads is not None:
        spec = replace(spec, threads=threads)
    bake_id = uuid.uuid4().hex[:8]
    futures = client.map(partial(run_frame, spec, encoding), tasks, pure=False,
                         key=[f"facerig-bake-{bake_id}-frame-{t.frame}" for t in tasks])
    try:
        for future in as_completed(futures):
            yield future.result()
    except KilledWorker as exc:
        raise FacerigError(f"Dask gave up on a frame whose workers kept dying ({exc}); "
                           f"the frames written are whole: rerun with --resume") from None
    finally:
        client.cancel(futures)
