"""The rig verbs end to end: ``validate``, ``weights`` (a 60 fps capture sampled at 24 fps,
keyframes, frame ranges, the plot) and ``pose``; bad input exits 2 and writes nothing."""

from __future__ import annotations

import csv
import textwrap
from pathlib import Path

import numpy as np
import pytest

from facerig.cli import main
from facerig.io.images import read_image, write_image
from facerig.curves.readers.livelink import format_livelink
from facerig.io.mapfiles import read_normals, write_normals
from facerig.rig import load_rig
from facerig.engine.rigfiles import pose_normals

RIG = """
method: compound
base: {normal: base.png}
layers:
  - name: raise
    maps: {normal: raise.png}
    mask: masks.png:G
    weight: browInnerUp
  - name: squint
    maps: {normal: squint.png}
    weight: {input: EyeSquintLeft, gain: 0.5}
poses:
  neutral: {}
  raised: {browInnerUp: 1.0, eyeSquintLeft: 0.4}
"""


@pytest.fixture
def rig(tmp_path: Path, random_normals) -> Path:
    for name in ("base", "raise", "squint"):
        write_normals(tmp_path / f"{name}.png", random_normals(8, 8, min_z=0.5))
    write_image(tmp_path / "masks.png", np.random.default_rng(1).random((8, 8, 3)), bits=8)
    path = tmp_path / "rig.yaml"
    path.write_text(textwrap.dedent(RIG).lstrip("\n"))
    return path


def run(capsys: pytest.CaptureFixture, *argv: str) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def outputs(folder: Path) -> set[str]:
    return {p.name for p in folder.iterdir()}


# --- validate ----------------------------------------------------------------------------

def test_validate_ok(rig: Path, capsys) -> None:
    code, out, _ = run(capsys, "validate", rig)
    assert code == 0
    assert f"{rig}: OK" in out
    assert "layers, coarse to fine (2) raise, squint" in out
    assert "inputs (2) browInnerUp, eyeSquintLeft" in out and "files (4)" in out


def test_validate_reports_every_problem(rig: Path, capsys) -> None:
    rig.write_text(rig.read_text().replace("masks.png:G", "masks.png:A")
                   .replace("gain: 0.5", "gain: 5").replace("squint.png", "gone.png"))
    code, _, err = run(capsys, "validate", rig)
    assert code == 2
    assert err.startswith("facerig ERROR: validate: 3 problems in ")
    assert f"{rig}:6:21: layer 'raise' mask channel 'A' does not exist" in err
    assert f"{rig}:9:20: {rig.parent / 'gone.png'}: does not exist" in err
    assert f"{rig}:10:13: layer 'squint' weight can reach [0, 5]" in err


def test_validate_missing_rig(tmp_path: Path, capsys) -> None:
    code, _, err = run(capsys, "validate", tmp_path / "none.yaml")
    assert code == 2 and "none.yaml: rig file does not exist" in err


# --- weights -----------------------------------------------------------------------------

def livelink_take(path: Path, columns: dict[str, np.ndarray], rows: int) -> None:
    """A Live Link Face CSV at 60 fps: the 52 blendshapes (0 unless given)."""
    path.write_text(format_livelink(np.arange(rows) / 60.0, columns, fps=60.0))


def read_table(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open() as handle:
        rows = list(csv.reader(handle))
    return rows[0], np.array(rows[1:], dtype=np.float64)


def test_weights_from_a_60fps_take_at_24fps(rig: Path, tmp_path: Path, capsys) -> None:
    samples = (np.arange(61) / 60.0) ** 2          # browInnerUp = t^2 at 60 fps, one second
    livelink_take(tmp_path / "take.csv", {"BrowInnerUp": samples,
                                          "EyeSquintLeft": np.full(61, 0.6)}, 61)
    out = tmp_path / "weights.csv"
    code, _, err = run(capsys, "weights", rig, tmp_path / "take.csv", "-o", out,
                       "--plot", tmp_path / "weights.png")
    assert code == 0, err
    header, table = read_table(out)
    assert header == ["frame", "seconds", "raise", "squint"]
    np.testing.assert_array_equal(table[:, 0], np.arange(25))
    np.testing.assert_allclose(table[:, 1], np.arange(25) / 24, atol=1e-6)
    # frame f is sample 2.5 f: halfway samples are the mean of their neighbours (interpolated)
    lower = np.floor(np.arange(25) * 2.5).astype(int)
    upper = np.minimum(lower + 1, 60)
    frac = np.arange(25) * 2.5 - lower
    expected = samples[lower] * (1 - frac) + samples[upper] * frac
    np.testing.assert_allclose(table[:, 2], expected, atol=2e-6)
    assert table[1, 2] == pytest.approx((4 + 9) / 2 / 3600, abs=2e-6)
    np.testing.assert_allclose(table[:, 3], 0.3, atol=1e-6)
    plot = read_image(tmp_path / "weights.png")
    assert plot.shape[0] > 100 and plot.shape[2] >= 3 and plot.std() > 0


def test_weights_from_keyframes_with_a_frame_range(rig: Path, tmp_path: Path, capsys) -> None:
    (tmp_path / "keys.yaml").write_text(textwrap.dedent("""
        tangent: linear
        channels:
          browInnerUp:
            keys: [{frame: 1001, value: 0}, {frame: 1025, value: 1}]
          eyeSquint_L:
            keys: [{frame: 1001, value: 1}, {frame: 1025, value: 1}]
    """))
    out = tmp_path / "weights.csv"
    code, _, err = run(capsys, "weights", rig, tmp_path / "keys.yaml", "--fps", "film",
                       "--frames", "1001-1025x6", "-o", out)
    assert code == 0, err
    _, table = read_table(out)
    np.testing.assert_array_equal(table[:, 0], [1001, 1007, 1013, 1019, 1025])
    np.testing.assert_allclose(table[:, 2], [0.0, 0.25, 0.5, 0.75, 1.0], atol=1e-6)
    np.testing.assert_allclose(table[:, 3], 0.5, atol=1e-6)


@pytest.mark.parametrize("case", ["missing column", "bad range", "bad plot", "wrong rig",
                                  "bad fps"])
def test_weights_bad_input_writes_nothing(case: str, rig: Path, tmp_path: Path, capsys) -> None:
    take = tmp_path / "take.csv"
    livelink_take(take, {"BrowInnerUp": np.linspace(0, 1, 10)}, 10)
    args = ["weights", rig, take, "-o", tmp_path / "weights.csv"]
    if case == "missing column":
        take.write_text(take.read_text().replace("MouthClose,", "").replace(",0,", ",", 1))
        expected = "missing column(s): MouthClose"
    elif case == "bad range":
        args += ["--frames", "10-1"]
        expected = "runs backwards"
    elif case == "bad plot":
        args += ["--plot", tmp_path / "weights.xyz"]
        expected = "cannot plot to a 'xyz' file"
    elif case == "bad fps":
        args += ["--fps", "fast"]
        expected = "frame rate 'fast'"
    else:
        rig.write_text(rig.read_text().replace("browInnerUp", "AU1")
                       .replace("EyeSquintLeft", "AU7_L").replace("eyeSquintLeft", "AU7_L"))
        expected = "none of its curves (EyeBlinkLeft"
    before = outputs(tmp_path)
    code, _, err = run(capsys, *args)
    assert code == 2
    assert err.startswith("facerig ERROR: weights: ") and expected in err
    assert outputs(tmp_path) == before


# --- pose --------------------------------------------------------------------------------

def test_pose_writes_the_compounded_map(rig: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "raised.exr"
    code, _, err = run(capsys, "pose", rig, "raised", "-o", out, "--bits", "32")
    assert code == 0, err
    expected = pose_normals(load_rig(rig), "raised")
    np.testing.assert_allclose(read_normals(out), expected, atol=1e-6)
    base = read_normals(tmp_path / "base.png")
    assert np.abs(expected - base).max() > 0.1
    code, _, _ = run(capsys, "pose", rig, "neutral", "-o", tmp_path / "neutral.exr", "--bits", "32")
    np.testing.assert_allclose(read_normals(tmp_path / "neutral.exr"), base, atol=1e-6)


def test_unknown_pose_lists_valid_ones(rig: Path, tmp_path: Path, capsys) -> None:
    before = outputs(tmp_path)
    code, _, err = run(capsys, "pose", rig, "joy", "-o", tmp_path / "joy.png")
    assert code == 2
    assert "unknown pose 'joy'" in err and "poses: neutral, raised" in err
    assert outputs(tmp_path) == before
