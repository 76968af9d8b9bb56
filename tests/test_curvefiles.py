"""The reader registry, YAML/JSON keyframes, and the sample performances read back."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from facerig.curves.readers import READERS, read_curves
from facerig.errors import InputError
from facerig.curves.readers.keyframes import format_keyframes, parse_keyframes
from facerig.curves.readers.livelink import BLENDSHAPE_COLUMNS, ROTATION_COLUMNS
from facerig.curves.names import canonical_action_unit, canonical_arkit

ROOT = Path(__file__).resolve().parents[1]
PERFORMANCES = ROOT / "configs" / "performances"

KEYFRAMES = """\
fps: 24
channels:
  AU12_L:
    post_infinity: cycle
    keys:
      - {frame: 0, value: 0, tangent: linear}
      - {frame: 12, value: 0.8, in: linear, out: step}
      - {time: 1.0, value: 0.2, tangent: flat}
  AU4:
    tangent: spline
    keys:
      - {time: 0, value: 1}
"""


def test_registry_covers_every_format():
    assert list(READERS) == [".anim", ".csv", ".yaml", ".yml", ".json", ".gltf", ".glb"]
    assert all(callable(entry.reader) and entry.rate for entry in READERS.values())
    # each entry says where a file's rate comes from when the file does not state it
    assert {s: e.rate_option for s, e in READERS.items()} == {
        ".anim": "fps", ".csv": "take_fps", ".yaml": "fps", ".yml": "fps", ".json": "fps",
        ".gltf": None, ".glb": None}


def test_rate_options_reach_only_their_formats(tmp_path):
    text = "channels:\n  a:\n    keys:\n      - {frame: 30, value: 1}\n"
    (tmp_path / "k.yaml").write_text(text)
    notes: list[str] = []
    assert read_curves(tmp_path / "k.yaml", fps=60, report=notes.append)["a"].start == 0.5
    assert notes == [f"{tmp_path / 'k.yaml'}: keyframes (YAML), keys in frames at its fps, "
                     "else at the fps given (60 fps given)"]
    with pytest.raises(InputError, match="a take's timecode rate \\(take_fps\\) was given, "
                                         "but a keyframes \\(YAML\\) has no timecode"):
        read_curves(tmp_path / "k.yaml", take_fps=60)
    with pytest.raises(InputError, match="the option gaps does not apply to a keyframes"):
        read_curves(tmp_path / "k.yaml", gaps="hold")


def test_yaml_keyframes_by_hand():
    curves = parse_keyframes(KEYFRAMES, source="k.yaml")
    smile = curves["AU12_L"]
    np.testing.assert_allclose(smile.times, [0, 0.5, 1.0])
    # Linear to 0.8 by 0.5 s, then held (step) until the key at 1 s; cycling after.
    np.testing.assert_allclose(smile.evaluate([0.25, 0.75, 1.0, 1.25]), [0.4, 0.8, 0.2, 0.4])
    assert smile.post_infinity == "cycle"
    assert curves["AU4"].in_types.tolist() == ["spline"]


def test_json_matches_yaml(tmp_path):
    document = {"fps": 24, "channels": {
        "AU12_L": {"post_infinity": "cycle", "keys": [
            {"frame": 0, "value": 0, "tangent": "linear"},
            {"frame": 12, "value": 0.8, "in": "linear", "out": "step"},
            {"time": 1.0, "value": 0.2, "tangent": "flat"}]},
        "AU4": {"tangent": "spline", "keys": [{"time": 0, "value": 1}]}}}
    (tmp_path / "k.json").write_text(json.dumps(document, indent=2))
    (tmp_path / "k.yaml").write_text(KEYFRAMES)
    from_json, from_yaml = read_curves(tmp_path / "k.json"), read_curves(tmp_path / "k.yaml")
    assert list(from_json) == list(from_yaml)
    for name in from_json:
        assert from_json[name].keys == from_yaml[name].keys


def test_keyframes_round_trip():
    curves = parse_keyframes(KEYFRAMES)
    for fps in (24, None):
        again = parse_keyframes(format_keyframes(curves, fps=fps))
        for name, curve in curves.items():
            assert again[name].keys == curve.keys
            assert again[name].post_infinity == curve.post_infinity


def test_fps_from_the_caller_when_the_file_has_none():
    text = "channels:\n  a:\n    keys:\n      - {frame: 30, value: 1}\n"
    assert parse_keyframes(text, fps=60)["a"].start == 0.5
    with pytest.raises(InputError, match=":4:\\d+: channels.a.keys\\[0\\].frame: keys in frames"):
        parse_keyframes(text, source="k.yaml")


@pytest.mark.parametrize("old, new, message", [
    ("tangent: linear}", "tangent: lnear}", ":6:\\d+: channels.AU12_L: key 0 has unknown in"),
    ("{frame: 12,", "{frame: 30,", ":8:\\d+: channels.AU12_L: key 2 at 1 s does not come after key 1"),
    ("{time: 1.0, value: 0.2", "{time: 1.0, value: high",
     ":8:\\d+: .*keys\\[2\\].value must be a finite number, not 'high'"),
    ("{time: 1.0,", "{time: 1.0, frame: 24,", ":8:\\d+: .*keys\\[2\\]: give exactly one"),
    ("{time: 0, value: 1}", "{time: 0}", ":12:\\d+: channels.AU4.keys\\[0\\]: has no 'value'"),
    ("post_infinity: cycle", "post_infinity: loop", ":4:\\d+: .*unknown infinity 'loop'"),
    ("post_infinity: cycle", "post_infinty: cycle", ":4:\\d+: channels.AU12_L: unknown key "
     "'post_infinty' \\(expected pre_infinity, post_infinity.*did you mean 'post_infinity'"),
    ("fps: 24", "fps: fast", ":1:\\d+: fps: frame rate 'fast'"),
    ("      - {time: 0, value: 1}\n", "", ":11:\\d+: channels.AU4.keys: expected a list"),
    ("channels:", "channel:", ":2:\\d+: the file: unknown key 'channel'.*did you mean 'channels'"),
    ("    keys:\n      - {frame: 0", "    keys:\n    - {frame: 0", "not valid YAML"),
])
def test_keyframe_errors_name_the_line(old, new, message):
    assert old in KEYFRAMES
    with pytest.raises(InputError, match=message) as info:
        parse_keyframes(KEYFRAMES.replace(old, new), source="k.yaml")
    assert str(info.value).startswith("k.yaml:")


@pytest.mark.parametrize("old, new, token, message", [
    ("post_infinity: cycle", "post_infinity: cycle\n    weighted: maybe", "maybe",
     "channels.AU12_L.weighted must be true or false, not 'maybe'"),
    ("post_infinity: cycle", "post_infinity: 7", "7",
     "channels.AU12_L.post_infinity must be a name or path, not '7'"),
    ("{frame: 0, value: 0,", "{frame: 0, value: 0, in: [flat],", "[flat]",
     "channels.AU12_L.keys[0].in must be a name or path, not a list"),
    ("{frame: 0, value: 0,", "{frame: 0, value: 0, value: 1,", "value: 1,",
     "channels.AU12_L.keys[0]: key 'value' is given twice"),
    ("{frame: 0, value: 0,", "{frame: 0, value: 1" + "0" * 400 + ",", "1000",
     "channels.AU12_L.keys[0].value must be a finite number, not '1000"),
])
def test_keyframe_fields_are_read_as_rigs_read_theirs(old, new, token, message):
    """Numbers, flags, names and mappings of keyframes are read by the rig reader's
    TreeReader, each problem (and only it) at FILE:LINE:COLUMN of its value."""
    assert old in KEYFRAMES
    text = KEYFRAMES.replace(old, new)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if token in t)
    column = text.splitlines()[line - 1].index(token) + 1
    with pytest.raises(InputError) as info:
        parse_keyframes(text, source="k.yaml")
    assert str(info.value).startswith(f"k.yaml:{line}:{column}: {message}"), str(info.value)
    assert "problems" not in str(info.value)


def test_bad_json_and_empty_files():
    with pytest.raises(InputError, match="k.json:1:2: not valid JSON"):
        parse_keyframes("{channels", source="k.json", is_json=True)
    with pytest.raises(InputError, match="is empty"):
        parse_keyframes("", source="k.yaml")
    with pytest.raises(InputError, match="channels: expected a mapping"):
        parse_keyframes("fps: 24\n", source="k.yaml")
    with pytest.raises(InputError, match="k.yaml:1:11: not valid YAML"):
        parse_keyframes("channels: !!python/object:os.system x\n", source="k.yaml")
    # a value its own tag cannot hold is placed like any other YAML error
    with pytest.raises(InputError, match=r"k.yaml:2:15: not valid YAML \('abc' is "
                                         r"not a valid int"):
        parse_keyframes("channels:\n  AU1: {keys: !!int abc}\n", source="k.yaml")


def test_dispatcher_errors(tmp_path):
    with pytest.raises(InputError, match="missing.anim: curve file does not exist"):
        read_curves(tmp_path / "missing.anim")
    (tmp_path / "take.txt").write_text("hello")
    with pytest.raises(InputError, match="unknown curve file type '.txt'; expected one of"):
        read_curves(tmp_path / "take.txt")
    (tmp_path / "folder.anim").mkdir()
    with pytest.raises(InputError, match="is a folder"):
        read_curves(tmp_path / "folder.anim")


# -- the sample performances -----------------------------------------------------------

BEATS = {"surprise": 2.0, "frown": 3.5, "smile": 5.0, "squint": 6.5, "disgust": 8.0}


def _rows(path: Path) -> tuple[list[str], list[list[str]]]:
    lines = path.read_text().splitlines()
    return lines[0].split(","), [line.split(",") for line in lines[1:]]


def _timecode_seconds(text: str) -> float:
    """Seconds of ``HH:MM:SS:FF.fff`` at 60 fps, worked out from the text."""
    clock, _, fraction = text.partition(".")
    hours, minutes, seconds, frame = (int(p) for p in clock.split(":"))
    return hours * 3600 + minutes * 60 + seconds + (frame + float(f"0.{fraction}")) / 60


def _check_beats(curves: dict) -> None:
    at = {pose: {n: float(c.evaluate(t)) for n, c in curves.items()} for pose, t in
          BEATS.items()}
    assert at["surprise"]["BrowInnerUp"] > 0.7 and at["surprise"]["JawOpen"] > 0.3
    assert at["frown"]["BrowDownLeft"] > 0.7 and at["frown"]["MouthFrownRight"] > 0.4
    assert at["smile"]["MouthSmileLeft"] > 0.7 and at["smile"]["CheekSquintLeft"] > 0.3
    assert at["squint"]["EyeSquintRight"] > 0.6
    assert at["disgust"]["NoseSneerLeft"] > 0.6 and at["disgust"]["MouthUpperUpRight"] > 0.4
    assert max(abs(v) for n, v in at["smile"].items() if n.startswith("Brow")) < 0.1
    neutral = [float(c.evaluate(0.2)) for n, c in curves.items() if n in BLENDSHAPE_COLUMNS]
    assert max(neutral) < 0.1


def test_demo_csv_has_the_layout_of_a_current_take():
    header, rows = _rows(PERFORMANCES / "demo.csv")
    assert header == ["Timecode", "BlendShapeCount", *BLENDSHAPE_COLUMNS, *ROTATION_COLUMNS]
    samples = [r for r in rows if r[1] != "0"]
    dropouts = [r for r in rows if r[1] == "0"]
    assert {r[1] for r in samples} == {"61"} and all(len(r) == 63 for r in samples)
    assert 5 <= len(dropouts) <= 30 and all(len(r) == 2 for r in dropouts)  # a short dropout
    assert rows[0][0] == "10:00:00:00.000" and rows[1][0] == "10:00:00:01.001"  # sub-frame
    notes: list[str] = []
    curves = read_curves(PERFORMANCES / "demo.csv", report=notes.append)
    assert list(curves) == [*BLENDSHAPE_COLUMNS, *ROTATION_COLUMNS]
    assert "timecode at 60 fps" in notes[0] and f"{len(dropouts)} dropout row(s)" in notes[1]
    # the curves are the rows' own samples at their timecode times, straight between them
    times = np.array([_timecode_seconds(r[0]) for r in samples]) - _timecode_seconds(rows[0][0])
    jaw = np.array([float(r[header.index("JawOpen")]) for r in samples])
    np.testing.assert_allclose(curves["JawOpen"].times, times, atol=1e-9)
    t = np.arange(0, 9.99, 1 / 24)
    gap = np.flatnonzero(np.diff(times) > 0.1)[0]
    outside = (t <= times[gap]) | (t >= times[gap + 1])
    np.testing.assert_allclose(curves["JawOpen"].evaluate(t[outside]),
                               np.interp(t[outside], times, jaw), atol=1e-9)
    # across the dropout every curve holds its last tracked value: no shape drops to 0
    inside = t[~outside]
    for name in ("EyeSquintLeft", "EyeSquintRight", "CheekSquintLeft"):
        before = float(samples[gap][header.index(name)])
        np.testing.assert_allclose(curves[name].evaluate(inside), before, atol=1e-12)
        assert before > 0.3
    _check_beats(curves)
    pitch = curves["HeadPitch"].values
    assert -1 <= pitch.min() < 0 < pitch.max() <= 1  # normalised, signed


def test_demo_52_is_the_older_shapes_only_form():
    header, rows = _rows(PERFORMANCES / "demo_52.csv")
    assert header == ["Timecode", "BlendShapeCount", *BLENDSHAPE_COLUMNS]
    assert {r[1] for r in rows} == {"52"} and rows[1][0] == "10:00:00:01.000"
    curves = read_curves(PERFORMANCES / "demo_52.csv")
    assert list(curves) == list(BLENDSHAPE_COLUMNS) and len(curves["JawOpen"]) == 601
    _check_beats(curves)
    current = read_curves(PERFORMANCES / "demo.csv")
    t = np.arange(0, 6, 1 / 24)  # the same performance, sampled apart (jitter ~1%)
    assert np.abs(curves["BrowInnerUp"].evaluate(t) - current["BrowInnerUp"].evaluate(t)).max() \
        < 0.08


def test_demo_anim_matches_the_csv():
    anim = read_curves(PERFORMANCES / "demo.anim")
    csv = read_curves(PERFORMANCES / "demo.csv")
    assert "browInnerUp" in anim and all(canonical_arkit(name) == name for name in anim)
    t = np.arange(0, 10, 1 / 24)
    for name, curve in anim.items():
        capture = csv[name[0].upper() + name[1:]].evaluate(t)
        # The take is the keyed performance plus about 1% jitter (clipped at 0 and 1).
        assert np.max(np.abs(curve.evaluate(t).clip(0, 1) - capture)) < 0.06, name
    text = (PERFORMANCES / "demo.anim").read_text()
    assert "timeUnit film;" in text and " blendShape1 " in text and "spline spline" in text


def test_demo_facs():
    curves = read_curves(PERFORMANCES / "demo_facs.yaml")
    assert all(canonical_action_unit(name) == name for name in curves)
    for unit in ("AU1", "AU2_L", "AU4_R", "AU6_L", "AU7_R", "AU9_L", "AU10_R", "AU12_L",
                 "AU15_L", "AU17", "AU18", "AU20", "AU22", "AU26"):
        assert unit in curves, unit
    assert curves["AU12_L"].evaluate(BEATS["smile"]) > 0.7
    assert curves["AU1"].evaluate(BEATS["surprise"]) > 0.7
    assert curves["AU9_L"].evaluate(BEATS["disgust"]) > 0.6
