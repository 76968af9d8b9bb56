"""YAML and JSON keyframes: read as worked by hand, round trips, the caller's rate where
the file has none, and errors that name the line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from facerig.curves.readers import read_curves
from facerig.errors import InputError
from facerig.curves.readers.keyframes import format_keyframes, parse_keyframes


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
