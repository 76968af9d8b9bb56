"""Atomic writes, staged sets of outputs, stale temporaries and bounded reads, on real
file systems (a small tmpfs for the full disk, where the suite runs as root); whose
fault a failed write is; the inputs a command keeps, which no output may write over
(every verb: cli/test_write_over_input.py)."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from facerig.errors import FacerigError, InputError
from facerig.io.files import (
    InputFiles,
    atomic_target,
    check_readable,
    ensure_folder,
    inputs_kept,
    read_bytes,
    sha256_file,
    staged,
    write_text,
)


def _listing(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def test_staged_writes_land_together(tmp_path):
    write_text(tmp_path / "a.txt", "old a")
    with staged():
        write_text(tmp_path / "a.txt", "new a")
        ensure_folder(tmp_path / "sub" / "deeper")
        write_text(tmp_path / "sub" / "deeper" / "b.txt", "new b")
        # nothing has landed yet
        assert (tmp_path / "a.txt").read_text() == "old a"
        assert not (tmp_path / "sub" / "deeper" / "b.txt").exists()
    assert (tmp_path / "a.txt").read_text() == "new a"
    assert (tmp_path / "sub" / "deeper" / "b.txt").read_text() == "new b"
    assert _listing(tmp_path) == ["a.txt", "sub", "sub/deeper", "sub/deeper/b.txt"]


@pytest.mark.parametrize("failure", [InputError("bad input"), KeyboardInterrupt()])
def test_a_failed_or_interrupted_set_keeps_every_old_output(tmp_path, failure):
    write_text(tmp_path / "a.txt", "old a")
    write_text(tmp_path / "b.txt", "old b")
    with pytest.raises(type(failure)):
        with staged():
            write_text(tmp_path / "a.txt", "new a")
            ensure_folder(tmp_path / "made" / "here")
            write_text(tmp_path / "made" / "here" / "c.txt", "new c")
            raise failure
    assert (tmp_path / "a.txt").read_text() == "old a"
    assert (tmp_path / "b.txt").read_text() == "old b"
    assert _listing(tmp_path) == ["a.txt", "b.txt"]  # no temporaries, no new folders


def test_a_file_written_twice_in_a_set_lands_once(tmp_path):
    with staged():
        write_text(tmp_path / "a.txt", "first")
        write_text(tmp_path / "a.txt", "second")
    assert _listing(tmp_path) == ["a.txt"] and (tmp_path / "a.txt").read_text() == "second"


def test_a_long_legal_name_is_written(tmp_path):
    name = "n" * 246 + ".txt"  # 250 bytes: the longest most file systems allow is 255
    write_text(tmp_path / name, "ok")
    assert (tmp_path / name).read_text() == "ok"


def test_temporaries_a_killed_process_left_are_removed(tmp_path):
    from facerig.io import files

    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                              capture_output=True, text=True, check=True).stdout.strip()
        stale = tmp_path / f"{files._TEMP}{files._HOST}.{dead}.abcdefgh.png"
        live = tmp_path / f"{files._TEMP}{files._HOST}.{sleeper.pid}.abcdefgh.png"
        other_host = tmp_path / f"{files._TEMP}zzzz.{dead}.abcdefgh.png"
        for path in (stale, live, other_host):
            path.write_bytes(b"half a file")
        write_text(tmp_path / "out.txt", "x")
        assert not stale.exists()
        assert live.exists() and other_host.exists()  # a live writer's, another host's
    finally:
        sleeper.kill()
        sleeper.wait()


def test_reads_are_bounded(tmp_path):
    with pytest.raises(InputError, match=r"/dev/zero: larger than the 1 MiB limit for rig file"):
        read_bytes("/dev/zero", "rig file", limit=2**20)
    (tmp_path / "small.yaml").write_bytes(b"a: 1\n")
    assert read_bytes(tmp_path / "small.yaml", limit=5) == b"a: 1\n"
    with pytest.raises(InputError, match="limit"):
        read_bytes(tmp_path / "small.yaml", limit=4)


@pytest.fixture
def tiny_disk(tmp_path):
    """A 1 MiB tmpfs, mounted for the test (root only)."""
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root")
    mount = tmp_path / "disk"
    mount.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mount)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip()}")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], check=False)


def test_a_full_disk_keeps_the_old_file_and_fails_as_the_machines_fault(tiny_disk):
    good = tiny_disk / "weights.csv"
    write_text(good, "frame,seconds\n1,0.04\n")
    before = good.read_bytes()
    with pytest.raises(FacerigError, match="weights.csv: cannot write .*No space left") as info:
        write_text(good, "x" * (2 * 2**20))
    assert info.value.exit_code == 1
    assert good.read_bytes() == before
    assert _listing(tiny_disk) == ["weights.csv"]


def test_a_full_disk_never_leaves_a_truncated_image(tiny_disk):
    from facerig.io.images import read_image, write_image

    good = tiny_disk / "joy.png"
    write_image(good, np.full((8, 8, 3), 0.5), bits=8)
    before = good.read_bytes()
    noise = np.random.default_rng(1).random((600, 600, 3))  # ~2 MB as 16-bit PNG
    with pytest.raises(FacerigError) as info:
        write_image(good, noise, bits=16)
    assert info.value.exit_code == 1
    assert good.read_bytes() == before
    assert read_image(good).shape == (8, 8, 3)
    assert _listing(tiny_disk) == ["joy.png"]


@pytest.mark.parametrize("name, codec", [("r.png", None), ("r.exr", "none")])
def test_a_full_disk_mid_stream_keeps_the_old_file(tiny_disk, tmp_path, random_normals, name,
                                                   codec):
    from facerig.engine.streamed import fold_files
    from facerig.io.mapfiles import read_normals, write_normals

    maps = [write_normals(tmp_path / f"{i}.exr", random_normals(600, 600), bits="32")
            for i in range(2)]  # the fold's output, ~2 MB, cannot fit
    good = write_normals(tiny_disk / name, random_normals(8, 8))
    before = good.read_bytes()
    with pytest.raises(FacerigError) as info:
        fold_files(maps[0], [maps[1]], good, compression=codec)
    assert info.value.exit_code == 1 and str(good) in str(info.value)
    assert good.read_bytes() == before
    assert read_normals(good).shape == (8, 8, 3)
    assert _listing(tiny_disk) == [name]


def test_the_atomic_target_is_refused_plainly(tmp_path):
    with pytest.raises(InputError, match="folder .* does not exist"):
        with atomic_target(tmp_path / "no" / "x.txt"):
            pass
    (tmp_path / "d").mkdir()
    with pytest.raises(InputError, match="it is a folder"):
        with atomic_target(tmp_path / "d"):
            pass


def test_sha256_file_reads_in_blocks_and_names_a_file_it_cannot_read(tmp_path):
    data = os.urandom((1 << 20) * 2 + 17)  # two whole blocks and a part
    (tmp_path / "a.bin").write_bytes(data)
    assert sha256_file(tmp_path / "a.bin") == hashlib.sha256(data).hexdigest()
    with pytest.raises(InputError, match=r"missing\.bin: cannot be read to hash it \(No such"):
        sha256_file(tmp_path / "missing.bin")


def test_a_file_the_command_wrote_and_reads_back_is_not_an_input(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "b.txt").write_text("b")
    with inputs_kept() as inputs:
        write_text(tmp_path / "a.txt", "one")
        inputs.add(tmp_path / "a.txt")
        write_text(tmp_path / "a.txt", "two")  # its own output again
        inputs.add(tmp_path / "b.txt", "the b file")
    assert (tmp_path / "a.txt").read_text() == "two"
    with pytest.raises(InputError, match=r"/sub/\.\./b\.txt: would write over .*b\.txt "
                                         r"\(the b file\)"):
        inputs.refuse(tmp_path / "sub" / ".." / "b.txt")


def test_inputs_are_kept_only_inside_the_block(tmp_path: Path) -> None:
    (tmp_path / "a.txt").write_text("a")
    with inputs_kept() as outer, inputs_kept() as inner:  # a block inside joins the outer
        assert inner is outer
        check_readable(tmp_path / "a.txt", "text")
        with pytest.raises(InputError, match=r"a\.txt \(the text\), which this command"):
            write_text(tmp_path / "a.txt", "b")
    write_text(tmp_path / "a.txt", "b")  # outside a command, nothing is kept
    assert (tmp_path / "a.txt").read_text() == "b"
    assert isinstance(outer, InputFiles)


def test_write_failures_exit_by_whose_fault_it_is(tmp_path):
    """A path that cannot be written is bad input (2); a machine failure is 1
    (docs/conventions.md, "Exit codes")."""
    import errno

    from facerig.errors import FacerigError
    from facerig.io.files import write_error

    denied = write_error(tmp_path / "x.png", "Permission denied", errno.EACCES)
    full = write_error(tmp_path / "x.png", "No space left on device", errno.ENOSPC)
    unknown = write_error(tmp_path / "x.png", "writer failed")
    assert isinstance(denied, InputError) and denied.exit_code == 2
    assert type(full) is FacerigError and full.exit_code == 1
    assert type(unknown) is FacerigError and unknown.exit_code == 1
    assert str(full) == f"{tmp_path / 'x.png'}: cannot write (No space left on device)"
