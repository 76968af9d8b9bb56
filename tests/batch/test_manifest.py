"""The bake manifest (facerig.batch.manifest) on its own: its JSON read back as written,
frames keyed by number or (number, tile); anything not a manifest of this format read as
none; files whole by size and time or by bytes; a previous frame trusted only on the same
source, weights, paths and whole files; changed inputs refused, each named."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pytest

from facerig.batch.manifest import (MANIFEST_KIND, SOURCE_KEYS, FileRecord, FrameRecord,
                                    Manifest, check_unchanged, frame_key, read_manifest,
                                    record_file, write_manifest)
from facerig.errors import InputError

SOURCE = {"version": "1.0", "rig_sha256": "ab" * 32, "inputs": {"base.png": "cd" * 32},
          "settings": {"bits": "16"}}


def _written(tmp_path: Path, name: str, data: bytes) -> FileRecord:
    path = tmp_path / name
    path.write_bytes(data)
    return record_file(path).beside(tmp_path)


def _manifest(tmp_path: Path, *, tiles: bool = False) -> Manifest:
    frames = {}
    for frame in (3, 4):
        tile = 1002 if tiles else None
        files = {"normal": _written(tmp_path, f"n.{frame}.png", b"frame %d" % frame)}
        record = FrameRecord(frame, {"raise": 0.25 * frame, "squint": 0.0}, files, tile)
        frames[record.key] = record
    return Manifest(tmp_path / "out.manifest.json", dict(SOURCE), {"command": "facerig bake"},
                    frames)


def test_frame_keys():
    assert frame_key(61, None) == 61 and frame_key(61, 1002) == (61, 1002)
    assert FrameRecord(5, {}, tile=1003).key == (5, 1003)


@pytest.mark.parametrize("tiles", [False, True])
def test_the_json_reads_back_as_written(tmp_path, tiles):
    manifest = _manifest(tmp_path, tiles=tiles)
    write_manifest(manifest)
    document = json.loads(manifest.path.read_text())
    assert document["kind"] == MANIFEST_KIND and document["tool"] == "facerig"
    assert document["command"] == "facerig bake"  # info is written, for the record
    assert ("tile" in document["frames"][0]) == tiles
    back = read_manifest(manifest.path)
    assert back.source == SOURCE and back.frames == manifest.frames
    assert list(back.frames) == ([(3, 1002), (4, 1002)] if tiles else [3, 4])
    assert back.info == {}  # not what a resume compares


@pytest.mark.parametrize("edit", [
    lambda d: "not json {",
    lambda d: json.dumps([d]),
    lambda d: json.dumps({**d, "kind": "something else"}),
    lambda d: json.dumps({**d, "format": 2}),
    *[lambda d, k=k: json.dumps({key: v for key, v in d.items() if key != k})
      for k in SOURCE_KEYS],
    lambda d: json.dumps({**d, "frames": [{"weights": {}, "files": {}}]}),
    lambda d: json.dumps({**d, "frames": [{"frame": "x", "weights": {}, "files": {}}]}),
    lambda d: json.dumps({**d, "frames": [{"frame": 1, "weights": {}, "files": {"n": {}}}]}),
    lambda d: json.dumps({**d, "frames": None}),
])
def test_anything_else_reads_as_no_manifest(tmp_path, edit):
    manifest = _manifest(tmp_path)
    document = json.loads(manifest.to_json())
    manifest.path.write_text(edit(document))
    assert read_manifest(manifest.path) is None


def test_a_missing_or_undecodable_file_is_no_manifest(tmp_path):
    assert read_manifest(tmp_path / "none.json") is None
    (tmp_path / "bad.json").write_bytes(b"\xff\xfe\x00")
    assert read_manifest(tmp_path / "bad.json") is None


def test_a_record_holds_size_time_and_sha256(tmp_path):
    path = tmp_path / "sub" / "f.bin"
    path.parent.mkdir()
    path.write_bytes(b"x" * 1000)
    record = record_file(path)
    assert record.path == str(path) and record.size == 1000
    assert record.mtime_ns == path.stat().st_mtime_ns
    assert record.sha256 == hashlib.sha256(b"x" * 1000).hexdigest()
    assert record.beside(tmp_path).path == os.path.join("sub", "f.bin")


def test_whole_by_size_and_time_or_else_by_bytes(tmp_path):
    record = _written(tmp_path, "f.bin", b"abcd")
    path = tmp_path / "f.bin"
    assert record.whole(tmp_path)
    os.utime(path, ns=(record.mtime_ns + 10**9, record.mtime_ns + 10**9))  # a copy: same bytes
    assert record.whole(tmp_path)
    path.write_bytes(b"abce")  # same size, new bytes, new time
    os.utime(path, ns=(record.mtime_ns + 2 * 10**9,) * 2)
    assert not record.whole(tmp_path)
    path.write_bytes(b"abcde")
    assert not record.whole(tmp_path)
    path.unlink()
    assert not record.whole(tmp_path)


def test_a_previous_frame_is_trusted_only_when_everything_matches(tmp_path):
    previous = _manifest(tmp_path)
    fresh = Manifest(previous.path, dict(SOURCE), {}, {})
    outputs = {"normal": tmp_path / "n.3.png"}
    frame = FrameRecord(3, {"raise": 0.75, "squint": 0.0})
    trusted = fresh.trusted(previous, frame, outputs)
    assert trusted == previous.frames[3]
    assert fresh.trusted(None, frame, outputs) is None
    other = Manifest(previous.path, {**SOURCE, "settings": {"bits": "8"}}, {}, {})
    assert other.trusted(previous, frame, outputs) is None
    assert fresh.trusted(previous, FrameRecord(3, {"raise": 0.5, "squint": 0.0}), outputs) is None
    assert fresh.trusted(previous, FrameRecord(9, frame.weights), outputs) is None
    assert fresh.trusted(previous, frame, {"normal": tmp_path / "elsewhere.png"}) is None
    assert fresh.trusted(previous, frame, {**outputs, "albedo": tmp_path / "a.png"}) is None
    (tmp_path / "n.3.png").write_bytes(b"truncated")
    assert fresh.trusted(previous, frame, outputs) is None


def test_a_trusted_frame_keeps_only_the_channels_asked_for(tmp_path):
    previous = _manifest(tmp_path)
    record = previous.frames[4]
    files = {**record.files, "albedo": _written(tmp_path, "a.4.png", b"albedo")}
    previous.frames[4] = FrameRecord(4, record.weights, files)
    fresh = Manifest(previous.path, dict(SOURCE), {}, {})
    got = fresh.trusted(previous, FrameRecord(4, record.weights),
                        {"albedo": tmp_path / "a.4.png"})
    assert list(got.files) == ["albedo"]


def test_changed_inputs_are_refused_each_named(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    a.write_bytes(b"a")
    b.write_bytes(b"b")
    hashes = {str(a): hashlib.sha256(b"a").hexdigest(), str(b): hashlib.sha256(b"b").hexdigest()}
    check_unchanged(hashes)
    a.write_bytes(b"A")
    with pytest.raises(InputError, match="no frame was made from it: bake again once it is") \
            as one:
        check_unchanged(hashes)
    assert str(a) in str(one.value) and str(b) not in str(one.value)
    assert hashlib.sha256(b"a").hexdigest()[:12] in str(one.value)
    b.write_bytes(b"B")
    with pytest.raises(InputError, match="from them: bake again once they are") as both:
        check_unchanged(hashes)
    assert str(a) in str(both.value) and str(b) in str(both.value)
