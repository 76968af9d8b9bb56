"""Maya ASCII ``.anim`` files (the animImportExport format): parse and write.

The format is Maya's "Anim File Format" (Autodesk Maya Help, "ANIM file format",
version 1.1): header statements (``animVersion``, ``mayaVersion``, ``timeUnit``,
``linearUnit``, ``angularUnit``, ``startTime``, ``endTime``), then for each attribute an
``anim`` statement (``anim fullAttr leafAttr node depth children index;``) followed by an
``animData { ... keys { ... } }`` block. A key line is

    time value inTangent outTangent tanLocked weightLocked breakdown [angle weight ...];

where ``breakdown`` exists from version 1.1 on, and a ``fixed`` in (out) tangent adds its
angle and weight; files that write all four numbers whenever either side is fixed are read
too. Times are frames of the time unit; statements end with ``;``; ``//`` and ``#`` start
comments.

Units, as read here: key times go through ``timeUnit`` (the file's, else the ``fps``
given, else Maya's default ``film``) to seconds; tangent angles are in ``angularUnit``
(``tangentAngleUnit`` in a block overrides it), measured in the seconds-value plane, like
Maya's animCurve tangents; weights are the tangent lengths in that plane. Values are kept
as written (unitless for blendShape weights).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from facerig.curves.curve import INFINITY_TYPES, MAX_KEYS, Curve, CurveError
from facerig.errors import InputError, located
from facerig.io.files import write_text
from facerig.curves.timing import FRAME_RATES, parse_fps, rate_name

__all__ = ["parse_anim", "format_anim", "write_anim", "ANGULAR_UNITS", "MAX_NESTING"]

#: Degrees per angular unit of the format.
ANGULAR_UNITS: dict[str, float] = {"deg": 1.0, "rad": 180.0 / math.pi, "min": 1 / 60,
                                   "sec": 1 / 3600}
_HEADER = ("animVersion", "mayaVersion", "timeUnit", "linearUnit", "angularUnit",
           "startTime", "endTime", "startUnitless", "endUnitless")
_BLOCK = ("input", "output", "weighted", "preInfinity", "postInfinity", "inputUnit",
          "outputUnit", "timeUnit", "linearUnit", "angularUnit", "tangentAngleUnit")
_OUTPUTS = ("unitless", "linear", "angular", "time", "bool", "int")
_TOKEN = re.compile(r"[{};]|[^\s{};]+")
_COMMENT = re.compile(r"//|#")
#: What a line taken whole as one key statement (:meth:`_Parser.key_lines`) may not hold:
#: braces, comment starts, and the one ASCII space that is no line break nor tab.
_NOT_IN_KEY = ("{", "}", "/", "#", "\x1f")
#: The deepest nesting of blocks read; a .anim nests two (``animData { keys { } }``).
MAX_NESTING = 8


@dataclass
class _Statement:
    words: list[str]
    line: int
    body: list[_Statement] | None = None  # a block's statements
    keys: list[str] | None = None  # a keys block's key statements, each with its ';'
    key_lines: list[int] | None = None  # and the line of each


@dataclass
class _Target:
    full: str
    leaf: str
    node: str
    line: int
    curve: Curve | None = None


@dataclass
class _Header:
    version: float = 1.1
    fps: float = 24.0
    angle_unit: str = "deg"
    seen: set[str] = field(default_factory=set)


def _keys_only(lines: list[str]) -> bool:
    """Whether each of ``lines`` is one key statement and nothing else: ASCII, ended by
    its only ';', without what :data:`_NOT_IN_KEY` names (so its only whitespace is
    spaces and tabs)."""
    text = "\n".join(lines) + "\n"
    return (text.isascii() and text.count(";") == text.count(";\n") == len(lines)
            and not any(c in text for c in _NOT_IN_KEY))


class _Parser:
    """Statements and blocks of a .anim text, at most :data:`MAX_NESTING` deep and with
    at most :data:`~facerig.curves.curve.MAX_KEYS` statements inside blocks (the keys).

    Tokens are read a line at a time, comments left out; inside a keys block the lines
    that each hold one key and nothing else (the bulk of a file) are taken whole, untokenised.
    """

    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.lines = text.splitlines()
        self.row = 0  # lines read so far: the line of the last token read
        self.queue: list[str] = []  # that line's tokens still to read, the next one last
        self.inner = 0  # statements inside blocks so far

    def error(self, line: int, message: str) -> InputError:
        return InputError(f"{located(self.source, line)}: {message}")

    def token(self) -> str | None:
        """The next token (on line :attr:`row`), or None at the end of the text."""
        while not self.queue:
            if self.row == len(self.lines):
                return None
            raw = self.lines[self.row]
            self.row += 1
            code = _COMMENT.split(raw, maxsplit=1)[0] if "/" in raw or "#" in raw else raw
            self.queue = _TOKEN.findall(code)[::-1]
        return self.queue.pop()

    def count(self, line: int, statements: int = 1) -> None:
        """Count statements inside blocks, refusing the one past the limit (at ``line``
        for the first of them)."""
        if self.inner + statements > MAX_KEYS:
            raise self.error(line + MAX_KEYS - self.inner,
                             f"more than {MAX_KEYS:,} keys and settings in blocks, past "
                             "the limit")
        self.inner += statements

    def key_lines(self, block: _Statement) -> None:
        """Take the lines ahead that each hold one key statement and nothing else
        (:func:`_keys_only`), tested many at a time: the bulk of a file, untokenised."""
        assert block.keys is not None and block.key_lines is not None
        start = end = self.row
        size = 4096
        while size and end < len(self.lines):
            chunk = self.lines[end:end + size]
            if _keys_only(chunk):
                end += len(chunk)
            else:  # the first line that is not lies in this chunk: halve it
                size //= 2
        if end > start:
            self.count(start + 1, end - start)
            block.keys += self.lines[start:end]
            block.key_lines += range(start + 1, end + 1)
            self.row = end

    def statements(self, opened: _Statement | None = None, depth: int = 0) -> list[_Statement]:
        """Statements up to the ``}`` closing ``opened`` (or the end of the file); a keys
        block's go to its :attr:`_Statement.keys`."""
        result: list[_Statement] = []
        keys = opened.keys if opened is not None else None
        words: list[str] = []
        line = 0
        while True:
            if keys is not None and not words and not self.queue:
                assert opened is not None
                self.key_lines(opened)
            token = self.token()
            if token is None:
                break
            if not words:
                line = self.row
            if token == ";":
                if words:
                    if depth > 0:
                        self.count(line)
                    if keys is not None:
                        assert opened is not None and opened.key_lines is not None
                        keys.append(" ".join(words) + ";")
                        opened.key_lines.append(line)
                    else:
                        result.append(_Statement(words, line))
                words = []
            elif token == "{":
                if depth >= MAX_NESTING:
                    raise self.error(self.row, f"blocks nested deeper than the limit of "
                                               f"{MAX_NESTING} (a .anim nests 2: animData "
                                               "{ keys { } })")
                if keys is not None:
                    raise self.error(line, f"block {' '.join(words)!r} inside a keys block; "
                                           "expected key statements")
                block = _Statement(words, line)
                if words[:1] == ["keys"]:
                    block.keys, block.key_lines = [], []
                block.body = self.statements(block, depth + 1)
                result.append(block)
                words = []
            elif token == "}":
                if words:
                    raise self.error(line, f"statement {' '.join(words)!r} lacks its ';'")
                if opened is None:
                    raise self.error(self.row, "'}' closes no block")
                return result
            else:
                words.append(token)
        if words:
            raise self.error(line, f"statement {' '.join(words)!r} lacks its ';'")
        if opened is not None:
            name = " ".join(opened.words) or "block"
            raise self.error(opened.line, f"{name} block opened here is never closed with '}}'")
        return result


def _number(parser: _Parser, text: str, line: int, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise parser.error(line, f"{what} {text!r} is not a number") from None
    if not math.isfinite(value):
        raise parser.error(line, f"{what} {text!r} is not a finite number")
    return value


def _flag(parser: _Parser, text: str, line: int, what: str) -> bool:
    if text not in ("0", "1"):
        raise parser.error(line, f"{what} {text!r} must be 0 or 1")
    return text == "1"


def _one_value(parser: _Parser, statement: _Statement) -> str:
    if len(statement.words) != 2:
        raise parser.error(statement.line, f"{statement.words[0]} takes one value, got "
                                           f"{' '.join(statement.words[1:])!r}; is a ';' "
                                           "missing?")
    return statement.words[1]


def _time_unit(parser: _Parser, text: str, line: int) -> float:
    try:
        return parse_fps(text)
    except InputError as exc:
        if any(c.isdigit() for c in text):  # a rate: why it is not one (a limit, say)
            raise parser.error(line, f"time unit {text!r}: {exc}") from None
        names = "|".join(FRAME_RATES)
        raise parser.error(line, f"unknown time unit {text!r}; expected {names} "
                                 "or a rate such as 23.976fps") from None


def _angle_unit(parser: _Parser, text: str, line: int) -> str:
    if text not in ANGULAR_UNITS:
        raise parser.error(line, f"unknown angular unit {text!r}; expected "
                                 f"{'|'.join(ANGULAR_UNITS)}")
    return text


def _read_header(parser: _Parser, statement: _Statement, header: _Header) -> None:
    keyword, line = statement.words[0], statement.line
    if keyword not in _HEADER:
        raise parser.error(line, f"unknown statement {keyword!r}; expected anim, animData "
                                 f"or a header keyword ({', '.join(_HEADER)})")
    value = _one_value(parser, statement)
    header.seen.add(keyword)
    if keyword == "animVersion":
        header.version = _number(parser, value, line, "animVersion")
    elif keyword == "timeUnit":
        header.fps = _time_unit(parser, value, line)
    elif keyword == "angularUnit":
        header.angle_unit = _angle_unit(parser, value, line)
    elif keyword in ("startTime", "endTime", "startUnitless", "endUnitless"):
        _number(parser, value, line, keyword)


def _read_target(parser: _Parser, statement: _Statement) -> _Target | None:
    words, line = statement.words[1:], statement.line
    if len(words) == 4:  # a node with no animation of its own
        return None
    if len(words) != 6:
        raise parser.error(line, "expected 'anim fullAttr leafAttr node depth children "
                                 f"index;', got {len(words)} fields")
    for text in words[3:]:
        if not text.lstrip("-").isdigit():
            raise parser.error(line, f"anim field {text!r} must be an integer")
    return _Target(words[0], words[1], words[2], line)


def _read_block(parser: _Parser, block: _Statement, header: _Header, name: str) -> Curve:
    options: dict[str, object] = {"weighted": False, "pre_infinity": "constant",
                                  "post_infinity": "constant"}
    fps, angle_unit = header.fps, header.angle_unit
    keys_block: _Statement | None = None
    for statement in block.body or []:
        keyword, line = statement.words[0] if statement.words else "", statement.line
        if keyword == "keys" and statement.body is not None:
            keys_block = statement
            continue
        if statement.body is not None or keyword not in _BLOCK:
            raise parser.error(line, f"unknown animData entry {keyword!r}; expected keys or "
                                     f"one of {', '.join(_BLOCK)}")
        value = _one_value(parser, statement)
        if keyword == "input" and value != "time":
            raise parser.error(line, f"input {value!r}: only time-driven curves are read "
                                     "(unitless input is a driven key)")
        if keyword == "output" and value not in _OUTPUTS:
            raise parser.error(line, f"unknown output {value!r}; expected {'|'.join(_OUTPUTS)}")
        if keyword == "weighted":
            options["weighted"] = _flag(parser, value, line, "weighted")
        elif keyword in ("preInfinity", "postInfinity"):
            if value not in INFINITY_TYPES:
                raise parser.error(line, f"unknown {keyword} {value!r}; expected "
                                         f"{'|'.join(INFINITY_TYPES)}")
            options["pre_infinity" if keyword == "preInfinity" else "post_infinity"] = value
        elif keyword in ("timeUnit", "inputUnit"):
            fps = _time_unit(parser, value, line)
        elif keyword in ("angularUnit", "tangentAngleUnit"):
            angle_unit = _angle_unit(parser, value, line)
    if keys_block is None:
        raise parser.error(block.line, f"animData for {name} has no keys block")
    columns, lines = _read_keys(parser, keys_block, header.version, fps,
                                ANGULAR_UNITS[angle_unit])
    try:
        return Curve(**columns, **options, name=name)
    except CurveError as exc:
        line = lines[exc.index] if exc.index is not None else keys_block.line
        raise parser.error(line, str(exc)) from None


def _numbers(cells: np.ndarray, what: str) -> tuple[np.ndarray, tuple[int, str] | None]:
    """The cells (strings) as floats, and the first one that is not a finite number with
    what is wrong with it."""
    try:
        values = cells.astype(np.float64)  # float() of each, at C speed
    except ValueError:
        values = np.fromiter(map(_float_or_nan, cells), np.float64, cells.size)
    bad = np.flatnonzero(~np.isfinite(values))
    if not bad.size:
        return values, None
    text = cells[bad[0]]
    try:
        float(text)
        kind = "a finite number"
    except ValueError:
        kind = "a number"
    return values, (int(bad[0]), f"{what} {text!r} is not {kind}")


def _float_or_nan(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        return math.nan


def _fields(keys: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """All fields of the key statements in one array (strings), and each key's count of
    them; the statements hold no whitespace but spaces and tabs (see :data:`_NOT_IN_KEY`)."""
    text = "\n".join(keys).replace(";", " ")
    fields = np.array(text.split(), dtype=object)
    data = np.frombuffer(text.encode(), np.uint8)
    space = (data == 32) | (data == 9) | (data == 10)
    starts = ~space
    starts[1:] &= space[:-1]
    rows = np.concatenate([[0], np.flatnonzero(data == 10) + 1])
    return fields, np.add.reduceat(starts, rows, dtype=np.int64)


def _read_keys(parser: _Parser, block: _Statement, version: float, fps: float,
               degrees: float) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The keys of a keys block as :class:`Curve` arguments, and each key's line.

    The keys' fields are split at once and the keys grouped by their count of fields;
    each group is a table whose columns are checked and converted at once. Of all the
    faults found, the one reported is the first a key-by-key reading would meet.
    """
    assert block.keys is not None and block.key_lines is not None
    base = 7 if version >= 1.1 else 6
    lines = np.array(block.key_lines, dtype=np.int64)
    fields, widths = _fields(block.keys) if lines.size else (np.empty(0, object), lines)
    first = np.cumsum(widths) - widths  # each key's first field
    lines, widths, first = lines[widths > 0], widths[widths > 0], first[widths > 0]  # ';' alone
    count = lines.size
    columns: dict[str, np.ndarray] = {
        "times": np.empty(count), "values": np.empty(count),
        "in_types": np.empty(count, object), "out_types": np.empty(count, object),
        "in_angles": np.zeros(count), "in_weights": np.ones(count),
        "out_angles": np.zeros(count), "out_weights": np.ones(count),
        "tan_locked": np.empty(count, bool), "weight_locked": np.empty(count, bool),
        "breakdown": np.zeros(count, bool)}
    faults: list[tuple[int, int, str]] = []  # (key, order of the check in a key, message)
    for width in np.unique(widths).tolist():
        keys = np.flatnonzero(widths == width)
        if width < base:
            names = "time value inTangent outTangent tanLocked weightLocked" + \
                (" breakdown" if base == 7 else "")
            faults.append((int(keys[0]), 0, f"a key needs {base} fields ({names}), got {width}"))
            continue
        table = fields[first[keys, None] + np.arange(width)]
        in_fixed, out_fixed = table[:, 2] == "fixed", table[:, 3] == "fixed"
        expected = 2 * (in_fixed.astype(np.int64) + out_fixed)
        extra = width - base
        wrong = (expected != extra) & ~((extra == 4) & (expected == 2))
        if wrong.any():
            i = int(np.argmax(wrong))
            message = (f"a key with tangents {table[i, 2]}/{table[i, 3]} takes "
                       f"{base + expected[i]} fields, got {width}")
            faults.append((int(keys[i]), 1, message))
            keys, table = keys[~wrong], table[~wrong]
            in_fixed, out_fixed = in_fixed[~wrong], out_fixed[~wrong]
        out_column = base + 2 if extra == 4 else base
        every = np.ones(keys.size, bool)
        tangent = "tangent angle/weight"
        checks = [(in_fixed, base, "in_angles", tangent),
                  (in_fixed, base + 1, "in_weights", tangent),
                  (out_fixed, out_column, "out_angles", tangent),
                  (out_fixed, out_column + 1, "out_weights", tangent),
                  (every, 0, "times", "key time"), (every, 1, "values", "key value")]
        for order, (chosen, column, name, what) in enumerate(checks, start=2):
            if not chosen.any():  # no such tangent here (and maybe no such column)
                continue
            numbers, fault = _numbers(table[chosen, column], what)
            columns[name][keys[chosen]] = numbers
            if fault is not None:
                faults.append((int(keys[chosen][fault[0]]), order, fault[1]))
        columns["in_types"][keys], columns["out_types"][keys] = table[:, 2], table[:, 3]
        flags = (("tan_locked", "tanLocked"), ("weight_locked", "weightLocked"),
                 ("breakdown", "breakdown"))[:base - 4]
        for order, (column, (name, what)) in enumerate(zip((4, 5, 6), flags), start=8):
            cells = table[:, column]
            ones = cells == "1"
            bad = np.flatnonzero(~ones & (cells != "0"))
            if bad.size:
                faults.append((int(keys[bad[0]]), order,
                               f"{what} {cells[bad[0]]!r} must be 0 or 1"))
            columns[name][keys] = ones
    if faults:
        key, _, message = min(faults)
        raise parser.error(int(lines[key]), message)
    columns["times"] /= fps
    columns["in_angles"] *= degrees
    columns["out_angles"] *= degrees
    return columns, lines


def _walk(parser: _Parser, statements: list[_Statement], header: _Header) -> Iterator[_Target]:
    target: _Target | None = None
    for statement in statements:
        keyword = statement.words[0] if statement.words else ""
        if statement.body is not None:
            if keyword != "animData" or len(statement.words) != 1:
                raise parser.error(statement.line, f"unexpected block {keyword!r}; "
                                                   "expected animData")
            if target is None or target.curve is not None:
                raise parser.error(statement.line, "animData without an 'anim' statement "
                                                   "naming its attribute before it")
            target.curve = _read_block(parser, statement, header,
                                       f"{target.node}.{target.full}")
            yield target
        elif keyword == "anim":
            if target is not None and target.curve is None:
                raise parser.error(target.line, f"anim {target.full} has no animData block")
            target = _read_target(parser, statement)
        else:
            if target is not None:
                raise parser.error(statement.line, f"header statement {keyword!r} after the "
                                                   "first anim statement")
            _read_header(parser, statement, header)
    if target is not None and target.curve is None:
        raise parser.error(target.line, f"anim {target.full} has no animData block")
    if "animVersion" not in header.seen:
        raise parser.error(1, "missing the animVersion header line; is this a Maya .anim file?")


def _decode(data: bytes | str, source: str | os.PathLike) -> str:
    if isinstance(data, str):
        return data
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{source}: byte {exc.start} is not UTF-8 text; "
                         "expected an ASCII .anim file") from None


def parse_anim(data: bytes | str, *, source: str | os.PathLike = "<anim>",
               fps: float | None = None,
               report: Callable[[str], None] | None = None) -> dict[str, Curve]:
    """Curves of a ``.anim`` file, keyed by attribute leaf name (``jawOpen``).

    Where two attributes share a leaf name, each is keyed by its node and full attribute
    path instead, as Maya names the plug (``faceA.weight.smile``). ``fps`` is the time unit
    when the header names none (else Maya's ``film``); ``report`` receives the unit used.
    Errors name the file and line.
    """
    text = _decode(data, source)
    parser = _Parser(text, str(source))
    header = _Header(fps=fps or 24.0)
    targets = list(_walk(parser, parser.statements(), header))
    if not targets:
        raise InputError(f"{source}: holds no animated attributes (no anim + animData)")
    if report is not None:
        origin = ("its timeUnit" if "timeUnit" in header.seen else
                  "no timeUnit; the fps given" if fps else "no timeUnit; Maya's default film")
        report(f"{source}: key times in frames at {header.fps:g} fps ({origin})")
    leaf = [t.full.rsplit(".", 1)[-1] for t in targets]
    result: dict[str, Curve] = {}
    for name, target in zip(leaf, targets):
        key = name if leaf.count(name) == 1 else f"{target.node}.{target.full}"
        if key in result:
            raise parser.error(target.line, f"attribute {key} is animated twice")
        assert target.curve is not None
        result[key] = target.curve
    return result


def _number_text(x: float) -> str:
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def _frame_text(seconds: float, fps: float) -> str:
    frame = seconds * fps
    nearest = round(frame)
    return _number_text(nearest if abs(frame - nearest) < 1e-9 else frame)


def format_anim(curves: Mapping[str, Curve], *, fps: float = 24.0, node: str = "blendShape1",
                maya_version: str = "2024") -> str:
    """The ``.anim`` text of ``curves``, each an attribute of ``node`` (or ``node.attr``).

    Key times are written in frames of ``fps``, which must be one of Maya's time units;
    fixed tangents carry their angle (degrees) and weight.
    """
    unit = rate_name(fps)
    if unit is None or unit in ("hour", "min"):
        raise InputError(f"{fps:g} fps is not one of Maya's time units "
                         f"({', '.join(FRAME_RATES)})")
    if not curves:
        raise InputError("no curves to write")
    start = min(c.start for c in curves.values())
    end = max(c.end for c in curves.values())
    lines = ["animVersion 1.1;", f"mayaVersion {maya_version};", f"timeUnit {unit};",
             "linearUnit cm;", "angularUnit deg;",
             f"startTime {_frame_text(start, fps)};", f"endTime {_frame_text(end, fps)};"]
    for index, (name, curve) in enumerate(curves.items()):
        owner, _, attr = name.rpartition(".")
        lines.append(f"anim {attr} {attr} {owner or node} 0 0 {index};")
        lines += ["animData {", "  input time;", "  output unitless;",
                  f"  weighted {int(curve.weighted)};",
                  f"  preInfinity {curve.pre_infinity};",
                  f"  postInfinity {curve.post_infinity};", "  keys {"]
        for key in curve.keys:
            fields = [_frame_text(key.time, fps), _number_text(key.value), key.in_type,
                      key.out_type, str(int(key.tan_locked)), str(int(key.weight_locked)),
                      str(int(key.breakdown))]
            if key.in_type == "fixed":
                fields += [_number_text(key.in_angle), _number_text(key.in_weight)]
            if key.out_type == "fixed":
                fields += [_number_text(key.out_angle), _number_text(key.out_weight)]
            lines.append("    " + " ".join(fields) + ";")
        lines += ["  }", "}"]
    return "\n".join(lines) + "\n"


def write_anim(path: str | os.PathLike, curves: Mapping[str, Curve], **options: object) -> Path:
    """Write ``curves`` as a ``.anim`` file atomically; ``options`` as for :func:`format_anim`."""
    return write_text(path, format_anim(curves, **options))
