"""One frame of a bake as a worker runs it (facerig.batch.worker.run_frame), in this
process: each channel written as the engine composites it, recorded with its sha256; the
stack built once and kept for the frames of the same rig, replaced for another; a map
changed since the plan refused before any frame is made, a hash of a file not read
ignored; every error named by its frame (and tile)."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np
import pytest

from facerig.batch import worker
from facerig.batch.outputs import check_encoding
from facerig.batch.worker import FrameTask, StackSpec, run_frame
from facerig.engine import Compositor, LayerStack
from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.io.mapfiles import read_normals
from facerig.maps.colour import linear_to_srgb
from facerig.rig import load_rig

from support.bake import write_rig

CHANNELS = ("normal", "albedo")
WEIGHTS = (("raise", 0.6), ("squint", 0.3))


def _hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture
def spec(tmp_path):
    rig, _ = write_rig(tmp_path)
    read = [rig, *sorted(p for p in tmp_path.glob("*.png"))]
    return StackSpec(str(rig), CHANNELS, False,
                     tuple((str(p.resolve()), _hash(p)) for p in read))


ENCODING = check_encoding(Path("f.exr"), CHANNELS, bits=None, compression=None, convention="gl")


def _task(folder: Path, frame: int, weights=WEIGHTS) -> FrameTask:
    return FrameTask(frame, weights, tuple((c, str(folder / f"{c}.{frame:04d}.exr"))
                                           for c in CHANNELS))


def test_a_frame_is_the_engine_s_composite_written_and_recorded(spec, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    result = run_frame(spec, ENCODING, _task(out, 7))
    expected = Compositor(LayerStack.from_rig(load_rig(spec.rig), channels=CHANNELS),
                          channels=CHANNELS)(dict(WEIGHTS))
    assert result.frame == 7 and result.tile is None and result.seconds > 0
    assert result.worker == f"{os.uname().nodename}:{os.getpid()}"
    assert set(result.files) == set(CHANNELS)
    for channel, record in result.files.items():
        path = out / f"{channel}.0007.exr"
        assert record.path == str(path) and record.sha256 == _hash(path)
        assert record.size == path.stat().st_size
    np.testing.assert_allclose(read_normals(out / "normal.0007.exr"), expected["normal"],
                               atol=1e-3)
    # albedo is written sRGB-encoded; read_image hands back what the file holds
    np.testing.assert_allclose(read_image(out / "albedo.0007.exr")[..., :3],
                               linear_to_srgb(expected["albedo"]), atol=1e-3)


def test_the_stack_is_built_once_per_rig_and_replaced_for_another(spec, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    run_frame(spec, ENCODING, _task(out, 1))
    (kept,) = worker._stacks.values()
    second = run_frame(spec, ENCODING, _task(out, 2, (("raise", 1.0), ("squint", 0.0))))
    assert list(worker._stacks.values()) == [kept]
    assert _hash(out / "normal.0001.exr") != second.files["normal"].sha256  # a new frame
    normal_only = StackSpec(spec.rig, ("normal",), False, spec.hashes)
    run_frame(normal_only, ENCODING, FrameTask(3, WEIGHTS, (("normal", str(out / "n.exr")),)))
    assert len(worker._stacks) == 1 and kept not in worker._stacks.values()


def test_a_map_changed_since_the_plan_is_refused_and_nothing_written(spec, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    mask = tmp_path / "masks.png"
    mask.write_bytes(mask.read_bytes() + b"\0")  # other bytes after planning
    with pytest.raises(InputError, match=r"^frame 4: .*masks\.png: changed since the bake "
                                         r"was planned"):
        run_frame(spec, ENCODING, _task(out, 4))
    assert list(out.iterdir()) == []
    assert worker._stacks == {}  # the stack read was not kept


def test_a_hash_of_a_file_not_read_is_not_checked(spec, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    other_tile = (str(tmp_path / "base.1002.png"), "0" * 64)  # not a file this stack reads
    wider = StackSpec(spec.rig, spec.channels, False, (*spec.hashes, other_tile))
    assert run_frame(wider, ENCODING, _task(out, 1)).frame == 1


def test_errors_are_named_by_their_frame_and_tile(spec, tmp_path):
    with pytest.raises(InputError, match=r"^frame 9: .*does not exist"):
        run_frame(spec, ENCODING, _task(tmp_path / "missing", 9))
    missing = StackSpec(str(tmp_path / "none.yaml"), CHANNELS, False, ())
    task = FrameTask(5, WEIGHTS, (), tile=1003)
    with pytest.raises(InputError, match=r"^frame 5 of tile 1003: "):
        run_frame(missing, ENCODING, task)
