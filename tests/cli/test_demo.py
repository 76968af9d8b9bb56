"""``facerig demo``: every output of the main job, on the bundled rig and take."""

from __future__ import annotations

import csv
import json

import imageio_ffmpeg
import numpy as np
from PIL import Image

from facerig.cli import main
from facerig.io.bundled import BUNDLED_RIG
from facerig.paper.compare import angular_error
from facerig.io.images import read_image
from facerig.io.mapfiles import read_normals
from facerig.rig import load_rig


def test_demo_quick_writes_every_promised_output(tmp_path, capsys):
    assert main(["demo", "-o", str(tmp_path), "--quick"]) == 0
    # the summary: the page first, then a line a file or a sequence
    out = capsys.readouterr().out.splitlines()
    heading = next(i for i, line in enumerate(out) if line.endswith(f" files in {tmp_path}:"))
    files = out[heading + 1:]
    assert files[0] == "  review/index.html"
    assert "  bake/face_normal.0100-0101.exr  2 files" in files
    assert "  review/turntable/turntable.0001-0004.png  4 files" in files
    assert not any(".0100.exr" in line or "turntable.0001.png" in line for line in files)
    assert len(files) == 30
    for name in ("base", "cross", "truth", "undesired"):
        assert read_image(tmp_path / "testmaps" / f"{name}.png").shape == (64, 64, 3)
    record = json.loads((tmp_path / "compare" / "comparison.json").read_text())
    assert record and (tmp_path / "compare" / "comparison.png").is_file()

    rig = load_rig(BUNDLED_RIG)
    with open(tmp_path / "rig" / "weights.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert list(rows[0]) == ["frame", "seconds", *[layer.name for layer in rig.layers]]
    assert len(rows) == 241  # the take's 10 s at 24 fps, both ends included
    peaks = {layer.name: max(float(row[layer.name]) for row in rows) for layer in rig.layers}
    assert peaks["forehead_raise"] > 0.5 and peaks["nasolabial_L"] > 0.5
    assert read_image(tmp_path / "rig" / "weights.png").shape[2] >= 3

    neutral = read_normals(tmp_path / "rig" / "poses" / "neutral.png")
    for pose in rig.poses:
        normals = read_normals(tmp_path / "rig" / "poses" / f"{pose}.png")
        moved = (angular_error(normals, neutral) > 1.0).mean()
        assert (moved > 0.001) == (pose != "neutral"), pose
    sheet = read_image(tmp_path / "rig" / "poses.png")
    assert sheet.shape[2] == 3 and np.ptp(sheet) > 0.5

    # the baked sequence: two frames of normals (unit vectors) and albedo, and its manifest
    for frame in (100, 101):
        normal = read_normals(tmp_path / "bake" / f"face_normal.{frame:04d}.exr")
        albedo = read_image(tmp_path / "bake" / f"face_albedo.{frame:04d}.exr")
        assert normal.shape == albedo.shape == (1024, 1024, 3)
        assert 0.0 <= albedo.min() and albedo.max() <= 1.0
    manifest = json.loads((tmp_path / "bake" / "face.manifest.json").read_text())
    assert [f["frame"] for f in manifest["frames"]] == [100, 101]

    # the review page, its turntable as frames, MP4, GIF and contact sheet
    review = tmp_path / "review"
    page = (review / "index.html").read_text()
    turntable = review / "turntable"
    frames = sorted(turntable.glob("turntable.[0-9]*.png"))
    assert [p.name for p in frames] == [f"turntable.{i:04d}.png" for i in (1, 2, 3, 4)]
    assert len({read_image(p).tobytes() for p in frames}) == 4
    with Image.open(turntable / "turntable.gif") as gif:
        assert gif.n_frames == 4
    reader = imageio_ffmpeg.read_frames(str(turntable / "turntable.mp4"))
    meta = next(reader)
    assert meta["size"][0] >= 128 and sum(1 for _ in reader) == 4
    assert read_image(turntable / "turntable.sheet.png").shape[2] >= 3
    for link in ("turntable/turntable.mp4", "turntable/turntable.gif", "weights.png"):
        assert link in page and (review / link).is_file()


def test_demo_names_a_missing_rig(tmp_path, capsys):
    missing = tmp_path / "nowhere.yaml"
    assert main(["demo", "-o", str(tmp_path / "out"), "--quick", "--rig", str(missing)]) == 2
    assert f"{missing}" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_the_listing_puts_a_sequence_on_one_line():
    from facerig.demo.job import listing

    paths = ["o/a.0001.png", "o/x/b_01.exr", "o/a.0003.png", "o/a.0005.png", "o/x/b_02.exr",
             "o/x/b_07.exr", "o/c.0001.png", "o/c.001.png", "o/page.html"]
    assert listing("o", paths, first="o/page.html") == [
        "page.html", "a.0001-0005x2.png  3 files", "x/b_01-07.exr  3 files", "c.0001.png",
        "c.001.png"]
