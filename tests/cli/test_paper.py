"""The paper's verbs end to end: ``compare`` writes the table, its JSON and the picture,
``testmaps`` writes maps that read back as the truth; an output that cannot be written
fails cleanly."""

from __future__ import annotations

import json
import subprocess
import sys

from facerig.maps.blend import method_names
from facerig.cli import main
from facerig.paper.compare import angular_error
from facerig.io.images import read_image
from facerig.paper.testmaps import make_test_maps


def test_compare_verb_writes_table_json_and_picture(tmp_path, capsys):
    assert main(["compare", "-o", str(tmp_path), "--size", "64", "--quiet"]) == 0
    assert capsys.readouterr().out == ""
    record = json.loads((tmp_path / "comparison.json").read_text())
    assert record["size"] == 64 and record["units"] == "degrees"
    by_name = {r["name"]: r for r in record["results"]}
    assert set(method_names()) <= set(by_name)
    table = (tmp_path / "comparison.md").read_text()
    assert f"| surface | method | {by_name['surface']['cross']['mean']:.2f} |" in table
    picture = read_image(tmp_path / "comparison.png")
    assert picture.shape[2] == 3 and picture.shape[0] > 500
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "comparison.json", "comparison.md", "comparison.png"]


def test_testmaps_verb_round_trips_the_truth(tmp_path):
    assert main(["testmaps", "-o", str(tmp_path), "--size", "32", "--ext", "exr", "--quiet"]) == 0
    written = read_image(tmp_path / "truth.exr")[..., :3] * 2 - 1
    expected = make_test_maps(32).truth
    assert angular_error(written, expected).max() < 0.1  # half-float storage


def test_compare_into_a_file_fails_cleanly(tmp_path):
    blocker = tmp_path / "taken"
    blocker.write_text("not a folder")
    proc = subprocess.run(
        [sys.executable, "-m", "facerig", "compare", "-o", str(blocker / "sub"), "--size", "32"],
        capture_output=True, text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"facerig ERROR: compare: {blocker / 'sub'}: cannot create")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]


def test_compare_verb_prints_the_results_in_the_table_order(tmp_path, capsys):
    assert main(["compare", "-o", str(tmp_path), "--size", "32"]) == 0
    printed = [line.split("  cross mean")[0].strip()
               for line in capsys.readouterr().out.splitlines() if "cross mean" in line]
    table = (tmp_path / "comparison.md").read_text().splitlines()
    rows = [line.split("|")[1].strip() for line in table if line.startswith("| ")][1:]
    assert printed == rows
