"""Writes on a few threads beside the work that makes them.

Encoding a PNG or EXR is most of writing one, and OpenImageIO lets go of the GIL while it
encodes, so a verb that writes many images (every shape's strain maps) writes them on
threads while the next are computed. Each write runs in the caller's context, so it is
staged and checked against the command's inputs as a write on the calling thread is
(:mod:`facerig.io.files`).
"""

from __future__ import annotations

import contextvars
import os
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from contextlib import contextmanager
from typing import Any

__all__ = ["write_pool"]


@contextmanager
def write_pool(workers: int | None = None, *, queued: int | None = None
               ) -> Iterator[Callable[..., Future]]:
    """A ``submit(function, *args, **kwargs)`` that runs writes on ``workers`` threads
    (default: one per core, at most 4), with at most ``queued`` (default twice the
    threads) in hand at once, running or waiting: ``submit`` waits for room, so the
    caller's arrays do not pile up faster than they are written.
    The block ends when every write has; the first that failed raises there, and the
    writes not yet started are cancelled."""
    workers = workers or min(4, os.cpu_count() or 1)
    slots = threading.BoundedSemaphore(queued or 2 * workers)
    futures: list[Future] = []

    def submit(function: Callable[..., Any], *args: Any, **kwargs: Any) -> Future:
        slots.acquire()
        context = contextvars.copy_context()
        future = pool.submit(context.run, function, *args, **kwargs)
        future.add_done_callback(lambda _: slots.release())
        futures.append(future)
        return future

    with ThreadPoolExecutor(workers, thread_name_prefix="facerig-write") as pool:
        try:
            yield submit
        except BaseException:
            for future in futures:
                future.cancel()
            raise
        for future in futures:
            if future.exception() is not None:
                for later in futures:
                    later.cancel()
                raise future.exception()
