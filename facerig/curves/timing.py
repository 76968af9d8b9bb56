"""Time: frame rates by name or number, frame ranges, and SMPTE / Live Link Face timecode.

Rates follow Maya's time units (``game`` 15, ``film`` 24, ``pal`` 25, ``ntsc`` 30,
``show`` 48, ``palf`` 50, ``ntscf`` 60, and the clock units ``hour``, ``min``, ``sec``,
``millisec``) and the NTSC fractions, where ``23.976`` means exactly 24000/1001 (as
Maya's ``23.976fps`` unit does), not the rounded decimal. Frame ranges follow the habits
of the field (oiiotool, Nuke, render farms): ``1001-1240``, ``1-100x2``, ``5``,
``1-10,20-30``.

A frame range holds at most :data:`MAX_FRAMES` frames, each numbered within
±:data:`MAX_FRAME_NUMBER`; rates lie between :data:`MIN_FPS` and :data:`MAX_FPS`. No real
shot comes near these; past them the error names the limit.
"""

from __future__ import annotations

import math
import re
from typing import NamedTuple

import numpy as np

from facerig.errors import InputError

__all__ = [
    "FRAME_RATES",
    "MAX_FRAMES",
    "MAX_FRAME_NUMBER",
    "MIN_FPS",
    "MAX_FPS",
    "parse_fps",
    "rate_name",
    "parse_frame_range",
    "Timecode",
    "split_timecode",
    "timecode_base",
    "dropped_frames",
    "missing_frames",
    "timecode_seconds",
    "format_timecode",
]

#: Frame rates by name, in frames per second. Names are Maya's time units where it has one.
FRAME_RATES: dict[str, float] = {
    "game": 15.0,
    "film": 24.0,
    "pal": 25.0,
    "ntsc": 30.0,
    "show": 48.0,
    "palf": 50.0,
    "ntscf": 60.0,
    "23.976": 24000 / 1001,
    "29.97": 30000 / 1001,
    "47.952": 48000 / 1001,
    "59.94": 60000 / 1001,
    "hour": 1 / 3600,
    "min": 1 / 60,
    "sec": 1.0,
    "millisec": 1000.0,
}

#: The most frames one range (or one curve file's span) may hold: 11.6 hours at 24 fps.
MAX_FRAMES = 1_000_000
#: The largest frame number, either sign.
MAX_FRAME_NUMBER = 1_000_000_000
#: The slowest rate (one frame an hour is Maya's ``hour`` unit) and the fastest.
MIN_FPS = 1 / 3600
MAX_FPS = 1e6

_FPS_SUFFIX = re.compile(r"\s*fps$", re.IGNORECASE)
_NTSC = tuple(name for name in FRAME_RATES if name[0].isdigit())  # the rates named by decimals


def parse_fps(text: str | float) -> float:
    """Frames per second from a name (``film``, ``ntscf``), ``24``, ``23.976`` or ``60fps``.

    NTSC decimals (23.976, 29.97, 47.952, 59.94) map to their exact fractions.
    """
    if isinstance(text, str):
        key = _FPS_SUFFIX.sub("", text.strip().lower())
        if key in FRAME_RATES:
            return FRAME_RATES[key]
        try:
            value = float(key)
        except ValueError:
            names = ", ".join(FRAME_RATES)
            raise InputError(
                f"frame rate {text!r} is neither a number nor one of: {names}"
            ) from None
    else:
        value = float(text)
    if not math.isfinite(value) or value <= 0:
        raise InputError(f"frame rate {text!r} must be a positive number of frames per second")
    if not MIN_FPS * (1 - 1e-12) <= value <= MAX_FPS:
        raise InputError(f"frame rate {text!r} is outside the limits of {MIN_FPS:.6g} (one "
                         f"frame an hour) to {MAX_FPS:g} frames per second")
    return FRAME_RATES[f"{value:g}"] if f"{value:g}" in _NTSC else value


def rate_name(fps: float) -> str | None:
    """Maya's time-unit name for a frame rate (``film`` for 24), or None when it has none."""
    for name, rate in FRAME_RATES.items():
        if math.isclose(rate, fps, rel_tol=1e-9):
            return name if not name[0].isdigit() else f"{name}fps"
    return None


_RANGE_ITEM = re.compile(r"^(-?\d{1,20})(?:-(-?\d{1,20})(?:x(\d{1,20}))?)?$")


def parse_frame_range(text: str) -> np.ndarray:
    """Integer frames of ``1001-1240``, ``1-100x2`` (every second frame), ``5``, ``1-10,20-30``.

    Items are comma-separated and kept in the order given; each range includes both ends
    (``1-100x2`` is 1, 3, ..., 99). A range must not run backwards and a step must be >= 1;
    frame numbers stay within ±:data:`MAX_FRAME_NUMBER` and the frames, all items together,
    number at most :data:`MAX_FRAMES` (counted before any is made).
    """
    spans: list[tuple[int, int, int]] = []
    total = 0
    items = [item.strip() for item in str(text).split(",")]
    for item in items:
        match = _RANGE_ITEM.match(item.replace(" ", ""))
        if match is None:
            raise InputError(
                f"frame range {text!r}: {item!r} is not FRAME, FIRST-LAST or FIRST-LASTxSTEP"
            )
        first = int(match.group(1))
        last = int(match.group(2)) if match.group(2) is not None else first
        step = int(match.group(3)) if match.group(3) is not None else 1
        if last < first:
            raise InputError(f"frame range {text!r}: {item!r} runs backwards ({first} > {last})")
        if step < 1:
            raise InputError(f"frame range {text!r}: {item!r} has step {step}; expected >= 1")
        if max(abs(first), abs(last)) > MAX_FRAME_NUMBER:
            raise InputError(f"frame range {text!r}: {item!r} numbers a frame past the limit "
                             f"of ±{MAX_FRAME_NUMBER:,}")
        total += (last - first) // step + 1
        if total > MAX_FRAMES:
            raise InputError(f"frame range {text!r} holds {total:,} frames or more, past the "
                             f"limit of {MAX_FRAMES:,} frames")
        spans.append((first, last, min(step, last - first + 1)))
    return np.concatenate([np.arange(first, last + 1, step, dtype=np.int64)
                           for first, last, step in spans])


_TIMECODE = re.compile(r"^(\d{1,2}):(\d{1,2}):(\d{1,2})([:;])(\d{1,3})(?:\.(\d{1,12}))?$")


class Timecode(NamedTuple):
    """The parts of ``HH:MM:SS:FF[.fff]``; ``drop_frame`` when the frames follow a ``;``."""

    hours: int
    minutes: int
    seconds: int
    frame: int
    fraction: float
    drop_frame: bool


def split_timecode(text: str) -> Timecode:
    """Hours, minutes, seconds, frame, fraction of a frame and drop-frame flag of a timecode.

    SMPTE timecode runs from ``00:00:00:00`` to ``23:59:59:FF``, with at most three digits
    of frame and twelve of fraction.

    ``HH:MM:SS:FF`` counts every frame; ``HH:MM:SS;FF`` is SMPTE drop-frame; the digits
    after a dot are a fraction of a frame (Live Link Face's ``13:13:04:31.652``).
    """
    match = _TIMECODE.match(str(text).strip())
    if match is None:
        shown = text if len(str(text)) <= 40 else f"{str(text)[:40]}..."
        raise InputError(f"timecode {shown!r} is not HH:MM:SS:FF, HH:MM:SS;FF (drop-frame) "
                         "or HH:MM:SS:FF.fff")
    hours, minutes, seconds = (int(g) for g in match.groups()[:3])
    if hours >= 24 or minutes >= 60 or seconds >= 60:
        raise InputError(f"timecode {text!r}: hours must be below 24, minutes and seconds "
                         "below 60")
    fraction = float(f"0.{match.group(6)}") if match.group(6) else 0.0
    return Timecode(hours, minutes, seconds, int(match.group(5)), fraction,
                    match.group(4) == ";")


def timecode_base(fps: float) -> int:
    """Frames per timecode second at ``fps``: the rate itself, or 30 for 29.97, 60 for 59.94.

    NTSC rates (``N * 1000 / 1001``) are labelled with the digits of ``N``; any other rate
    that is not whole has no timecode.
    """
    for base in (fps, fps * 1.001):
        if base > 0 and abs(base - round(base)) < 1e-6:
            return int(round(base))
    raise InputError(f"{fps:g} fps has no timecode: expected a whole rate (24, 25, 30, 60) "
                     "or an NTSC one (23.976, 29.97, 59.94)")


def dropped_frames(fps: float) -> int:
    """Frame labels SMPTE drop-frame skips each minute but every tenth: 2 at 29.97, 4 at 59.94."""
    base = timecode_base(fps)
    if base % 30 or math.isclose(fps, base):
        raise InputError(f"drop-frame timecode counts at 29.97 or 59.94 fps, not {fps:g}")
    return base // 15


def missing_frames(minutes: np.ndarray, seconds: np.ndarray, frame: np.ndarray, fps: float,
                   drop_frame: bool) -> np.ndarray:
    """True where a frame label does not exist at ``fps``: past the last frame of a second,
    or one that drop-frame skips (frames 0, 1 of each minute but every tenth, at 29.97)."""
    missing = np.asarray(frame) >= timecode_base(fps)
    if drop_frame:
        skipped = (np.asarray(seconds) == 0) & (np.asarray(minutes) % 10 != 0)
        missing = missing | (skipped & (np.asarray(frame) < dropped_frames(fps)))
    return missing


def timecode_seconds(hours: float | np.ndarray, minutes: float | np.ndarray,
                     seconds: float | np.ndarray, frame: float | np.ndarray,
                     fraction: float | np.ndarray, fps: float, *,
                     drop_frame: bool = False) -> float | np.ndarray:
    """Seconds since ``00:00:00:00`` of the parts :func:`split_timecode` gives (numbers or
    arrays), at ``fps``.

    Frames are counted with :func:`timecode_base` labels per second (60 at 59.94 fps, whose
    timecode reads like 60's), less the labels drop-frame skips, then divided by ``fps``:
    an hour of 59.94 drop-frame timecode is 215784 frames, 3599.9964 s. The parts are not
    checked (see :func:`missing_frames`).
    """
    base = timecode_base(fps)
    total_minutes = hours * 60 + minutes
    count = (total_minutes * 60 + seconds) * base + frame
    if drop_frame:
        count = count - dropped_frames(fps) * (total_minutes - total_minutes // 10)
    return (count + fraction) / fps


def format_timecode(seconds: float, fps: float) -> str:
    """``HH:MM:SS:FF.fff`` of ``seconds`` at a whole ``fps``, as Live Link Face writes it
    (past midnight the hours start again at 00)."""
    if not float(fps).is_integer() or fps <= 0:
        raise InputError(f"timecode counts whole frames per second; {fps:g} fps is not whole")
    if not math.isfinite(seconds) or seconds < 0:
        raise InputError(f"cannot write {seconds} s as a timecode; expected >= 0")
    frames, fraction = divmod(round(seconds * fps * 1000.0), 1000)
    whole_seconds, frame = divmod(frames, int(fps))
    minutes, second = divmod(whole_seconds, 60)
    hour, minute = divmod(minutes, 60)
    return f"{hour % 24:02d}:{minute:02d}:{second:02d}:{frame:02d}.{fraction:03d}"
