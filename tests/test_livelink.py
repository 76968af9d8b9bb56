"""Live Link Face CSV takes: columns by name, timecode, resampling, named errors."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.curves.readers import read_curves
from facerig.errors import InputError
from facerig.curves.readers.livelink import BLENDSHAPE_COLUMNS, COLUMNS, format_livelink, parse_livelink
from facerig.curves.names import ARKIT_BLENDSHAPES


def take(rows: int = 61, fps: float = 60.0, **columns: np.ndarray) -> str:
    t = np.arange(rows) / fps
    return format_livelink(t, columns, fps=fps, start=3600.0)


def test_header_order_and_names():
    header = take(2, HeadYaw=np.zeros(2)).splitlines()[0].split(",")
    assert header[:4] == ["Timecode", "BlendShapeCount", "EyeBlinkLeft", "EyeLookDownLeft"]
    assert len(BLENDSHAPE_COLUMNS) == 52 and header[-1] == "HeadYaw"
    assert BLENDSHAPE_COLUMNS[ARKIT_BLENDSHAPES.index("browInnerUp")] == "BrowInnerUp"


def test_60fps_take_sampled_at_24fps_is_interpolated():
    # JawOpen ramps 0..1 over one second at 60 fps with a kink at 0.5 s.
    t = np.arange(61) / 60.0
    jaw = np.where(t < 0.5, t, 0.5 + 3 * (t - 0.5)).clip(0, 1)
    curves = parse_livelink(take(JawOpen=jaw), source="take.csv")
    assert curves["JawOpen"].end == pytest.approx(1.0)
    frames = np.arange(25) / 24.0
    got = curves["JawOpen"].evaluate(frames)
    # Linear between the two 60 fps samples around each 24 fps frame, never a held sample.
    expected = np.interp(frames, t, jaw)
    np.testing.assert_allclose(got, expected, atol=1e-6)
    frame = 7 / 24  # 0.2917 s, between samples 17 (0.2833) and 18 (0.3)
    assert got[7] == pytest.approx(frame, abs=1e-6)
    assert got[7] not in (jaw[17], jaw[18])


def test_columns_are_matched_by_name_not_position():
    text = take(3, MouthSmileLeft=np.array([0.1, 0.2, 0.3]), HeadYaw=np.array([1.0, 2.0, 3.0]))
    lines = [line.split(",") for line in text.splitlines()]
    order = list(range(len(lines[0])))
    order[2:] = order[2:][::-1]  # reverse every column after the first two
    shuffled = "\n".join(",".join(row[i] for i in order) for row in lines)
    curves = parse_livelink(shuffled)
    np.testing.assert_allclose(curves["MouthSmileLeft"].values, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(curves["HeadYaw"].values, [1.0, 2.0, 3.0])
    assert len(curves) == 52 + 1  # BlendShapeCount is dropped


def test_fps_is_inferred_from_frame_numbers():
    rows = ["Timecode,BlendShapeCount," + ",".join(BLENDSHAPE_COLUMNS)]
    zeros = ",".join(["0"] * 52)
    rows += [f"10:00:00:{f:02d}.{m:03d},52,{zeros}" for f, m in [(28, 0), (28, 500), (29, 0)]]
    curves = parse_livelink("\n".join(rows))
    np.testing.assert_allclose(curves["JawOpen"].times, [0, 0.5 / 30, 1 / 30])  # 30 fps
    sixty = parse_livelink("\n".join(rows[:2] + [rows[2].replace(":28.500", ":45.000")]))
    assert sixty["JawOpen"].end == pytest.approx(17 / 60)
    given = parse_livelink("\n".join(rows), fps=60)
    assert given["JawOpen"].end == pytest.approx(1 / 60)


def test_head_columns_optional():
    curves = parse_livelink(take(3))
    assert "HeadYaw" not in curves and len(curves) == 52


def _header_with(drop: str | None = None, add: str | None = None) -> str:
    names = [c for c in COLUMNS if c != drop] + ([add] if add else [])
    zeros = ",".join("0" if n not in ("Timecode", "BlendShapeCount") else
                     ("00:00:00:00.000" if n == "Timecode" else "52") for n in names)
    return ",".join(names) + "\n" + zeros + "\n"


@pytest.mark.parametrize("text, message", [
    (_header_with(drop="JawOpen"), "line 1: missing column\\(s\\): JawOpen"),
    (_header_with(drop="Timecode"), "missing column\\(s\\): Timecode"),
    (_header_with(add="JawOpn"), "unknown column\\(s\\): 'JawOpn'; did you mean 'JawOpen'"),
    (_header_with(add="JawOpen"), "column 64: 'JawOpen' appears twice"),
    ("", "is empty"),
    (_header_with().splitlines()[0], "no samples"),
])
def test_bad_headers_are_named(text, message):
    with pytest.raises(InputError, match=message):
        parse_livelink(text, source="take.csv")


def test_bad_rows_name_line_and_column():
    text = take(4, JawOpen=np.array([0, 0.1, 0.2, 0.3]))
    lines = text.splitlines()
    column = lines[0].split(",").index("JawOpen")
    cells = lines[3].split(",")
    cells[column] = "high"
    bad_value = "\n".join(lines[:3] + [",".join(cells)] + lines[4:])
    with pytest.raises(InputError, match=f"line 4, column {column + 1} \\(JawOpen\\): 'high'"):
        parse_livelink(bad_value, source="take.csv")
    swapped = "\n".join([lines[0], lines[1], lines[3], lines[2]])
    with pytest.raises(InputError, match="line 4: timecode 01:00:00:01.000 does not come after"):
        parse_livelink(swapped, source="take.csv")
    short = "\n".join(lines[:2] + [lines[2].rsplit(",", 1)[0]])
    with pytest.raises(InputError, match="line 3: 53 fields for 54 columns"):
        parse_livelink(short, source="take.csv")
    count = "\n".join(lines[:2] + [lines[2].replace(",52,", ",51,", 1)])
    with pytest.raises(InputError, match="line 3: BlendShapeCount is 51; expected 52"):
        parse_livelink(count, source="take.csv")
    timecode = "\n".join(lines[:2] + [lines[2].replace("01:00:00:01", "01:00:00:61", 1)])
    with pytest.raises(InputError, match="frame 61 does not exist at 60 fps"):
        parse_livelink(timecode, source="take.csv")


def test_read_through_dispatcher(tmp_path):
    path = tmp_path / "take.csv"
    path.write_text("\ufeff" + take(5, EyeBlinkLeft=np.linspace(0, 1, 5)))  # with a BOM
    # Five samples never reach frame 30, so only the fps given makes them 60 fps.
    curves = read_curves(path, fps=60)
    np.testing.assert_allclose(curves["EyeBlinkLeft"].evaluate(2 / 60), 0.5)
