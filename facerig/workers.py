"""Work spread over processes, for every stage that runs frames in parallel (``bake``,
turntables): in this process, in local spawned worker processes, or as tasks on a Dask
cluster (a ``LocalCluster`` started for the job, or a scheduler already running). Each way
yields results as they finish, in any order; what the results hold must not depend on it.

A job's tasks share one object (``shared``: a stack's recipe, a head and its maps) that
travels to each worker once, not with every task: as the local pool's initialiser
argument, or scattered to every Dask worker.

May import, of facerig: ``errors`` only. Dask is optional (``pip install 'facerig[farm]'``)
and imported only when asked for.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack, contextmanager
from typing import TYPE_CHECKING, Any, TypeVar

from facerig.errors import FacerigError, InputError, require

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["CONNECT_TIMEOUT", "cores", "threads_per_worker", "run_local", "dask_client",
           "run_dask"]

#: Seconds a job waits for a Dask scheduler to answer: one on a farm's network answers
#: in well under one; a wrong or dead address fails the job soon after.
CONNECT_TIMEOUT = 5

Task = TypeVar("Task")
Result = TypeVar("Result")

# the object every task of this worker process's job shares (set by the pool's initialiser)
_shared: Any = None


def cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def threads_per_worker(workers: int) -> int:
    """The threads each of ``workers`` processes may start so that together they fill the
    cores and no more (N workers on N cores must not each start N threads)."""
    return max(1, cores() // max(1, workers))


def _install(shared: Any) -> None:
    global _shared
    _shared = shared


def _with_shared(function: Callable[[Any, Task], Result], task: Task) -> Result:
    return function(_shared, task)


def run_local(function: Callable[[Any, Task], Result], tasks: Sequence[Task], workers: int,
              *, shared: Any = None, hint: str = "") -> Iterator[Result]:
    """``function(shared, task)`` for each of ``tasks``: in this process (one worker, or one
    task), or in ``workers`` spawned processes that each receive ``shared`` once. A worker
    that dies ends the job with :class:`FacerigError` (``hint`` appended)."""
    if workers <= 1 or len(tasks) <= 1:
        for task in tasks:
            yield function(shared, task)
        return
    context = multiprocessing.get_context("spawn")  # OpenImageIO, numba and GL: no fork
    with ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_install,
                             initargs=(shared,)) as pool:
        pending = {pool.submit(_with_shared, function, task) for task in tasks}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    yield future.result()
        except BrokenProcessPool:
            raise FacerigError("a worker process died (killed, or out of memory)"
                               + (f"; {hint}" if hint else "")) from None
        finally:
            for future in pending:
                future.cancel()


@contextmanager
def dask_client(address: str, workers: int, *, verb: str) -> Iterator[Client]:
    """A Dask client, connected on entry, so that a job whose cluster does not answer fails
    (within :data:`CONNECT_TIMEOUT` seconds) before it writes anything. ``address``
    ``local`` starts a ``LocalCluster`` of ``workers`` processes (one thread each) for the
    job; ``tcp://HOST:PORT`` uses a running scheduler whose workers see the same files. The
    scheduler runs again a task whose worker died (``distributed.scheduler.allowed-failures``
    times). ``verb`` names the command in the messages."""
    require("distributed", f"{verb} --dask")
    from distributed import Client, LocalCluster

    with ExitStack() as stack:
        if address == "local":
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
        yield client


def run_dask(client: Client, function: Callable[[Any, Task], Result], tasks: Sequence[Task],
             keys: Sequence[str], *, shared: Any = None, hint: str = "") -> Iterator[Result]:
    """``function(shared, task)`` for each of ``tasks`` as Dask tasks named ``keys``,
    ``shared`` scattered once to every worker; results as they finish. Tasks not yet run
    are cancelled when the caller stops early."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    everywhere = client.scatter(shared, broadcast=True, hash=False)
    futures = client.map(function, [everywhere] * len(tasks), tasks, pure=False,
                         key=list(keys))
    try:
        for future in as_completed(futures):
            yield future.result()
    except KilledWorker as exc:
        raise FacerigError(f"Dask gave up on a task whose workers kept dying ({exc})"
                           + (f"; {hint}" if hint else "")) from None
    finally:
        client.cancel([*futures, everywhere])
