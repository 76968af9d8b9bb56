"""The sample performances (configs/performances/) read back: the Live Link Face take in
its current and older layouts, the .anim and FACS forms of the same beats."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from facerig.curves.readers import read_curves
from facerig.curves.readers.livelink import BLENDSHAPE_COLUMNS, ROTATION_COLUMNS
from facerig.curves.names import canonical_action_unit, canonical_arkit

from support.paths import ROOT


PERFORMANCES = ROOT / "configs" / "performances"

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
