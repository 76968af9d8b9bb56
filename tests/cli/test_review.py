"""``facerig turntable`` end to end, through real processes: the same PNG bytes on one
worker, two spawned workers and a Dask LocalCluster; the bundled head moves with the take
unless ``--static``, and a head that cannot move says why, once."""

from __future__ import annotations

import hashlib
import subprocess
import sys
from pathlib import Path

import pytest

from facerig.io.bundled import BUNDLED_HEAD, BUNDLED_RIG, BUNDLED_TAKE

SMALL = ["--count", "5", "--size", "96", "--swing", "30"]


def _turntable(folder: Path, *options: str) -> subprocess.CompletedProcess:
    argv = [sys.executable, "-m", "facerig", "turntable", *options, "--rig", str(BUNDLED_RIG),
            "--curves", str(BUNDLED_TAKE), *SMALL, "-o", str(folder / "t.####.png")]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done


def _hashes(folder: Path) -> list[str]:
    frames = sorted(folder.glob("t.[0-9]*.png"))
    return [hashlib.sha256(path.read_bytes()).hexdigest() for path in frames]


@pytest.fixture(scope="module")
def one_worker(tmp_path_factory: pytest.TempPathFactory) -> list[str]:
    folder = tmp_path_factory.mktemp("one")
    _turntable(folder, "--quiet")
    return _hashes(folder)


def test_two_workers_write_the_same_bytes_as_one(one_worker, tmp_path: Path) -> None:
    _turntable(tmp_path, "--workers", "2", "--quiet")
    assert len(one_worker) == 5 and _hashes(tmp_path) == one_worker


def test_dask_tasks_write_the_same_bytes_as_one_worker(one_worker, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    _turntable(tmp_path, "--dask", "local", "--workers", "2", "--quiet")
    assert _hashes(tmp_path) == one_worker


def test_the_bundled_head_moves_unless_static(one_worker, tmp_path: Path) -> None:
    done = _turntable(tmp_path, "--static")
    still = _hashes(tmp_path)
    assert "note:" not in done.stderr and "turntable" in done.stderr  # the progress bar
    assert len(set(still) & set(one_worker)) <= 1  # the first frame may be near neutral


def test_a_head_without_shapes_renders_still_and_says_so_once(tmp_path: Path) -> None:
    done = _turntable(tmp_path, str(BUNDLED_HEAD))
    assert done.stderr.count("note:") == 1
    assert f"note: {BUNDLED_HEAD} has no shapes: the head renders still" in done.stderr
    static = tmp_path / "static"
    _turntable(static, "--static", "--quiet")
    assert _hashes(tmp_path) == _hashes(static)


def test_a_face_material_the_head_lacks_is_refused(tmp_path: Path) -> None:
    argv = [sys.executable, "-m", "facerig", "turntable", "--face-materials", "M_Face",
            "--rig", str(BUNDLED_RIG), "--curves", str(BUNDLED_TAKE), *SMALL,
            "-o", str(tmp_path / "t.####.png")]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert done.returncode == 2
    assert "--face-materials M_Face: the head has no such material (it has face)" in done.stderr
    assert not list(tmp_path.iterdir())


def test_a_dask_address_where_nothing_answers_fails_before_writing(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    argv = [sys.executable, "-m", "facerig", "turntable", "--dask", "tcp://127.0.0.1:9",
            "--rig", str(BUNDLED_RIG), "--curves", str(BUNDLED_TAKE), *SMALL,
            "-o", str(tmp_path / "out" / "t.####.png")]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert done.returncode == 1
    assert "--dask tcp://127.0.0.1:9: no Dask scheduler answered there" in done.stderr
    assert not (tmp_path / "out").exists()
