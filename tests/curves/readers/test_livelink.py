"""Live Link Face takes as the app writes them: every layout variant, dropouts, timecode
rates, and named errors.

Fixtures are written out here as the app writes a take (the header line, the count, the
PascalCase names, ``13:13:04:31.652`` timecodes, ``TIMECODE,0`` rows), never with the
project's writer; expected values are the take's own samples at their timecode times,
worked out here from the timecode text and joined by straight lines.
"""

from __future__ import annotations

import numpy as np
import pytest

from facerig.curves.readers import read_curves
from facerig.curves.readers.livelink import format_livelink, parse_livelink
from facerig.errors import InputError

# The header of a current take, as the app writes it.
HEADER_61 = (
    "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,"
    "EyeLookUpLeft,EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,"
    "EyeLookOutRight,EyeLookUpRight,EyeSquintRight,EyeWideRight,JawForward,JawRight,JawLeft,"
    "JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,MouthLeft,MouthSmileLeft,"
    "MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,"
    "MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,"
    "MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,"
    "MouthUpperUpLeft,MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,"
    "BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,CheekSquintLeft,CheekSquintRight,"
    "NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,"
    "LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll"
)
ROTATIONS = HEADER_61.split(",")[-9:]
HEADER_52 = HEADER_61.rsplit(",TongueOut,", 1)[0] + ",TongueOut"
HEADER_51 = HEADER_52.removesuffix(",TongueOut")


def row(timecode: str, header: str = HEADER_61, count: int | None = None,
        **values: float) -> str:
    """One sample row: ``values`` by column name, 0 elsewhere, ten decimals as the app."""
    names = header.split(",")[2:]
    count = len(names) if count is None else count
    cells = [f"{values.pop(n, 0.0):.10f}" for n in names]
    assert not values, f"not in the header: {values}"
    return f"{timecode},{count}," + ",".join(cells)


def take(*rows: str, header: str = HEADER_61) -> str:
    return "\n".join([header, *rows]) + "\n"


def seconds(timecode: str, fps: float = 60.0) -> float:
    """Seconds of ``HH:MM:SS:FF.fff``, worked out from the text (no drop-frame)."""
    clock, _, fraction = timecode.partition(".")
    hours, minutes, secs, frame = (int(p) for p in clock.split(":"))
    return hours * 3600 + minutes * 60 + secs + (frame + float(f"0.{fraction or 0}")) / fps


# A current take: samples every other frame of 60 fps timecode, crossing a second.
TIMECODES = ["13:13:04:31.652", "13:13:04:33.652", "13:13:04:35.652", "13:13:04:57.652",
             "13:13:04:59.652", "13:13:05:01.652"]
JAW = [0.0123, 0.25, 0.5, 0.75, 0.6, 0.1]
PITCH = [-0.0381863005, -0.02, 0.0, 0.05, 0.1662450284, 0.12]


def current_take() -> str:
    return take(*(row(tc, JawOpen=j, HeadPitch=p) for tc, j, p in zip(TIMECODES, JAW, PITCH)))


def test_current_take_with_rotations():
    notes: list[str] = []
    curves = parse_livelink(current_take(), source="take.csv", report=notes.append)
    assert list(curves) == HEADER_61.split(",")[2:]           # 52 shapes, 9 rotations
    times = np.array([seconds(tc) for tc in TIMECODES]) - seconds(TIMECODES[0])
    np.testing.assert_allclose(curves["JawOpen"].times, times, atol=1e-9)
    assert times[1] == pytest.approx(2 / 60) and times[-1] == pytest.approx(30 / 60)
    np.testing.assert_allclose(curves["HeadPitch"].values, PITCH)  # kept as written
    frames = np.arange(13) / 24.0  # 24 fps reads between the samples, never holds one
    np.testing.assert_allclose(curves["JawOpen"].evaluate(frames), np.interp(frames, times, JAW),
                               atol=1e-9)
    np.testing.assert_allclose(curves["HeadPitch"].evaluate(frames),
                               np.interp(frames, times, PITCH), atol=1e-9)
    assert notes == ["take.csv: timecode at 60 fps (a frame number reaches 30; 59.94 fps "
                     "timecode reads the same: give the take's rate (--take-fps 59.94) if it "
                     "is that)"]


def test_sub_frame_fractions_are_kept():
    # The app's 59.94 Hz samples against 60 fps timecode: the fraction creeps .001 a row.
    stamps = ["11:54:29:19.804", "11:54:29:20.805", "11:54:29:21.806", "11:54:29:22.808"]
    values = [0.1, 0.3, 0.2, 0.4]
    text = take(*(row(tc, EyeBlinkLeft=v) for tc, v in zip(stamps, values)))
    curves = parse_livelink(text, fps=60.0)  # a sixteenth of a second: no frame reaches 30
    np.testing.assert_allclose(np.diff(curves["EyeBlinkLeft"].times),
                               np.array([1.001, 1.001, 1.002]) / 60, atol=1e-12)
    halfway = (seconds(stamps[2]) + seconds(stamps[3])) / 2 - seconds(stamps[0])
    assert curves["EyeBlinkLeft"].evaluate(halfway) == pytest.approx(0.3, abs=1e-9)


@pytest.mark.parametrize("header, count, names", [
    (HEADER_52, 52, 52),              # a writer that emits only the shapes
    (HEADER_51, 51, 51),              # ARKit's first 51 shapes: no TongueOut
    (HEADER_61, 52, 61),              # a full header counted as shapes only
    (HEADER_61.replace("BlendShapeCount", "BlendshapeCount"), 61, 61),  # as some exports spell it
])
def test_layout_variants(header, count, names):
    text = take(row("00:00:00:01.001", header, count, JawOpen=0.2),
                row("00:00:00:02.002", header, count, JawOpen=0.4), header=header)
    curves = parse_livelink(text, source="take.csv")
    assert len(curves) == names
    assert ("HeadYaw" in curves) == (names == 61) and ("TongueOut" in curves) == (names != 51)
    np.testing.assert_allclose(curves["JawOpen"].times, [0, 1.001 / 30])  # no frame >= 30
    np.testing.assert_allclose(curves["JawOpen"].values, [0.2, 0.4])


def test_columns_by_name_in_any_order_and_case():
    names = HEADER_61.split(",")
    order = [0, 1, *range(len(names) - 1, 1, -1)]    # every curve column reversed
    lines = current_take().splitlines()
    cells = [line.split(",") for line in lines]
    cells[0] = [c.lower() if i % 2 else c for i, c in enumerate(cells[0])]
    shuffled = "\n".join(",".join(fields[i] for i in order) for fields in cells)
    curves = parse_livelink(shuffled)
    np.testing.assert_allclose(curves["JawOpen"].values, JAW)
    np.testing.assert_allclose(curves["HeadPitch"].values, PITCH)
    assert list(curves)[0] == "RightEyeRoll"  # file order, the app's names


def test_unknown_columns_are_reported_not_fatal():
    header = HEADER_61 + ",HeadX,JawOpn"
    text = take(row("00:00:00:10.000", header, 61, JawOpen=0.5, HeadX=3.0, JawOpn=1.0),
                row("00:00:00:12.000", header, 61, JawOpen=0.7, HeadX=3.0, JawOpn=1.0),
                header=header)
    notes: list[str] = []
    curves = parse_livelink(text, source="take.csv", report=notes.append)
    assert "HeadX" not in curves and "JawOpn" not in curves and len(curves) == 61
    np.testing.assert_allclose(curves["JawOpen"].values, [0.5, 0.7])
    assert notes[0] == ("take.csv:1: ignoring column(s) that are not Live Link Face's: "
                        "'HeadX' (column 64; did you mean 'HeadYaw'?), 'JawOpn' (column 65; "
                        "did you mean 'JawOpen'?)")


# -- dropouts ------------------------------------------------------------------------------

DROPPED = take(
    row("09:59:59:58.000", JawOpen=0.4, BrowInnerUp=0.8),
    row("10:00:00:00.000", JawOpen=0.6, BrowInnerUp=0.8),
    "10:00:00:02.000,0",
    "10:00:00:04.000,0",
    "10:00:00:06.000,0",
    row("10:00:00:08.000", JawOpen=0.2, BrowInnerUp=0.7),
    row("10:00:00:10.000", JawOpen=0.3, BrowInnerUp=0.7),
    "10:00:00:12.000,0",
    row("10:00:00:14.000", JawOpen=0.5, BrowInnerUp=0.6),
)
KEPT = ["09:59:59:58.000", "10:00:00:00.000", "10:00:00:08.000", "10:00:00:10.000",
        "10:00:00:14.000"]
KEPT_JAW = [0.4, 0.6, 0.2, 0.3, 0.5]


def test_dropouts_are_skipped_and_reported_once():
    notes: list[str] = []
    curves = parse_livelink(DROPPED, source="take.csv", report=notes.append)
    times = np.array([seconds(tc) for tc in KEPT]) - seconds("09:59:59:58.000")
    np.testing.assert_allclose(curves["JawOpen"].times, times, atol=1e-9)
    np.testing.assert_allclose(curves["JawOpen"].values, KEPT_JAW)
    assert notes[1] == ("take.csv: 4 dropout row(s) (tracking lost, TIMECODE,0) skipped, in 2 "
                        "gap(s); the longest 0.133 s, lines 4-6; curves held across gaps "
                        "(gaps: hold)")
    assert len(notes) == 2


def test_gaps_hold_or_interpolate_and_never_read_zero():
    times = np.array([seconds(tc) for tc in KEPT]) - seconds("09:59:59:58.000")
    t = np.linspace(0, times[-1], 241)
    held = parse_livelink(DROPPED)["JawOpen"].evaluate(t)
    linear = parse_livelink(DROPPED, gaps="linear")["JawOpen"].evaluate(t)
    np.testing.assert_allclose(linear, np.interp(t, times, KEPT_JAW), atol=1e-9)
    # hold: inside a gap the last tracked value stays until the first sample after it
    last_before = np.array(KEPT_JAW)[np.searchsorted(times, t, side="right") - 1]
    in_gap = ((t > times[1]) & (t < times[2])) | ((t > times[3]) & (t < times[4]))
    np.testing.assert_allclose(held[in_gap], last_before[in_gap], atol=1e-12)
    np.testing.assert_allclose(held[~in_gap], linear[~in_gap], atol=1e-9)
    brow = parse_livelink(DROPPED)["BrowInnerUp"].evaluate(t)
    assert brow.min() >= 0.6 - 1e-12  # a dropout is never a zero sample: no flash


def test_dropouts_at_the_ends_and_full_width_dropout_rows():
    text = take("00:00:00:00.000,0", row("00:00:00:30.000", JawOpen=0.5),
                row("00:00:00:40.000", JawOpen=0.7), "00:00:00:50.000,0",
                row("00:00:00:55.000", HEADER_61, 0, JawOpen=0.9))   # count 0, full width
    notes: list[str] = []
    curves = parse_livelink(text, source="take.csv", report=notes.append)
    np.testing.assert_allclose(curves["JawOpen"].times, [0.5, 40 / 60])  # 0 at the first row
    np.testing.assert_allclose(curves["JawOpen"].values, [0.5, 0.7])
    assert "3 dropout row(s)" in notes[1] and "in 2 gap(s); the longest 0.500 s, lines 2-2" \
        in notes[1]


# -- timecode rates --------------------------------------------------------------------------

def test_rate_given_59_94_stretches_the_same_digits():
    curves = parse_livelink(current_take(), fps=60000 / 1001)
    times = np.array([seconds(tc) for tc in TIMECODES]) - seconds(TIMECODES[0])
    np.testing.assert_allclose(curves["JawOpen"].times, times * 1.001, atol=1e-9)


def test_drop_frame_timecode_counts_drop_frame():
    # 29.97 drop-frame: 00:00:59;29 is followed by 00:01:00;02 one frame later.
    stamps = ["00:00:59;28", "00:00:59;29", "00:01:00;02", "00:01:00;03"]
    notes: list[str] = []
    curves = parse_livelink(take(*(row(tc, JawOpen=i / 4) for i, tc in enumerate(stamps))),
                            source="take.csv", report=notes.append)
    np.testing.assert_allclose(curves["JawOpen"].times, np.arange(4) * 1001 / 30000, atol=1e-9)
    assert "timecode at 29.97 fps (drop-frame timecode (';')" in notes[0]
    sixty = ["00:00:59;58", "00:00:59;59", "00:01:00;04"]  # 59.94: four labels skipped
    curves = parse_livelink(take(*(row(tc) for tc in sixty)))
    np.testing.assert_allclose(curves["JawOpen"].times, np.arange(3) * 1001 / 60000, atol=1e-9)


def test_a_take_past_midnight_runs_on():
    curves = parse_livelink(take(row("23:59:59:59.000", JawOpen=0.2),
                                 row("00:00:00:01.000", JawOpen=0.4)))
    np.testing.assert_allclose(curves["JawOpen"].times, [0, 2 / 60], atol=1e-9)


# -- refusals name the file, the line and what was expected ---------------------------------

def _replace(text: str, line: int, new: str) -> str:
    lines = text.splitlines()
    lines[line - 1] = new
    return "\n".join(lines) + "\n"


def _cell(line: str, column: int, text: str) -> str:
    fields = line.split(",")
    fields[column - 1] = text
    return ",".join(fields)


@pytest.mark.parametrize("text, message", [
    (HEADER_61.replace(",JawOpen,", ",") + "\n" + "00:00:00:00.000,60" + ",0" * 60,
     "take.csv:1: missing column\\(s\\): JawOpen; a Live Link Face take has Timecode"),
    (HEADER_61.replace("Timecode,", "") + "\n", "take.csv:1: missing column\\(s\\): Timecode"),
    (HEADER_61 + ",jawopen\n", "take.csv:1:64: 'jawopen' appears twice \\(first in column 20\\)"),
    ("", "take.csv: is empty"),
    (HEADER_61 + "\n", "take.csv: has a header but no samples"),
    (take("00:00:00:00.000,0", "00:00:00:01.000,0"), "take.csv: every row is a dropout"),
    (_replace(current_take(), 3, row("13:13:04:33.652", count=47)),
     "take.csv:3:2: BlendShapeCount is 47; expected 61, 52, 51 \\(the header has 61 curve "
     "columns\\) or 0 on a dropout row"),
    (_replace(current_take(), 4, _cell(row("13:13:04:35.652"), 20, "high")),
     "take.csv:4:20: JawOpen 'high' is not a finite number"),
    (_replace(current_take(), 3, row("13:13:04:30.000")),
     "take.csv:3:1: timecode 13:13:04:30.000 does not come after 13:13:04:31.652 on the row "
     "before; rows must be in increasing time order"),
    (_replace(current_take(), 3, row("13:13:04:33.652").rsplit(",", 1)[0]),
     "take.csv:3: 62 fields; expected 63, one per column or TIMECODE,0 for a dropout"),
    (_replace(current_take(), 3, row("13:13:04:61.000")),
     "take.csv:3:1: timecode 13:13:04:61.000 names a frame that timecode at 60 fps does not "
     "have \\(frames run 0 to 59\\)"),
    (take(row("00:00:59;29"), row("00:01:00;00")),
     "take.csv:3:1: timecode 00:01:00;00 names a frame that drop-frame timecode at 29.97 fps "
     "does not have"),
    (take(row("00:00:59;29"), row("00:01:00:02")),
     "take.csv:3:1: timecode 00:01:00:02 mixes drop-frame"),
    (take(row("13:13:04")), "take.csv:2:1: timecode '13:13:04' is not HH:MM:SS:FF"),
])
def test_refusals_are_located(text, message):
    with pytest.raises(InputError, match=message):
        parse_livelink(text, source="take.csv")


def test_drop_frame_needs_an_ntsc_rate():
    with pytest.raises(InputError, match="take.csv:2:1: drop-frame timecode counts at 29.97 or "
                                         "59.94 fps, not 60"):
        parse_livelink(take(row("00:00:59;29")), source="take.csv", fps=60.0)


def test_unknown_gap_rule():
    with pytest.raises(InputError, match="gaps 'cubic': expected one of hold, linear"):
        parse_livelink(current_take(), gaps="cubic")


# -- the writer (tools/make_performances.py) and the dispatcher --------------------------

def test_writer_reads_back():
    t = np.arange(8) * 1001 / 60000
    jaw = np.linspace(0, 0.7, 8)
    text = format_livelink(t, {"JawOpen": jaw, "HeadYaw": -jaw}, fps=60, start=36000.0,
                           dropouts=[t[3] + 0.005])
    lines = text.splitlines()
    assert lines[0] == HEADER_61 and lines[1].startswith("10:00:00:00.000,61,")
    assert lines[2].startswith("10:00:00:01.001,61,") and lines[5] == "10:00:00:03.303,0"
    curves = parse_livelink(text, fps=60)
    np.testing.assert_allclose(curves["JawOpen"].times, t - t[0], atol=1e-6)
    np.testing.assert_allclose(curves["HeadYaw"].values, -jaw, atol=1e-10)
    shapes = format_livelink(t, {"JawOpen": jaw}, rotations=False).splitlines()
    assert shapes[0] == HEADER_52 and shapes[1].split(",")[1] == "52"
    with pytest.raises(InputError, match="unknown Live Link Face column.*HeadYaw"):
        format_livelink(t, {"HeadYaw": jaw}, rotations=False)


def test_read_through_the_dispatcher(tmp_path):
    path = tmp_path / "take.csv"
    path.write_text("\ufeff" + current_take())  # with a BOM
    notes: list[str] = []
    curves = read_curves(path, fps=24.0, take_fps=60000 / 1001, gaps="linear",
                         report=notes.append)
    assert curves["JawOpen"].end == pytest.approx(30 / 60 * 1.001)
    assert notes == [f"{path}: timecode at 59.94 fps (as given)"]
    with pytest.raises(InputError, match="the option animation does not apply to a Live Link"):
        read_curves(path, animation="take")


def long_take(count: int = 10_000) -> tuple[str, np.ndarray, np.ndarray]:
    """A take of ``count`` rows, more than are turned to numbers at a time, a dropout every
    997th row, with its sample times (from the timecode text) and JawOpen values."""
    rows, times, jaw = [], [], []
    for i in range(count):
        stamp = f"01:{i // 3600:02d}:{i // 60 % 60:02d}:{i % 60:02d}.000"
        if i % 997 == 500:
            rows.append(f"{stamp},0")
            continue
        value = (i * 7919 % 10007) / 10007
        rows.append(row(stamp, JawOpen=value))
        times.append(seconds(stamp) - 3600)
        jaw.append(round(value, 10))
    return take(*rows), np.array(times), np.array(jaw)


def test_a_long_take_is_read_sample_by_sample():
    text, times, jaw = long_take()
    curves = parse_livelink(text, source="take.csv", gaps="linear")
    curve = curves["JawOpen"]
    assert len(curve) == times.size == 10_000 - 10
    np.testing.assert_allclose(curve.times, times, atol=1e-9)
    np.testing.assert_array_equal(curve.values, jaw)
    assert not curves["JawLeft"].values.any()


@pytest.mark.parametrize("line, column", [(9000, 20), (4098, 63), (4097, 3)])
def test_a_bad_cell_of_a_long_take_is_named_at_its_line_and_column(line, column):
    text, _, _ = long_take()
    lines = text.splitlines()
    lines[line - 1] = _cell(lines[line - 1], column, "x1")
    with pytest.raises(InputError, match=f"^take.csv:{line}:{column}: .* 'x1' is not a "
                                         "finite number"):
        parse_livelink("\n".join(lines) + "\n", source="take.csv")


def test_the_first_faulty_row_is_the_one_named():
    text, _, _ = long_take()
    lines = text.splitlines()
    lines[5000] = _cell(lines[5000], 20, "x1")  # a bad number on line 5001 ...
    lines[5001] = lines[5001].rsplit(",", 1)[0]  # ... before a short row on line 5002
    with pytest.raises(InputError, match="^take.csv:5001:20: JawOpen 'x1'"):
        parse_livelink("\n".join(lines) + "\n", source="take.csv")
    del lines[5000]
    with pytest.raises(InputError, match="^take.csv:5001: 62 fields; expected 63"):
        parse_livelink("\n".join(lines) + "\n", source="take.csv")
