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
    parse_timecode,
    rate_name,
    split_timecode,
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


@pytest.mark.parametrize("text, fps, seconds", [
    ("00:00:00:00.000", 60, 0.0),
    ("00:00:01:30.000", 60, 1.5),
    ("01:02:03:12.500", 30, 3723 + 12.5 / 30),
    ("10:00:00:05", 24, 36000 + 5 / 24),
])
def test_parse_timecode(text, fps, seconds):
    assert parse_timecode(text, fps) == pytest.approx(seconds, abs=1e-12)


def test_timecode_seconds_of_arrays():
    texts = ["00:00:00:00.000", "00:00:01:30.000", "01:02:03:12.500"]
    parts = np.array([split_timecode(t) for t in texts], dtype=np.float64)
    np.testing.assert_array_equal(timecode_seconds(*parts.T, 60.0),
                                  [parse_timecode(t, 60.0) for t in texts])


@pytest.mark.parametrize("text, fps, message", [
    ("00:00:00:30.000", 30, "frame 30 does not exist"),
    ("00:61:00:00", 30, "below 60"),
    ("12:00:00", 30, "is not HH:MM:SS:FF"),
])
def test_timecode_errors(text, fps, message):
    with pytest.raises(InputError, match=message):
        parse_timecode(text, fps)


@given(st.integers(0, 24 * 3600 * 60 - 1), st.sampled_from([30, 60]))
def test_timecode_round_trip(frame, fps):
    seconds = frame / 60.0  # at 30 fps every other one is a half frame, .500
    text = format_timecode(seconds, fps)
    assert parse_timecode(text, fps) == pytest.approx(seconds, abs=1e-6)
