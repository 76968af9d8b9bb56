"""facerig.workers through real spawned processes: each task sees the shared object sent
once, results come back whole whatever the order, and a worker that dies ends the job with
the caller's hint."""

from __future__ import annotations

import os

import pytest

from facerig.errors import FacerigError
from facerig.workers import run_local, threads_per_worker


def scaled(shared: dict, task: int) -> tuple[int, int]:
    return task, shared["factor"] * task


def dies(shared: object, task: int) -> int:
    if task == 2:
        os._exit(3)  # as a worker killed or out of memory would
    return task


def test_spawned_workers_give_what_this_process_gives() -> None:
    tasks = list(range(9))
    here = sorted(run_local(scaled, tasks, 1, shared={"factor": 3}))
    spread = sorted(run_local(scaled, tasks, 2, shared={"factor": 3}))
    assert here == spread == [(t, 3 * t) for t in tasks]


def test_a_dead_worker_ends_the_job_with_the_hint() -> None:
    with pytest.raises(FacerigError, match="a worker process died .*; rerun it"):
        list(run_local(dies, list(range(6)), 2, hint="rerun it"))


def test_workers_share_the_cores() -> None:
    assert threads_per_worker(1) >= threads_per_worker(2) >= 1
    assert threads_per_worker(10_000) == 1
