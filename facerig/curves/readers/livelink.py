"""Live Link Face CSV captures (Epic Games' iOS app): parse and write.

A take is one row per sample: ``Timecode,BlendShapeCount,EyeBlinkLeft,...`` with ARKit's
52 blendshapes in PascalCase, then head and eye rotations (``HeadYaw`` ... ``RightEyeRoll``).
The timecode is ``HH:MM:SS:FF.mmm``, frames at the take's timecode rate (60 or 30) and a
fraction of a frame after the dot. Columns are found by name, never by position; the 52
blendshapes and the timecode must all be there, the head and eye columns may be absent
(older versions of the app), ``BlendShapeCount`` is checked and dropped, and any other
column is an error. Samples become curves with linear tangents, so a take sampled at
another rate is interpolated between its samples, not dropped or held. Times start at 0
on the first row.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Mapping, Sequence

import numpy as np

from facerig.curves.curve import Curve
from facerig.errors import InputError, did_you_mean
from facerig.curves.names import ARKIT_BLENDSHAPES, livelink_name
from facerig.curves.timing import format_timecode, split_timecode, timecode_seconds

__all__ = ["BLENDSHAPE_COLUMNS", "HEAD_COLUMNS", "COLUMNS", "parse_livelink", "format_livelink"]

#: The 52 blendshape columns, in ARKit's order.
BLENDSHAPE_COLUMNS: tuple[str, ...] = tuple(livelink_name(n) for n in ARKIT_BLENDSHAPES)
#: Head and eye rotation columns (radians as the app writes them; kept as written).
HEAD_COLUMNS: tuple[str, ...] = (
    "HeadYaw", "HeadPitch", "HeadRoll",
    "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll",
    "RightEyeYaw", "RightEyePitch", "RightEyeRoll",
)
#: Every column of a take, in the order the app writes them.
COLUMNS: tuple[str, ...] = ("Timecode", "BlendShapeCount", *BLENDSHAPE_COLUMNS, *HEAD_COLUMNS)


def _check_header(header: list[str], source: str) -> None:
    seen: set[str] = set()
    for column, name in enumerate(header, start=1):
        if name in seen:
            raise InputError(f"{source}: line 1, column {column}: {name!r} appears twice")
        seen.add(name)
    unknown = [n for n in header if n not in COLUMNS]
    if unknown:
        hints = "; ".join(f"{n!r}{did_you_mean(n, COLUMNS)}" for n in unknown)
        raise InputError(f"{source}: line 1: unknown column(s): {hints}; a Live Link Face "
                         "take has Timecode, BlendShapeCount, the 52 ARKit blendshapes and "
                         "head/eye rotations")
    missing = [n for n in ("Timecode", *BLENDSHAPE_COLUMNS) if n not in seen]
    if missing:
        raise InputError(f"{source}: line 1: missing column(s): {', '.join(missing)}")


def _table(rows: list[tuple[int, list[str]]], header: list[str],
           source: str) -> np.ndarray:
    """The numeric columns (all but Timecode) as float64, naming the first bad cell."""
    numeric = [i for i, n in enumerate(header) if n != "Timecode"]
    cells = [[fields[i] for i in numeric] for _, fields in rows]
    try:
        table = np.array(cells, dtype=np.float64).reshape(len(rows), len(numeric))
    except ValueError:
        table = None
    if table is None or not np.all(np.isfinite(table)):
        for line, fields in rows:
            for i in numeric:
                try:
                    ok = np.isfinite(float(fields[i]))
                except ValueError:
                    ok = False
                if not ok:
                    raise InputError(f"{source}: line {line}, column {i + 1} ({header[i]}): "
                                     f"{fields[i]!r} is not a finite number")
    assert table is not None
    return table


def _seconds(rows: list[tuple[int, list[str]]], column: int, fps: float | None,
             source: str) -> np.ndarray:
    """Seconds from the first row; the timecode rate is ``fps``, else found from the frames."""
    parts = []
    for line, fields in rows:
        try:
            parts.append(split_timecode(fields[column]))
        except InputError as exc:
            raise InputError(f"{source}: line {line}, column {column + 1} (Timecode): "
                             f"{exc}") from None
    stamps = np.array(parts, dtype=np.float64).reshape(-1, 5)
    rate = fps if fps is not None else (60.0 if stamps[:, 3].max() >= 30 else 30.0)
    late = np.flatnonzero(stamps[:, 3] >= rate)
    if late.size:
        line = rows[late[0]][0]
        raise InputError(f"{source}: line {line}: timecode frame {stamps[late[0], 3]:.0f} "
                         f"does not exist at {rate:g} fps")
    seconds = timecode_seconds(*stamps.T, rate)
    late = np.flatnonzero(np.diff(seconds) <= 0)
    if late.size:
        (line, fields), (_, before) = rows[late[0] + 1], rows[late[0]]
        raise InputError(f"{source}: line {line}: timecode {fields[column]} does not come "
                         f"after {before[column]} on the line before; samples must be in "
                         "increasing time order")
    return seconds - seconds[0]


def parse_livelink(data: bytes | str, *, source: str | os.PathLike = "<csv>",
                   fps: float | None = None) -> dict[str, Curve]:
    """Curves of a Live Link Face take, keyed by column (``EyeBlinkLeft``, ``HeadYaw``).

    ``fps`` is the timecode rate; when not given it is 60 if any frame number reaches 30,
    else 30. Errors name the file, line and column.
    """
    source = str(source)
    text = data.decode("utf-8-sig", errors="replace") if isinstance(data, bytes) else data
    records = [(n, [f.strip() for f in r]) for n, r in
               enumerate(csv.reader(io.StringIO(text)), start=1) if any(f.strip() for f in r)]
    if not records:
        raise InputError(f"{source}: is empty; expected a Live Link Face CSV header")
    (_, header), rows = records[0], records[1:]
    _check_header(header, source)
    if not rows:
        raise InputError(f"{source}: has a header but no samples")
    for line, fields in rows:
        if len(fields) != len(header):
            raise InputError(f"{source}: line {line}: {len(fields)} fields for "
                             f"{len(header)} columns")
    seconds = _seconds(rows, header.index("Timecode"), fps, source)
    table = _table(rows, header, source)
    names = [n for n in header if n != "Timecode"]
    if "BlendShapeCount" in names:
        counts = table[:, names.index("BlendShapeCount")]
        bad = np.flatnonzero(counts != len(BLENDSHAPE_COLUMNS))
        if bad.size:
            raise InputError(f"{source}: line {rows[bad[0]][0]}: BlendShapeCount is "
                             f"{counts[bad[0]]:g}; expected {len(BLENDSHAPE_COLUMNS)}")
    curves: dict[str, Curve] = {}
    for index, name in enumerate(names):
        if name == "BlendShapeCount":
            continue
        curves[name] = Curve(seconds, table[:, index], in_types="linear",
                             out_types="linear", name=f"{source}: {name}")
    return curves


def format_livelink(seconds: Sequence[float] | np.ndarray, columns: Mapping[str, np.ndarray],
                    *, fps: float = 60.0, start: float = 0.0) -> str:
    """A Live Link Face CSV of samples at ``seconds`` (timecode ``start + seconds`` at ``fps``).

    ``columns`` maps column names to per-sample values; blendshapes not given are 0 and
    head/eye columns not given are left out.
    """
    seconds = np.asarray(seconds, dtype=np.float64)
    unknown = [n for n in columns if n not in COLUMNS[2:]]
    if unknown:
        raise InputError(f"unknown Live Link Face column(s): {', '.join(unknown)}")
    names = [*BLENDSHAPE_COLUMNS, *(n for n in HEAD_COLUMNS if n in columns)]
    values = np.zeros((seconds.size, len(names)))
    for i, name in enumerate(names):
        if name in columns:
            values[:, i] = np.broadcast_to(np.asarray(columns[name], np.float64), seconds.shape)
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["Timecode", "BlendShapeCount", *names])
    for t, row in zip(seconds, values):
        writer.writerow([format_timecode(start + t, fps), len(BLENDSHAPE_COLUMNS),
                         *(f"{v:.6g}" for v in row)])
    return out.getvalue()
