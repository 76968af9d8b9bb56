"""The rig verbs end to end: ``validate``, ``weights`` (a 60 fps capture sampled at 24 fps,
keyframes, frame ranges, the plot) and ``pose``; bad input exits 2 and writes nothing."""

from __future__ import annotations

import csv
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from facerig.io.images import read_image, write_image
from facerig.curves.names import ARKIT_BLENDSHAPES, livelink_name
from facerig.io.mapfiles import read_normals, write_normals
from facerig.rig import load_rig
from facerig.engine.rigfiles import pose_normals

from support.bake import run
from support.planes import N
from support.tension import BLINK, SMILE, smile_weight, write_take, write_tension_rig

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


def test_validate_into_a_closed_pipe_exits_quietly(rig: Path) -> None:
    # `facerig validate rig.yaml | head -1`: the reader is gone before the output comes.
    process = subprocess.Popen([sys.executable, "-c", "import sys; from facerig.cli import main; "
                                "sys.exit(main())", "validate", str(rig)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()
    _, err = process.communicate(timeout=60)
    assert err.decode() == "" and process.returncode == 141


# --- weights -----------------------------------------------------------------------------

ROTATIONS = ("HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,"
             "RightEyePitch,RightEyeRoll").split(",")


def livelink_take(path: Path, columns: dict[str, np.ndarray], rows: int,
                  dropped: tuple[int, ...] = ()) -> list[str]:
    """A current Live Link Face take as the app writes it: 60 fps timecode from 00:00:00:00,
    count 61, the 52 shapes and 9 rotations (0 unless given), ``TIMECODE,0`` at ``dropped``.
    Returns the timecodes."""
    names = [livelink_name(n) for n in ARKIT_BLENDSHAPES] + ROTATIONS
    lines = ["Timecode,BlendShapeCount," + ",".join(names)]
    stamps = []
    for i in range(rows):
        stamp = f"00:00:{i // 60:02d}:{i % 60:02d}.000"
        stamps.append(stamp)
        values = [f"{columns[n][i]:.10f}" if n in columns else "0.0000000000" for n in names]
        lines.append(f"{stamp},0" if i in dropped else f"{stamp},61," + ",".join(values))
    path.write_text("\n".join(lines) + "\n")
    return stamps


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


def test_weights_across_a_dropout_print_what_was_found(rig: Path, tmp_path: Path,
                                                      capsys) -> None:
    samples = np.linspace(0.2, 0.8, 31)  # browInnerUp ramps over half a second at 60 fps
    dropped = tuple(range(10, 19))       # tracking lost for nine frames
    stamps = livelink_take(tmp_path / "take.csv", {"BrowInnerUp": samples}, 31, dropped)
    kept = np.array([i for i in range(31) if i not in dropped])
    times = kept / 60.0
    frames = np.arange(13) / 24.0
    for gaps in ("hold", "linear"):
        out = tmp_path / f"{gaps}.csv"
        code, printed, err = run(capsys, "weights", rig, tmp_path / "take.csv", "-o", out,
                                 "--gaps", gaps)
        assert code == 0, err
        _, table = read_table(out)
        if gaps == "linear":
            expected = np.interp(frames, times, samples[kept])
        else:  # the last value before the gap stays until tracking returns
            expected = np.where((frames > 9 / 60) & (frames < 19 / 60), samples[9],
                                np.interp(frames, times, samples[kept]))
        np.testing.assert_allclose(table[:, 2], expected, atol=2e-6)
        assert table[:, 2].min() >= 0.2 - 1e-6  # the dropout never reads as 0
        assert printed.splitlines() == [
            f"{tmp_path / 'take.csv'}: timecode at 60 fps (a frame number reaches 30; 59.94 fps "
            "timecode reads the same: give the take's rate (--take-fps 59.94) if it is that)",
            f"{tmp_path / 'take.csv'}: 9 dropout row(s) (tracking lost, TIMECODE,0) skipped, in "
            f"1 gap(s); the longest 0.167 s, lines 12-20; curves "
            f"{'held' if gaps == 'hold' else 'interpolated linearly'} across gaps (gaps: {gaps})"]
    assert stamps[10] == "00:00:00:10.000"


def test_weights_of_a_59_94_take(rig: Path, tmp_path: Path, capsys) -> None:
    samples = np.linspace(0.0, 1.0, 61)
    livelink_take(tmp_path / "take.csv", {"BrowInnerUp": samples}, 61)
    out = tmp_path / "weights.csv"
    code, printed, err = run(capsys, "weights", rig, tmp_path / "take.csv", "-o", out,
                             "--take-fps", "59.94")
    assert code == 0, err
    assert "timecode at 59.94 fps (as given)" in printed
    _, table = read_table(out)
    # the same 60 labels a second, each 1001/60000 s long: the take lasts 1.001 s
    times = np.arange(61) * 1001 / 60000
    np.testing.assert_allclose(table[:, 2], np.interp(table[:, 1], times, samples), atol=2e-6)
    assert table[-1, 1] == pytest.approx(24 / 24)  # frame 24 is inside 1.001 s


ROTATION_RIG = """
base: {normal: base.png}
layers:
  - name: neck
    maps: {normal: raise.png}
    weight: {input: HeadPitch, side: positive}
  - name: crows
    maps: {normal: squint.png}
    weight: {input: leftEyeYaw, side: negative}
poses:
  chin_down: {HeadPitch: 0.4, LeftEyeYaw: -0.3}
"""


def test_head_and_eye_rotations_are_rig_inputs(rig: Path, tmp_path: Path, capsys) -> None:
    rotations = tmp_path / "rotations.yaml"
    rotations.write_text(textwrap.dedent(ROTATION_RIG).lstrip("\n"))
    loaded = load_rig(rotations)
    assert loaded.inputs[:2] == ["HeadPitch", "LeftEyeYaw"]  # named as the app names them
    assert loaded.input_range("HeadPitch") == (-1.0, 1.0)
    assert loaded.input_range("browInnerUp") == (0.0, 1.0)
    pitch = np.linspace(-0.5, 0.5, 31)
    yaw = np.linspace(0.3, -0.3, 31)
    livelink_take(tmp_path / "take.csv", {"HeadPitch": pitch, "LeftEyeYaw": yaw}, 31)
    out = tmp_path / "weights.csv"
    code, _, err = run(capsys, "weights", rotations, tmp_path / "take.csv", "-o", out)
    assert code == 0, err
    _, table = read_table(out)
    seconds = table[:, 1]
    np.testing.assert_allclose(table[:, 2], np.interp(seconds, np.arange(31) / 60, pitch)
                               .clip(0, None), atol=2e-6)
    np.testing.assert_allclose(table[:, 3], -np.interp(seconds, np.arange(31) / 60, yaw)
                               .clip(None, 0), atol=2e-6)
    # the declared range refuses a layer driven by a rotation that can go negative
    rotations.write_text(rotations.read_text().replace("{input: HeadPitch, side: positive}",
                                                       "HeadPitch"))
    code, _, err = run(capsys, "validate", rotations)
    assert code == 2 and "layer 'neck' weight can reach [-1, 1]" in err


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
                                  "bad fps", "take fps for keys", "animation for a take"])
def test_weights_bad_input_writes_nothing(case: str, rig: Path, tmp_path: Path, capsys) -> None:
    take = tmp_path / "take.csv"
    livelink_take(take, {"BrowInnerUp": np.linspace(0, 1, 10)}, 10)
    args = ["weights", rig, take, "-o", tmp_path / "weights.csv"]
    if case == "missing column":
        take.write_text(take.read_text().replace("MouthClose,", "", 1))
        expected = f"{take}:1: missing column(s): MouthClose"
    elif case == "bad range":
        args += ["--frames", "10-1"]
        expected = "runs backwards"
    elif case == "bad plot":
        args += ["--plot", tmp_path / "weights.xyz"]
        expected = "cannot plot to a 'xyz' file"
    elif case == "bad fps":
        args += ["--fps", "fast"]
        expected = "frame rate 'fast'"
    elif case == "take fps for keys":
        keys = tmp_path / "keys.yaml"
        keys.write_text("channels:\n  browInnerUp:\n    keys: [{time: 0, value: 1}]\n")
        args = ["weights", rig, keys, "--take-fps", "59.94", "-o", tmp_path / "weights.csv"]
        expected = "a take's timecode rate (take_fps) was given, but a keyframes (YAML) has no"
    elif case == "animation for a take":
        args += ["--animation", "1"]
        expected = "the option animation does not apply to a Live Link Face take"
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


# --- weights in tension mode ---------------------------------------------------------------

def read_columns(path: Path) -> dict[str, list[float]]:
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return {key: [float(row[key]) for row in rows] for key in rows[0]}


def test_weights_from_tension(tmp_path: Path, capsys, random_normals) -> None:
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    take = write_take(tmp_path / "take.yaml")
    code, out, err = run(capsys, "weights", rig, take, "-o", tmp_path / "w.csv")
    assert code == 0, err
    assert "tension: 1 layers weighed from" in out
    columns = read_columns(tmp_path / "w.csv")
    np.testing.assert_allclose(columns["smile"], smile_weight(SMILE), atol=2e-6)
    np.testing.assert_allclose(columns["blink"], BLINK, atol=1e-6)
    # a rig weighed by drivers takes its head from --tension, and its drivers without
    drivers = tmp_path / "drivers.yaml"
    drivers.write_text(rig.read_text().replace("weights_from: tension\n", "")
                       .replace("head: head\n", ""))
    assert run(capsys, "weights", drivers, take, "--tension", tmp_path / "head",
               "-o", tmp_path / "t.csv")[0] == 0
    assert (tmp_path / "t.csv").read_text() == (tmp_path / "w.csv").read_text()
    assert run(capsys, "weights", drivers, take, "-o", tmp_path / "d.csv")[0] == 0
    np.testing.assert_allclose(read_columns(tmp_path / "d.csv")["smile"],
                               0.5 * np.array(SMILE), atol=1e-6)


def test_tension_of_a_mesh_sequence_is_measured_without_curves(tmp_path: Path, capsys,
                                                              random_normals) -> None:
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    take = write_take(tmp_path / "take.yaml")
    sequence = tmp_path / "seq" / "head.####.obj"
    assert run(capsys, "deform", tmp_path / "head", take, "-o", sequence, "--mkdir",
               "--quiet")[0] == 0
    code, out, err = run(capsys, "weights", rig, sequence, "-o", tmp_path / "w.csv")
    assert code == 0, err
    assert "1 layer(s) without tension weigh 0, with no curves to drive them: blink" in out
    columns = read_columns(tmp_path / "w.csv")
    assert columns["frame"] == [0, 1, 2, 3]  # the frames on disk
    np.testing.assert_allclose(columns["smile"], smile_weight(SMILE), atol=2e-6)
    assert columns["blink"] == [0, 0, 0, 0]
    # a frame range picks frames; one that is not on disk is named, and nothing written
    assert run(capsys, "weights", rig, sequence, "--frames", "2-3", "-o",
               tmp_path / "two.csv")[0] == 0
    assert read_columns(tmp_path / "two.csv")["frame"] == [2, 3]
    code, _, err = run(capsys, "weights", rig, sequence, "--frames", "2-5", "-o",
                       tmp_path / "five.csv")
    assert code == 2 and not (tmp_path / "five.csv").exists()
    assert "head.0004.obj: frame 4 of" in err and "(2 of 4 frames are)" in err


def test_a_mesh_sequence_must_keep_the_heads_vertices(tmp_path: Path, capsys,
                                                      random_normals) -> None:
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    (tmp_path / "seq").mkdir()
    (tmp_path / "seq" / "m.1.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\n"
                                             "vt 0 1\nf 1/1 2/2 3/3\n")
    code, _, err = run(capsys, "weights", rig, tmp_path / "seq" / "m.#.obj",
                       "-o", tmp_path / "w.csv")
    assert code == 2 and not (tmp_path / "w.csv").exists()
    assert "m.1.obj: 3 vertices, but" in err and "has 1,681" in err
    # and outside tension mode a mesh sequence is refused, saying how to weigh one
    drivers = tmp_path / "drivers.yaml"
    drivers.write_text(rig.read_text().replace("weights_from: tension\n", ""))
    code, _, err = run(capsys, "weights", drivers, tmp_path / "seq" / "m.#.obj",
                       "-o", tmp_path / "w.csv")
    assert code == 2 and "a mesh sequence is weighed only in tension mode" in err


def test_validate_reports_the_head_and_its_tension_layers(tmp_path: Path, capsys,
                                                          random_normals) -> None:
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    code, out, err = run(capsys, "validate", rig)
    assert code == 0, err
    assert "weights from tension; layers with tension (1) smile" in out
    assert f"head {tmp_path / 'head'}: 1,681 vertices, 3,200 triangles, 1 shapes" in out


def test_tension_without_tension_layers_is_refused(rig: Path, tmp_path: Path, capsys) -> None:
    take = write_take(tmp_path / "take.yaml")
    code, _, err = run(capsys, "weights", rig, take, "--tension", tmp_path / "nohead",
                       "-o", tmp_path / "w.csv")
    assert code == 2 and not (tmp_path / "w.csv").exists()
    assert "no layer has tension: {gain: G}" in err  # said before the head is looked for


def test_a_missing_head_is_told_at_its_line(tmp_path: Path, capsys, random_normals) -> None:
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    rig.write_text(rig.read_text().replace("head: head", "head: gone"))
    code, _, err = run(capsys, "validate", rig)
    assert code == 2
    assert f"{rig}:1:7: head: {tmp_path / 'gone'}" in err and "does not exist" in err


def test_a_tension_mask_that_covers_no_triangle_is_told_at_its_line(tmp_path: Path, capsys,
                                                                   random_normals) -> None:
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    write_image(tmp_path / "mask.png", np.zeros((N, N, 1), np.float32), bits=16)
    code, _, err = run(capsys, "validate", rig)
    assert code == 2
    assert f"{rig}:9:21: layer 'smile' has tension, but its mask covers none" in err
