"""Time: frame rates by name or number, frame ranges, and Live Link Face timecode.

Rates follow Maya's time units (``game`` 15, ``film`` 24, ``pal`` 25, ``ntsc`` 30,
``show`` 48, ``palf`` 50, ``ntscf`` 60, and the clock units ``hour``, ``min``, ``sec``,
``millisec``) and the NTSC fractions, where ``23.976`` means exactly 24000/1001 (as
Maya's ``23.976fps`` unit does), not the rounded decimal. Frame ranges follow the habits
of the field (oiiotool, Nuke, render farms): ``1001-1240``, ``1-100x2``, ``5``,
``1-10,20-30``.
"""

from __future__ import annotations

import math
import re

import numpy as np

from facerig.errors import InputError

__all__ = [
    "FRAME_RATES",
    "parse_fps",
    "rate_name",
    "parse_frame_range",
    "split_timecode",
    "parse_timecode",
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
    return FRAME_RATES[f"{value:g}"] if f"{value:g}" in _NTSC else value


def rate_name(fps: float) -> str | None:
    """Maya's time-unit name for a frame rate (``film`` for 24), or None when it has none."""
    for name, rate in FRAME_RATES.items():
        if math.isclose(rate, fps, rel_tol=1e-9):
            return name if not name[0].isdigit() else f"{name}fps"
    return None


_RANGE_ITEM = re.compile(r"^(-?\d+)(?:-(-?\d+)(?:x(\d+))?)?$")


def parse_frame_range(text: str) -> np.ndarray:
    """Integer frames of ``1001-1240``, ``1-100x2`` (every second frame), ``5``, ``1-10,20-30``.

    Items are comma-separated and kept in the order given; each range includes both ends
    (``1-100x2`` is 1, 3, ..., 99). A range must not run backwards and a step must be >= 1.
    """
    frames: list[np.ndarray] = []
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
        frames.append(np.arange(first, last + 1, step, dtype=np.int64))
    return np.concatenate(frames)


_TIMECODE = re.compile(r"^(\d+):(\d{1,2}):(\d{1,2})[:;](\d+)(?:\.(\d+))?$")


def split_timecode(text: str) -> tuple[int, int, int, int, float]:
    """Hours, minutes, seconds, frame and fraction of a frame of ``HH:MM:SS:FF[.mmm]``."""
    match = _TIMECODE.match(str(text).strip())
    if match is None:
        raise InputError(f"timecode {text!r} is not HH:MM:SS:FF or HH:MM:SS:FF.mmm")
    hours, minutes, seconds, frame = (int(g) for g in match.groups()[:4])
    if minutes >= 60 or seconds >= 60:
        raise InputError(f"timecode {text!r}: minutes and seconds must be below 60")
    fraction = float(f"0.{match.group(5)}") if match.group(5) else 0.0
    return hours, minutes, seconds, frame, fraction


def parse_timecode(text: str, fps: float) -> float:
    """Seconds of ``HH:MM:SS:FF`` or Live Link Face's ``HH:MM:SS:FF.mmm`` at ``fps``.

    The digits after the dot are a fraction of a frame (Live Link Face writes a 60 Hz take
    against 30 fps timecode as ``...:12.500``). Frames count without drop-frame skipping.
    """
    hours, minutes, seconds, frame, fraction = split_timecode(text)
    if frame >= fps:
        raise InputError(f"timecode {text!r}: frame {frame} does not exist at {fps:g} fps")
    return timecode_seconds(hours, minutes, seconds, frame, fraction, fps)


def timecode_seconds(hours: float | np.ndarray, minutes: float | np.ndarray,
                     seconds: float | np.ndarray, frame: float | np.ndarray,
                     fraction: float | np.ndarray, fps: float) -> float | np.ndarray:
    """Seconds of the parts :func:`split_timecode` gives, at ``fps`` (numbers or arrays).

    No drop-frame skipping; the parts are not checked (see :func:`parse_timecode`).
    """
    return hours * 3600.0 + minutes * 60.0 + seconds + (frame + fraction) / fps


def format_timecode(seconds: float, fps: float) -> str:
    """``HH:MM:SS:FF.mmm`` of ``seconds`` at a whole ``fps`` (inverse of :func:`parse_timecode`)."""
    if not float(fps).is_integer() or fps <= 0:
        raise InputError(f"timecode counts whole frames per second; {fps:g} fps is not whole")
    if not math.isfinite(seconds) or seconds < 0:
        raise InputError(f"cannot write {seconds} s as a timecode; expected >= 0")
    frames, fraction = divmod(round(seconds * fps * 1000.0), 1000)
    whole_seconds, frame = divmod(frames, int(fps))
    minutes, second = divmod(whole_seconds, 60)
    hour, minute = divmod(minutes, 60)
    return f"{hour:02d}:{minute:02d}:{second:02d}:{frame:02d}.{fraction:03d}"
