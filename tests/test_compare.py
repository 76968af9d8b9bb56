"""Measuring methods against the truth: error maths, the failures, the report and its verbs."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.maps.blend import method_names
from facerig.cli import main
from facerig.paper.compare import angular_error, compare_methods, error_stats
from facerig.paper.failures import FAILURES, daisy_chain, encoded_subtractions, layered_texture
from facerig.io.images import read_image
from facerig.maps.normals import FLAT, normalize
from facerig.paper.report import markdown_table, report_picture
from facerig.paper.testmaps import make_test_maps


@pytest.fixture(scope="module")
def maps():
    return make_test_maps(96)


@pytest.fixture(scope="module")
def results(maps):
    return {r.name: r for r in compare_methods(maps)}


def test_angular_error_of_known_pairs():
    x, y = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    assert angular_error(x, y) == pytest.approx(90)
    assert angular_error(x, -x) == pytest.approx(180)
    tiny = np.array([np.cos(1e-6), np.sin(1e-6), 0])  # acos would round this to 0
    assert angular_error(x, tiny) == pytest.approx(np.degrees(1e-6), rel=1e-6)


@settings(max_examples=50, deadline=None)
@given(st.floats(0, 3.1), st.floats(-3, 3))
def test_angular_error_recovers_a_rotation(angle, axis_angle):
    a = np.array([np.cos(axis_angle), np.sin(axis_angle), 0.0])
    b = np.array([np.cos(axis_angle + angle), np.sin(axis_angle + angle), 0.0])
    assert angular_error(a, b) == pytest.approx(np.degrees(angle), abs=1e-9)


def test_error_stats():
    stats = error_stats(np.arange(101, dtype=float))
    assert (stats.mean, stats.p99, stats.max) == (50, 99, 100)


def test_every_method_failure_and_the_reference_is_measured(results):
    names = set(results)
    assert set(method_names()) | set(FAILURES) | {"undesired outcome (cross unaffected)"} == names


def test_the_exact_method_wins_and_averaging_loses(results):
    method_means = {n: r.cross.mean for n, r in results.items() if r.kind == "method"}
    ranked = sorted(method_means, key=method_means.get)
    assert ranked[0] == "surface" and ranked[-1] == "average"
    assert method_means["surface"] < 0.5
    assert method_means["rnm"] < method_means["compound"] < method_means["overlay"]
    # every real method follows the indentation better than leaving the cross unaffected
    undesired = results["undesired outcome (cross unaffected)"].cross.mean
    assert all(mean < undesired for name, mean in method_means.items() if name != "average")


def test_whole_map_error_is_diluted_by_untouched_texels(results, maps):
    r = results["compound"]
    share = maps.cross_region.mean()
    # outside the cross compound returns the base, which is the truth there
    assert r.whole.mean == pytest.approx(r.cross.mean * share, rel=1e-6)


def test_daisy_chain_keeps_only_the_last_map(maps):
    np.testing.assert_array_equal(daisy_chain(maps.base, maps.cross), maps.cross)


def test_encoded_subtractions_lose_positive_tilts():
    flat = np.broadcast_to(FLAT, (1, 2, 3)).copy()
    layer = normalize(np.array([[[0.4, 0.0, 0.9], [-0.4, 0.0, 0.9]]]))
    out = encoded_subtractions(flat, layer)
    # the +X tilt falls in a dead region: U - A is negative and clamps to 0
    assert out[0, 0, 0] == pytest.approx(0, abs=1e-6)
    # the -X tilt survives: B - (U - A) = A for a flat base
    np.testing.assert_allclose(out[0, 1], layer[0, 1], atol=1e-6)


def test_layered_texture_reads_only_luminance():
    flat = np.broadcast_to(FLAT, (8, 8, 3)).copy()
    # two maps of one colour each: constant luminance, so the bump is flat
    tilted = np.broadcast_to(normalize(np.array([0.3, -0.2, 0.9])), (8, 8, 3)).copy()
    np.testing.assert_allclose(layered_texture(flat, tilted), flat, atol=1e-6)
    # brighter towards +u (column) -> a height rising to the right -> normal leans to -X
    ramp = flat.copy()
    ramp[..., 0] = np.linspace(-0.5, 0.5, 8)[None, :]
    out = layered_texture(flat, normalize(ramp))
    assert (out[:, 2:-2, 0] < 0).all() and np.allclose(out[:, 2:-2, 1], 0, atol=1e-6)


def test_markdown_table_lists_methods_best_first(results):
    table = markdown_table(list(results.values()))
    rows = [line.split("|")[1].strip() for line in table.splitlines()[2:]]
    assert len(rows) == len(results)
    methods = [name for name in rows if results[name].kind == "method"]
    means = [results[name].cross.mean for name in methods]
    assert means == sorted(means) and rows[: len(methods)] == methods


def test_report_picture_has_a_card_per_result(maps, results):
    picture = report_picture(maps, list(results.values()), tile=32)
    cards = 3 + len(results)
    rows = -(-cards // 2)
    assert picture.shape[2] == 3 and picture.shape[0] > rows * 32
    assert 0 <= picture.min() and picture.max() <= 1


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
