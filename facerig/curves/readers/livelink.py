"""Live Link Face CSV takes (Epic Games' iOS app), as the app writes them: parse and write.

A take is a header line, then one row per sample (measured on the app's own exports)::

    Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,HeadPitch,...,RightEyeRoll
    13:13:04:31.652,61,0.0182390027,...
    13:13:04:33.652,0

* Columns are found by name, in any order and any case (exports spell the count column
  ``BlendShapeCount`` and ``BlendshapeCount``). ``Timecode`` and ARKit's blendshapes in
  PascalCase are required, except ``TongueOut``, which takes of ARKit's first 51 shapes
  lack; each of the nine head and eye rotations (:data:`ROTATION_COLUMNS`) may be absent.
  A column of none of these names is reported and ignored.
* ``BlendShapeCount`` is 61 on current takes (52 blendshapes and 9 rotations), 52 where
  only the shapes are written, 51 on old takes; a count equal to the number of curve
  columns is accepted too. A row whose count is 0 is a dropout: tracking was lost and the
  app wrote only ``TIMECODE,0``.
* A dropout row is never a sample (a wrinkle must not flash off and on across a gap).
  Dropouts are reported once (how many, the longest gap), and the curves cross a gap by
  :data:`GAP_RULES`: ``hold`` (the default) keeps the last tracked values until tracking
  returns, as a live Live Link stream shows them; ``linear`` runs straight from the last
  sample before the gap to the first after it.
* The timecode is ``HH:MM:SS:FF.fff``: frames at the take's timecode rate and a fraction
  of a frame after the dot; samples may fall on every frame, every other frame or between
  frames (the app's 59.94 Hz samples against 60 fps timecode advance ``.001`` a row). The
  rate is the ``fps`` given; else, for drop-frame timecode (``;``), 59.94 if any frame
  number reaches 30 and 29.97 if none does; else 60 if any frame number reaches 30 and 30
  if none does. 59.94 and 29.97 non-drop timecode reads like 60 and 30: only a given rate
  tells them apart. The rate used is reported.
* Times start at 0 on the first row (a dropout row included) and run on past midnight.
  Samples become curves with linear tangents, so a take read at another frame rate is
  interpolated between its samples, never held or dropped.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from facerig.curves.curve import MAX_FILE_KEYS, MAX_KEYS, Curve, CurveError
from facerig.curves.names import ARKIT_BLENDSHAPES, ROTATIONS, livelink_name
from facerig.curves.timing import (
    format_timecode,
    missing_frames,
    split_timecode,
    timecode_base,
    timecode_seconds,
)
from facerig.errors import InputError, did_you_mean, located

__all__ = ["BLENDSHAPE_COLUMNS", "ROTATION_COLUMNS", "COLUMNS", "COUNTS", "GAP_RULES",
           "MAX_LINE", "parse_livelink", "format_livelink"]

#: The 52 blendshape columns, in ARKit's order.
BLENDSHAPE_COLUMNS: tuple[str, ...] = tuple(livelink_name(n) for n in ARKIT_BLENDSHAPES)
#: Head and eye rotation columns, normalised -1..1 as the app writes them; kept as written.
ROTATION_COLUMNS: tuple[str, ...] = ROTATIONS
#: Every column of a current take, in the order the app writes them.
COLUMNS: tuple[str, ...] = ("Timecode", "BlendShapeCount", *BLENDSHAPE_COLUMNS,
                            *ROTATION_COLUMNS)
#: The BlendShapeCount values takes are known to carry: current, shapes only, old.
COUNTS: tuple[int, ...] = (61, 52, 51)
#: How curves cross a dropout gap.
GAP_RULES: tuple[str, ...] = ("hold", "linear")

_OPTIONAL = {"BlendShapeCount", "TongueOut", *ROTATION_COLUMNS}
_BY_KEY = {name.lower(): name for name in COLUMNS}
_SECONDS_PER_DAY = 86400.0
_SHOWN = 10  # unknown columns named in the report; the rest are counted
#: The longest line read, in characters; a take's rows are about 800.
MAX_LINE = 65536
_CHUNK = 4096  # rows turned from strings to numbers at a time

Report = Callable[[str], None]


@dataclass(frozen=True)
class _Header:
    timecode: int                # index of the Timecode column
    count: int | None            # index of BlendShapeCount, when there is one
    curves: dict[str, int]       # curve name -> column index, in file order
    width: int                   # number of columns


def _read_header(names: list[str], source: str, report: Report | None) -> _Header:
    found: dict[str, int] = {}
    unknown: list[tuple[str, int]] = []
    for index, name in enumerate(names):
        known = _BY_KEY.get(name.lower())
        if known is None:
            unknown.append((name, index))
        elif known in found:
            raise InputError(f"{located(source, 1, index + 1)}: {name!r} appears twice "
                             f"(first in column {found[known] + 1})")
        else:
            found[known] = index
    missing = [n for n in COLUMNS if n not in found and n not in _OPTIONAL]
    if missing:
        raise InputError(f"{located(source, 1)}: missing column(s): {', '.join(missing)}; a "
                         "Live Link Face take has Timecode, BlendShapeCount, the 52 ARKit "
                         "blendshapes and, optionally, the 9 head and eye rotations")
    if unknown and report is not None:
        shown = [f"{name!r} (column {index + 1}{did_you_mean(name, COLUMNS)})"
                 for name, index in unknown[:_SHOWN]]
        more = f" and {len(unknown) - _SHOWN} more" if len(unknown) > _SHOWN else ""
        report(f"{located(source, 1)}: ignoring column(s) that are not Live Link Face's: "
               f"{', '.join(shown)}{more}")
    curves = {name: index for name, index in sorted(found.items(), key=lambda item: item[1])
              if name not in ("Timecode", "BlendShapeCount")}
    return _Header(found["Timecode"], found.get("BlendShapeCount"), curves, len(names))


def _lines(text: str, source: str) -> Iterator[str]:
    """The lines of ``text`` (each ended by its ``\\n``) for the CSV reader, one at a time,
    each at most :data:`MAX_LINE` long."""
    start, number = 0, 1
    while start < len(text):
        end = text.find("\n", start) + 1 or len(text)
        if end - start > MAX_LINE:
            raise InputError(f"{located(source, number)}: a line of {end - start:,} "
                             f"characters, past the limit of {MAX_LINE:,}")
        yield text[start:end]
        start, number = end, number + 1


def _records(text: str, source: str) -> Iterator[tuple[int, list[str]]]:
    """Non-blank CSV records, stripped, each with the line it starts on."""
    reader = csv.reader(_lines(text, source))
    line = 1
    try:
        for row in reader:
            fields = [f.strip() for f in row]
            if any(fields):
                yield line, fields
            line = reader.line_num + 1
    except csv.Error as exc:
        raise InputError(f"{located(source, reader.line_num)}: not CSV ({exc})") from None


@dataclass
class _Rows:
    """The rows after the header, as they are kept: per row its line and timecode text;
    per sample (a row that is no dropout) its row and its numbers, float64."""

    lines: list[int]
    stamps: list[str]
    samples: list[int]  # the row of each sample
    table: np.ndarray  # samples x the columns read


def _read_rows(records: Iterator[tuple[int, list[str]]], header: _Header, columns: list[int],
               names: list[str], capacity: int, source: str) -> _Rows:
    """The rows after the header, each sample's cells of ``columns`` turned to numbers
    :data:`_CHUNK` rows at a time, so that the take is never held as strings.

    At most :data:`~facerig.curves.curve.MAX_KEYS` rows and at most
    :data:`~facerig.curves.curve.MAX_FILE_KEYS` keys of all curves together are read,
    refused at the first row past them (before it is kept); ``capacity`` is the most rows
    the text can hold. A fault is reported at the first row that has one.
    """
    most = min(MAX_KEYS, MAX_FILE_KEYS // max(1, len(header.curves)))
    rows = _Rows([], [], [], np.empty((min(capacity, most), len(columns))))
    cells: list[list[str]] = []  # samples not yet turned to numbers
    done = 0

    def convert() -> None:
        nonlocal done
        lines = [rows.lines[i] for i in rows.samples[done:]]
        rows.table[done:done + len(cells)] = _numbers(cells, lines, columns, names, source)
        done += len(cells)
        cells.clear()

    for line, fields in records:
        dropout = _is_dropout(fields, header)
        problem = ""
        if len(rows.lines) == most:
            problem = (f"more than {most:,} rows of {len(header.curves)} curves, past the "
                       f"limits of {MAX_KEYS:,} rows and {MAX_FILE_KEYS:,} keys a take may hold")
        elif not dropout and len(fields) != header.width:
            expected = " or TIMECODE,0 for a dropout" if header.count is not None else ""
            problem = (f"{len(fields)} fields; expected {header.width}, one per "
                       f"column{expected}")
        elif len(fields) <= header.timecode:
            problem = f"no Timecode field (column {header.timecode + 1})"
        if problem:
            convert()  # a bad number on a row before this one is reported first
            raise InputError(f"{located(source, line)}: {problem}")
        rows.lines.append(line)
        rows.stamps.append(fields[header.timecode])
        if not dropout:
            rows.samples.append(len(rows.lines) - 1)
            cells.append([fields[i] for i in columns])
            if len(cells) == _CHUNK:
                convert()
    convert()
    rows.table = rows.table[:done]
    return rows


def _is_dropout(fields: list[str], header: _Header) -> bool:
    if header.count is None or len(fields) <= header.count:
        return False
    try:
        return float(fields[header.count]) == 0.0
    except ValueError:
        return False


def _numbers(cells: list[list[str]], lines: list[int], columns: list[int], names: list[str],
             source: str) -> np.ndarray:
    """Rows of cells (of ``columns``, on ``lines``) as float64, naming the first bad cell."""
    try:
        table = np.array(cells, dtype=np.float64).reshape(len(cells), len(columns))
        if np.all(np.isfinite(table)):
            return table
    except ValueError:
        pass
    for line, row in zip(lines, cells):
        for i, name, cell in zip(columns, names, row):
            try:
                ok = bool(np.isfinite(float(cell)))
            except ValueError:
                ok = False
            if not ok:
                raise InputError(f"{located(source, line, i + 1)}: {name} {cell!r} is "
                                 "not a finite number")
    raise AssertionError("unreachable: a cell failed to parse but none is bad")


def _rate(stamps: np.ndarray, drop: bool, fps: float | None) -> tuple[float, str]:
    """The timecode rate and why it is that rate."""
    if fps is not None:
        return fps, "as given"
    high = bool(stamps[:, 3].max() >= 30)
    if drop:
        return ((60000 / 1001, "drop-frame timecode (';') with frame numbers reaching 30")
                if high else (30000 / 1001, "drop-frame timecode (';') with no frame number "
                                            "reaching 30"))
    if high:
        return 60.0, ("a frame number reaches 30; 59.94 fps timecode reads the same: give "
                      "the take's rate (--take-fps 59.94) if it is that")
    return 30.0, ("no frame number reaches 30; 29.97 fps timecode, or a 60 fps take shorter "
                  "than half a second, reads the same: give the take's rate (--take-fps) "
                  "if so")


def _rate_text(fps: float) -> str:
    return f"{round(fps, 3):g} fps"


def _seconds(rows: _Rows, column: int, fps: float | None, source: str,
             report: Report | None) -> np.ndarray:
    """Seconds of every row from the first (samples and dropouts alike)."""
    parts = []
    for line, text in zip(rows.lines, rows.stamps):
        try:
            parts.append(split_timecode(text))
        except InputError as exc:
            raise InputError(f"{located(source, line, column + 1)}: {exc}") from None
    stamps = np.array(parts, dtype=np.float64).reshape(-1, 6)
    drop = stamps[:, 5].astype(bool)
    if drop.any() and not drop.all():
        first = int(np.flatnonzero(drop != drop[0])[0])
        raise InputError(f"{located(source, rows.lines[first], column + 1)}: timecode "
                         f"{rows.stamps[first]} mixes drop-frame (';') and non-drop "
                         f"(':') timecode with line {rows.lines[0]} ({rows.stamps[0]})")
    rate, reason = _rate(stamps, bool(drop[0]), fps)
    try:
        timecode_base(rate)
        missing = missing_frames(stamps[:, 1], stamps[:, 2], stamps[:, 3], rate, bool(drop[0]))
    except InputError as exc:
        raise InputError(f"{located(source, rows.lines[0], column + 1)}: {exc}") from None
    if missing.any():
        first = int(np.flatnonzero(missing)[0])
        kind = "drop-frame " if drop[0] else ""
        raise InputError(f"{located(source, rows.lines[first], column + 1)}: timecode "
                         f"{rows.stamps[first]} "
                         f"names a frame that {kind}timecode at {_rate_text(rate)} does not "
                         f"have (frames run 0 to {timecode_base(rate) - 1})")
    seconds = timecode_seconds(*stamps[:, :5].T, rate, drop_frame=bool(drop[0]))
    steps = np.diff(seconds)
    seconds = seconds + _SECONDS_PER_DAY * np.concatenate(
        [[0], np.cumsum(steps < -_SECONDS_PER_DAY / 2)])  # a take that runs past midnight
    late = np.flatnonzero(np.diff(seconds) <= 0)
    if late.size:
        after = int(late[0]) + 1
        raise InputError(f"{located(source, rows.lines[after], column + 1)}: timecode "
                         f"{rows.stamps[after]} does not come after {rows.stamps[after - 1]} "
                         "on the row before; rows must be in increasing time order")
    if report is not None:
        report(f"{source}: timecode at {_rate_text(rate)} ({reason})")
    return seconds - seconds[0]


def _check_counts(counts: np.ndarray, lines: list[int], header: _Header, source: str) -> None:
    allowed = sorted({len(header.curves), *COUNTS}, reverse=True)
    bad = np.flatnonzero(~np.isin(counts, allowed))
    if bad.size:
        line = lines[int(bad[0])]
        assert header.count is not None
        raise InputError(f"{located(source, line, header.count + 1)}: BlendShapeCount is "
                         f"{counts[bad[0]]:g}; expected {', '.join(map(str, allowed))} (the "
                         f"header has {len(header.curves)} curve columns) or 0 on a dropout row")


def _report_gaps(is_sample: np.ndarray, seconds: np.ndarray, lines: list[int], gaps: str,
                 source: str, report: Report) -> None:
    """One line: how many dropout rows, in how many gaps, the longest and where."""
    dropped = ~is_sample
    edges = np.diff(np.concatenate([[0], dropped.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    last = is_sample.size - 1
    # a gap runs from the sample before it to the sample after it (or the take's ends)
    spans = seconds[np.minimum(ends + 1, last)] - seconds[np.maximum(starts - 1, 0)]
    longest = int(np.argmax(spans))
    rule = "held" if gaps == "hold" else "interpolated linearly"
    report(f"{source}: {int(dropped.sum())} dropout row(s) (tracking lost, TIMECODE,0) "
           f"skipped, in {starts.size} gap(s); the longest {spans[longest]:.3f} s, lines "
           f"{lines[starts[longest]]}-{lines[ends[longest]]}; curves {rule} across gaps "
           f"(gaps: {gaps})")


def parse_livelink(data: bytes | str, *, source: str | os.PathLike = "<csv>",
                   fps: float | None = None, gaps: str = "hold",
                   report: Report | None = None) -> dict[str, Curve]:
    """Curves of a Live Link Face take, keyed by column as the app names it (``EyeBlinkLeft``,
    ``HeadYaw``).

    ``fps`` is the timecode rate (found from the timecode when not given); ``gaps`` is how
    curves cross a dropout (:data:`GAP_RULES`); ``report`` receives the rate used, the
    dropout summary and ignored columns, one line each. Errors name the file, line and
    column.
    """
    source = str(source)
    if gaps not in GAP_RULES:
        raise InputError(f"gaps {gaps!r}: expected one of {', '.join(GAP_RULES)}")
    text = data.decode("utf-8-sig", errors="replace") if isinstance(data, bytes) else data
    records = _records(text, source)
    first = next(records, None)
    if first is None:
        raise InputError(f"{source}: is empty; expected a Live Link Face CSV header")
    header = _read_header(first[1], source, report)
    named = dict(header.curves)
    if header.count is not None:
        named = {"BlendShapeCount": header.count, **named}
    rows = _read_rows(records, header, list(named.values()), list(named),
                      text.count("\n") + 1, source)
    if not rows.lines:
        raise InputError(f"{source}: has a header but no samples")
    seconds = _seconds(rows, header.timecode, fps, source, report)
    if not rows.samples:
        raise InputError(f"{source}: every row is a dropout (BlendShapeCount 0): tracking "
                         "never found a face")
    sample_lines = [rows.lines[i] for i in rows.samples]
    table = rows.table
    if header.count is not None:
        _check_counts(table[:, 0], sample_lines, header, source)
        table = table[:, 1:]
    is_sample = np.zeros(len(rows.lines), dtype=bool)
    is_sample[rows.samples] = True
    if not is_sample.all() and report is not None:
        _report_gaps(is_sample, seconds, rows.lines, gaps, source, report)
    positions = np.flatnonzero(is_sample)
    out_types = np.full(positions.size, "linear", dtype=object)
    if gaps == "hold":
        out_types[:-1][np.diff(positions) > 1] = "step"  # hold until tracking returns
    times = seconds[positions]
    curves = {}
    for k, (name, column) in enumerate(header.curves.items()):
        try:
            curves[name] = Curve(times, table[:, k], in_types="linear",
                                 out_types=list(out_types), name=f"{source}: {name}")
        except CurveError as exc:
            line = sample_lines[exc.index] if exc.index is not None else 1
            raise InputError(f"{located(source, line, column + 1)}: "
                             f"{str(exc).removeprefix(f'{source}: ')}") from None
    return curves


def format_livelink(seconds: Sequence[float] | np.ndarray, columns: Mapping[str, np.ndarray],
                    *, fps: float = 60.0, start: float = 0.0, rotations: bool = True,
                    dropouts: Iterable[float] = ()) -> str:
    """A Live Link Face take in the app's layout: samples at ``seconds`` (timecode ``start +
    seconds`` at a whole ``fps``) and ``TIMECODE,0`` rows at the ``dropouts`` times.

    ``columns`` maps column names to per-sample values, 0 where not given. With
    ``rotations`` the nine rotation columns are written and the count is 61; without, the
    52 shapes only and the count 52.
    """
    seconds = np.asarray(seconds, dtype=np.float64)
    names = [*BLENDSHAPE_COLUMNS, *(ROTATION_COLUMNS if rotations else ())]
    unknown = [n for n in columns if n not in names]
    if unknown:
        raise InputError(f"unknown Live Link Face column(s) for this layout: "
                         f"{', '.join(unknown)}")
    values = np.zeros((seconds.size, len(names)))
    for i, name in enumerate(names):
        if name in columns:
            values[:, i] = np.broadcast_to(np.asarray(columns[name], np.float64), seconds.shape)
    values += 0.0  # the app writes no negative zeros
    rows = [(t, [format_timecode(start + t, fps), str(len(names)),
                 *(f"{v:.10f}" for v in row)]) for t, row in zip(seconds, values)]
    rows += [(t, [format_timecode(start + t, fps), "0"]) for t in dropouts]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["Timecode", "BlendShapeCount", *names])
    writer.writerows(fields for _, fields in sorted(rows, key=lambda row: row[0]))
    return out.getvalue()
