"""``bake --dask`` at an address where no scheduler answers: it fails within seconds,
names the address, and writes nothing (the manifest of a complete earlier bake keeps every
frame's record, so ``--resume`` still trusts them); an address that is not one is the
user's input (exit 2)."""

from __future__ import annotations

import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from facerig.batch import read_manifest
from facerig.batch.runners import CONNECT_TIMEOUT
from support.bake import write_rig

# the connect timeout, plus an interpreter's start and a small bake's checks on a busy CI
BOUND_S = 15


@pytest.fixture
def dead_address() -> Iterator[str]:
    """A local TCP address that refuses connections for the test's duration: a port bound
    and never listened on, so no other process can take it."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        yield f"tcp://127.0.0.1:{sock.getsockname()[1]}"


@pytest.fixture
def baked(tmp_path: Path) -> tuple[list[str], Path]:
    """The bake's arguments and its output folder, after a complete bake."""
    rig, keys = write_rig(tmp_path, size=8)
    out = tmp_path / "out"
    out.mkdir()
    argv = [sys.executable, "-m", "facerig", "bake", str(rig), str(keys), "-o",
            str(out / "f.####.png"), "--frames", "1-4", "-q"]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return argv, out


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_no_scheduler_fails_fast_naming_it_and_keeps_the_manifest(baked, dead_address) -> None:
    argv, out = baked
    before = _files(out)
    start = time.monotonic()
    run = subprocess.run([*argv, "--dask", dead_address], capture_output=True, text=True,
                         timeout=300)
    seconds = time.monotonic() - start
    assert run.returncode == 1, run.stderr
    assert run.stderr.startswith(f"facerig ERROR: bake: --dask {dead_address}: no Dask "
                                 f"scheduler answered there within {CONNECT_TIMEOUT} s")
    assert run.stderr.rstrip().endswith("nothing was written")
    assert seconds < BOUND_S
    assert _files(out) == before  # the manifest too: every frame's record kept
    assert all(r.files for r in read_manifest(out / "f.manifest.json").frames.values())
    loud = [arg for arg in argv if arg != "-q"]
    resumed = subprocess.run([*loud, "--resume"], capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert resumed.stdout.startswith("baked 0 of 4 frame(s)")  # the resume trusts them all


@pytest.mark.parametrize("address", ["127.0.0.1", "nosuchscheme://127.0.0.1:8786"])
def test_an_address_that_is_not_one_is_the_users_input(baked, address: str) -> None:
    argv, out = baked
    before = _files(out)
    run = subprocess.run([*argv, "--dask", address], capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 2, run.stderr
    assert run.stderr.startswith(f"facerig ERROR: bake: --dask {address}: not a scheduler "
                                 f"address (")
    assert "expected local or tcp://HOST:PORT" in run.stderr
    assert _files(out) == before
