"""``facerig bake`` across processes: a Dask LocalCluster gives the bytes of a bake in one
process; a bake on worker processes killed with SIGKILL and resumed, and a bake whose
Dask worker is killed mid-way, leave exactly the files of a bake never interrupted."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from facerig.batch import bake, read_manifest
from support.bake import folder_bytes, write_rig

FRAMES = "1-40"
COUNT = 40
# long enough a bake that a kill lands mid-way: 40 frames of 96x96, two channels
SIZE = 96


@pytest.fixture(scope="module")
def scene(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, dict[str, bytes]]:
    """The rig, its keys, and the files of a bake in one process (the reference)."""
    folder = tmp_path_factory.mktemp("scene")
    rig, keys = write_rig(folder, size=SIZE)
    out = folder / "reference"
    out.mkdir()
    bake(rig, keys, out / "f_{channel}.####.exr", frames=FRAMES, channels=("normal", "albedo"),
         workers=1, progress=False)
    return rig, keys, folder_bytes(out)


def _command(rig: Path, keys: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "facerig", "bake", str(rig), str(keys), "-o",
            str(out / "f_{channel}.####.exr"), "--frames", FRAMES, "--channels",
            "normal,albedo", "-q", *extra]


def _frames_on_disk(out: Path) -> int:
    return sum(1 for p in out.glob("f_normal.*.exr"))


def _group_alive(group: int) -> bool:
    try:
        os.killpg(group, 0)
    except ProcessLookupError:
        return False
    return True


def _wait_for(condition, timeout: float = 120.0) -> None:
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise AssertionError("timed out")
        time.sleep(0.005)


def test_dask_local_cluster_gives_the_same_bytes(scene, tmp_path: Path) -> None:
    rig, keys, reference = scene
    summary = bake(rig, keys, tmp_path / "f_{channel}.####.exr", frames=FRAMES,
                   channels=("normal", "albedo"), progress=False, workers=2, dask="local")
    assert summary.baked == COUNT and summary.workers == 2  # both workers took frames
    assert folder_bytes(tmp_path) == reference


@pytest.mark.parametrize("dask", [None, "local"])
def test_udim_tiles_across_processes_give_the_same_bytes(tmp_path: Path,
                                                         dask: str | None) -> None:
    """Every tile frame is a task of its own (a Dask key per frame and tile): two worker
    processes, or a Dask cluster's, write each tile's frames as one process does."""
    from support.udim import write_udim_rig

    rig, keys = write_udim_rig(tmp_path)
    sequences = {}
    for name, options in (("one", {"workers": 1}), ("two", {"workers": 2, "dask": dask})):
        out = tmp_path / name
        out.mkdir()
        summary = bake(rig, keys, out / "f_{channel}.<UDIM>.####.exr", frames="1-6",
                       channels=("normal", "albedo"), progress=False, **options)
        assert summary.baked == 12
        sequences[name] = folder_bytes(out)
    assert len(sequences["one"]) == 24 and sequences["two"] == sequences["one"]


@pytest.mark.parametrize("kill_after", [0, 12])
def test_sigkill_then_resume_gives_the_same_bytes(scene, tmp_path: Path, kill_after: int) -> None:
    """Kill the bake and its two worker processes (the process group, as a farm kills a
    task) once ``kill_after`` frames are on disk, then resume: the files are the
    reference's, those the workers wrote and those the resume wrote alike."""
    rig, keys, reference = scene
    out = tmp_path / "out"
    out.mkdir()
    process = subprocess.Popen(_command(rig, keys, out, "--workers", "2"),
                               start_new_session=True, stderr=subprocess.PIPE)
    try:
        _wait_for(lambda: (out / "f.manifest.json").exists()
                  and _frames_on_disk(out) >= kill_after or process.poll() is not None)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    _wait_for(lambda: not _group_alive(process.pid))  # the workers too are gone
    assert process.returncode == -signal.SIGKILL, process.stderr.read().decode()
    on_disk = _frames_on_disk(out)
    assert on_disk < COUNT  # killed mid-way
    done = subprocess.run(_command(rig, keys, out, "--resume", "--workers", "1"),
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert folder_bytes(out) == reference  # no stray temporary file either
    frames = read_manifest(out / "f.manifest.json").frames
    assert sorted(frames) == list(range(1, COUNT + 1)) and all(len(r.files) == 2 for r in frames.values())


def test_a_map_that_does_not_decode_is_named_by_the_workers(scene, tmp_path: Path) -> None:
    """The parent checks that files exist; a worker finds one that does not decode, and its
    error (placed in the rig) reaches the user before any frame is written."""
    import shutil

    from facerig.errors import InputError

    rig, keys, _ = scene
    folder = tmp_path / "rig"
    shutil.copytree(rig.parent, folder, ignore=shutil.ignore_patterns("reference"))
    (folder / "squint.png").write_bytes(b"not a png")
    out = tmp_path / "out"
    out.mkdir()
    with pytest.raises(InputError, match=r"rig.yaml:9:20: .*squint.png: exists but cannot be "
                                         r"read as an image"):
        bake(folder / "rig.yaml", keys, out / "f.####.exr", frames=FRAMES, workers=2,
             progress=False)
    assert [p.name for p in out.iterdir()] == ["f.manifest.json"]
    assert all(not r.files for r in read_manifest(out / "f.manifest.json").frames.values())


def test_dask_worker_killed_mid_bake(scene, tmp_path: Path) -> None:
    from distributed import Client, LocalCluster

    rig, keys, reference = scene
    out = tmp_path / "out"
    out.mkdir()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        pids = client.run(os.getpid)  # worker address -> process id
        outcome: dict = {}

        def run() -> None:
            try:
                outcome["summary"] = bake(rig, keys, out / "f_{channel}.####.exr", frames=FRAMES,
                                          channels=("normal", "albedo"), progress=False,
                                          dask=cluster.scheduler_address)
            except BaseException as exc:  # handed to the test's thread
                outcome["error"] = exc

        thread = threading.Thread(target=run)
        thread.start()
        _wait_for(lambda: _frames_on_disk(out) >= 1 or not thread.is_alive())
        busy = [address for address, keys in client.processing().items() if keys]
        victim = pids[busy[0] if busy else next(iter(pids))]  # one with frames in hand
        os.kill(victim, signal.SIGKILL)
        killed_at = _frames_on_disk(out)
        thread.join(timeout=180)
        assert "error" not in outcome, outcome.get("error")
        assert killed_at < COUNT  # the kill came before the end
        client.wait_for_workers(2, timeout=60)  # the nanny starts the worker again
        assert victim not in set(client.run(os.getpid).values())
    assert outcome["summary"].baked == COUNT
    assert folder_bytes(out) == reference
