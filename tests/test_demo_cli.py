"""``facerig demo``: every output of the main job, on the bundled rig and take."""

from __future__ import annotations

import csv

import numpy as np

from facerig.cli import main
from facerig.io.bundled import BUNDLED_RIG
from facerig.paper.compare import angular_error
from facerig.io.images import read_image
from facerig.io.mapfiles import read_normals
from facerig.rig import load_rig


def test_demo_writes_every_output(tmp_path):
    assert main(["demo", "-o", str(tmp_path), "--size", "48", "--quiet"]) == 0
    for name in ("base", "cross", "truth", "undesired"):
        assert read_image(tmp_path / "testmaps" / f"{name}.png").shape == (48, 48, 3)
    assert (tmp_path / "compare" / "comparison.json").is_file()

    rig = load_rig(BUNDLED_RIG)
    with open(tmp_path / "rig" / "weights.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert list(rows[0]) == ["frame", "seconds", *[layer.name for layer in rig.layers]]
    assert len(rows) == 241  # the take's 10 s at 24 fps, both ends included
    peaks = {layer.name: max(float(row[layer.name]) for row in rows) for layer in rig.layers}
    assert peaks["forehead_raise"] > 0.5 and peaks["nasolabial_L"] > 0.5

    neutral = read_normals(tmp_path / "rig" / "poses" / "neutral.png")
    for pose in rig.poses:
        normals = read_normals(tmp_path / "rig" / "poses" / f"{pose}.png")
        moved = (angular_error(normals, neutral) > 1.0).mean()
        assert (moved > 0.001) == (pose != "neutral"), pose
    sheet = read_image(tmp_path / "rig" / "poses.png")
    assert sheet.shape[2] == 3 and np.ptp(sheet) > 0.5


def test_demo_names_a_missing_rig(tmp_path, capsys):
    missing = tmp_path / "nowhere.yaml"
    assert main(["demo", "-o", str(tmp_path / "out"), "--size", "32", "--rig", str(missing)]) == 2
    assert f"{missing}" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
