"""Frame rates, frame ranges and timecode against values worked by hand."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from facerig.errors import InputError
from facerig.curves.timing import (
    FRAME_RATES,
    format_timecode,
    parse_fps,
    parse_frame_range,
    dropped_frames,
    missing_frames,
    rate_name,
    split_timecode,
    timecode_base,
    timecode_seconds,
)


@pytest.mark.parametrize("text, fps", [
    ("film", 24.0), ("pal", 25.0), ("ntsc", 30.0), ("show", 48.0), ("ntscf", 60.0),
    ("game", 15.0), ("palf", 50.0), ("24", 24.0), ("25", 25.0), ("48", 48.0), ("60fps", 60.0),
    ("23.976", 24000 / 1001), ("23.976fps", 24000 / 1001), ("29.97", 30000 / 1001),
    (" NTSC ", 30.0), (23.976, 24000 / 1001), (30, 30.0), ("12.5", 12.5),
])
def test_parse_fps(text, fps):
    assert parse_fps(text) == fps


@pytest.mark.parametrize("text", ["fast", "", "-24", "0", "nan", "inf", "24 frames"])
def test_parse_fps_refuses(text):
    with pytest.raises(InputError, match="frame rate"):
        parse_fps(text)


def test_rate_names_invert_the_table():
    assert rate_name(24.0) == "film"
    assert rate_name(24000 / 1001) == "23.976fps"
    assert rate_name(31.0) is None
    assert all(parse_fps(rate_name(rate)) == rate for rate in FRAME_RATES.values())


@pytest.mark.parametrize("text, frames", [
    ("5", [5]),
    ("1001-1005", [1001, 1002, 1003, 1004, 1005]),
    ("1-10x3", [1, 4, 7, 10]),
    ("1-10,20-22", [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 20, 21, 22]),
    ("-2-1", [-2, -1, 0, 1]),
    (" 1 - 3 ", [1, 2, 3]),
])
def test_parse_frame_range(text, frames):
    result = parse_frame_range(text)
    assert result.dtype == np.int64
    assert result.tolist() == frames


def test_frame_range_lengths():
    assert parse_frame_range("1001-1240").size == 240
    assert parse_frame_range("1-100x2").tolist() == list(range(1, 101, 2))


@pytest.mark.parametrize("text, message", [
    ("10-1", "backwards"), ("1-10x0", "step 0"), ("a-b", "is not FRAME"), ("1-", "is not"),
    ("", "is not"), ("1,,2", "is not"), ("1.5", "is not"),
])
def test_frame_range_errors(text, message):
    with pytest.raises(InputError, match=message):
        parse_frame_range(text)


def seconds_of(text: str, fps: float) -> float:
    parts = split_timecode(text)
    return timecode_seconds(*parts[:5], fps, drop_frame=parts.drop_frame)


@pytest.mark.parametrize("text, fps, seconds", [
    ("00:00:00:00.000", 60, 0.0),
    ("00:00:01:30.000", 60, 1.5),
    ("01:02:03:12.500", 30, 3723 + 12.5 / 30),
    ("10:00:00:05", 24, 36000 + 5 / 24),
    ("13:13:04:31.652", 60, 13 * 3600 + 13 * 60 + 4 + 31.652 / 60),  # as the app writes it
    # 59.94 non-drop reads like 60: 60 labels a second, each 1001/60000 s long
    ("00:00:01:00", 60000 / 1001, 60 * 1001 / 60000),
    ("01:00:00:00", 60000 / 1001, 216000 * 1001 / 60000),
    # drop-frame: labels 0, 1 (29.97) or 0..3 (59.94) skipped each minute but every tenth
    ("00:00:59;29", 30000 / 1001, 1799 * 1001 / 30000),
    ("00:01:00;02", 30000 / 1001, 1800 * 1001 / 30000),       # the frame after 00:00:59;29
    ("00:10:00;00", 30000 / 1001, 17982 * 1001 / 30000),      # ten minutes: 9 x 2 dropped
    ("01:00:00;00", 30000 / 1001, 107892 * 1001 / 30000),     # an hour: 3599.9964 s
    ("01:00:00;00", 60000 / 1001, 215784 * 1001 / 60000),
    ("00:01:00;04.5", 60000 / 1001, (3600 + 0.5) * 1001 / 60000),
])
def test_timecode_seconds(text, fps, seconds):
    assert seconds_of(text, fps) == pytest.approx(seconds, abs=1e-9)


def test_drop_frame_keeps_to_the_clock():
    # Drop-frame exists so that timecode hours are wall-clock hours: 3.6 ms off per hour.
    assert seconds_of("01:00:00;00", 30000 / 1001) == pytest.approx(3600 - 0.0036, abs=1e-9)
    assert seconds_of("01:00:00:00", 30000 / 1001) == pytest.approx(3603.6, abs=1e-9)


def test_split_timecode_parts():
    assert split_timecode("13:13:04:31.652") == (13, 13, 4, 31, 0.652, False)
    assert split_timecode("00:01:00;02").drop_frame


def test_timecode_seconds_of_arrays():
    texts = ["00:00:00:00.000", "00:00:01:30.000", "01:02:03:12.500"]
    parts = np.array([split_timecode(t)[:5] for t in texts], dtype=np.float64)
    np.testing.assert_array_equal(timecode_seconds(*parts.T, 60.0),
                                  [seconds_of(t, 60.0) for t in texts])


def test_missing_frames():
    minutes, seconds, frames = np.array([[0, 0, 59], [1, 0, 0], [1, 0, 2], [10, 0, 0],
                                         [1, 1, 0], [1, 0, 3]]).T
    np.testing.assert_array_equal(missing_frames(minutes, seconds, frames, 30000 / 1001, True),
                                  [True, True, False, False, False, False])
    np.testing.assert_array_equal(missing_frames(minutes, seconds, frames, 60000 / 1001, True),
                                  [False, True, True, False, False, True])
    assert not missing_frames(minutes, seconds, frames, 60.0, False).any()
    assert missing_frames(np.array([0]), np.array([0]), np.array([30]), 30.0, False).all()


@pytest.mark.parametrize("fps, base", [(60, 60), (30, 30), (24, 24), (60000 / 1001, 60),
                                       (30000 / 1001, 30), (24000 / 1001, 24)])
def test_timecode_base(fps, base):
    assert timecode_base(fps) == base


@pytest.mark.parametrize("call, message", [
    (lambda: split_timecode("00:61:00:00"), "below 60"),
    (lambda: split_timecode("12:00:00"), "is not HH:MM:SS:FF"),
    (lambda: timecode_base(12.5), "12.5 fps has no timecode"),
    (lambda: dropped_frames(60.0), "drop-frame timecode counts at 29.97 or 59.94 fps, not 60"),
    (lambda: dropped_frames(24000 / 1001), "not 23.976"),
])
def test_timecode_errors(call, message):
    with pytest.raises(InputError, match=message):
        call()


@given(st.integers(0, 24 * 3600 * 60 - 1), st.sampled_from([30, 60]))
def test_timecode_round_trip(frame, fps):
    seconds = frame / 60.0  # at 30 fps every other one is a half frame, .500
    text = format_timecode(seconds, fps)
    assert seconds_of(text, fps) == pytest.approx(seconds, abs=1e-6)


@given(st.integers(0, 24 * 60 * 60 * 30), st.sampled_from([30000 / 1001, 60000 / 1001]))
def test_drop_frame_labels_count_every_frame_once(count, fps):
    # Label frame `count` by SMPTE's rule, worked independently: whole ten-minute blocks of
    # 17982 (29.97) frames, then minutes of 1798 after the first of 1800.
    base, drop = round(fps * 1.001), round(fps * 1.001) // 15
    block, per_minute = 600 * base - 9 * drop, 60 * base - drop
    tens, rest = divmod(count, block)
    if rest >= drop:
        rest += drop * ((rest - drop) // per_minute)
    labelled = count + 9 * drop * tens + (rest - count % block)
    hours, minutes, seconds, frame = (labelled // (3600 * base), labelled // (60 * base) % 60,
                                      labelled // base % 60, labelled % base)
    minutes_total = hours * 60 + minutes
    assert not (seconds == 0 and frame < drop and minutes_total % 10)  # never a skipped label
    assert timecode_seconds(hours, minutes, seconds, frame, 0.0, fps,
                            drop_frame=True) == pytest.approx(count / fps, abs=1e-6)


def test_rate_limits_keep_maya_units() -> None:
    from facerig.curves.timing import MAX_FPS, MIN_FPS

    assert parse_fps("hour") == MIN_FPS == 1 / 3600 and parse_fps("millisec") == 1000.0
    assert parse_fps(str(MAX_FPS)) == MAX_FPS
    for text in ("0.0002", "1000001", "1e-300"):
        with pytest.raises(InputError, match="outside the limits"):
            parse_fps(text)


def test_frame_range_limits_are_inclusive() -> None:
    from facerig.curves.timing import MAX_FRAME_NUMBER, MAX_FRAMES

    assert parse_frame_range(f"1-{MAX_FRAMES}").size == MAX_FRAMES
    assert parse_frame_range(f"{MAX_FRAME_NUMBER}").tolist() == [MAX_FRAME_NUMBER]
    assert parse_frame_range(f"1-{2 * MAX_FRAMES}x2").size == MAX_FRAMES
    with pytest.raises(InputError, match="1,000,001 frames or more"):
        parse_frame_range(f"0-{MAX_FRAMES}")
    with pytest.raises(InputError, match="1,000,000,000"):
        parse_frame_range(f"{MAX_FRAME_NUMBER + 1}")


def test_timecode_hours_wrap_at_midnight() -> None:
    assert format_timecode(86400.5, 60) == "00:00:00:30.000"
    with pytest.raises(InputError, match="hours must be below 24"):
        split_timecode("24:00:00:00")
