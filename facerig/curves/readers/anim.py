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

from facerig.curves.curve import INFINITY_TYPES, MAX_KEYS, Curve, CurveError, Key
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
#: The deepest nesting of blocks read; a .anim nests two (``animData { keys { } }``).
MAX_NESTING = 8


@dataclass
class _Statement:
    words: list[str]
    line: int
    body: list[_Statement] | None = None  # a block's statements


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


def _tokens(text: str) -> Iterator[tuple[str, int]]:
    """Each token of ``text`` with its line, comments left out, read as needed."""
    for number, raw in enumerate(text.splitlines(), start=1):
        code = _COMMENT.split(raw, maxsplit=1)[0] if "/" in raw or "#" in raw else raw
        for token in _TOKEN.findall(code):
            yield token, number


class _Parser:
    """Statements and blocks of a .anim text, at most :data:`MAX_NESTING` deep and with
    at most :data:`~facerig.curves.curve.MAX_KEYS` statements inside blocks (the keys)."""

    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.tokens = _tokens(text)
        self.inner = 0  # statements inside blocks so far

    def error(self, line: int, message: str) -> InputError:
        return InputError(f"{located(self.source, line)}: {message}")

    def statements(self, opened: _Statement | None = None, depth: int = 0) -> list[_Statement]:
        """Statements up to the ``}`` closing ``opened`` (or the end of the file)."""
        result: list[_Statement] = []
        words: list[str] = []
        line = 0
        for token, number in self.tokens:
            if not words:
                line = number
            if token == ";":
                if words:
                    result.append(_Statement(words, line))
                    self.inner += depth > 0
                    if self.inner > MAX_KEYS:
                        raise self.error(line, f"more than {MAX_KEYS:,} keys and settings "
                                               "in blocks, past the limit")
                words = []
            elif token == "{":
                if depth >= MAX_NESTING:
                    raise self.error(number, f"blocks nested deeper than the limit of "
                                             f"{MAX_NESTING} (a .anim nests 2: animData "
                                             "{ keys { } })")
                block = _Statement(words, line)
                block.body = self.statements(block, depth + 1)
                result.append(block)
                words = []
            elif token == "}":
                if words:
                    raise self.error(line, f"statement {' '.join(words)!r} lacks its ';'")
                if opened is None:
                    raise self.error(number, "'}' closes no block")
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
    keys, lines = _read_keys(parser, keys_block, header.version, fps, ANGULAR_UNITS[angle_unit])
    try:
        return Curve.from_keys(keys, **options, name=name)
    except CurveError as exc:
        line = lines[exc.index] if exc.index is not None else keys_block.line
        raise parser.error(line, str(exc)) from None


def _read_keys(parser: _Parser, block: _Statement, version: float, fps: float,
               degrees: float) -> tuple[list[Key], list[int]]:
    base = 7 if version >= 1.1 else 6
    keys: list[Key] = []
    lines = []
    for statement in block.body or []:
        words, line = statement.words, statement.line
        if statement.body is not None or len(words) < base:
            raise parser.error(line, f"a key needs {base} fields (time value inTangent "
                                     "outTangent tanLocked weightLocked"
                                     f"{' breakdown' if base == 7 else ''}), got {len(words)}")
        in_fixed, out_fixed = words[2] == "fixed", words[3] == "fixed"
        extra = words[base:]
        expected = 2 * (in_fixed + out_fixed)
        if len(extra) == 4 and expected == 2:
            extra = extra[:2] if in_fixed else extra[2:]
        elif len(extra) != expected:
            raise parser.error(line, f"a key with tangents {words[2]}/{words[3]} takes "
                                     f"{base + expected} fields, got {len(words)}")
        numbers = [_number(parser, x, line, "tangent angle/weight") for x in extra]
        in_angle, in_weight = numbers[:2] if in_fixed else (0.0, 1.0)
        out_angle, out_weight = numbers[-2:] if out_fixed else (0.0, 1.0)
        keys.append(Key(
            time=_number(parser, words[0], line, "key time") / fps,
            value=_number(parser, words[1], line, "key value"),
            in_type=words[2], out_type=words[3],
            in_angle=in_angle * degrees, in_weight=in_weight,
            out_angle=out_angle * degrees, out_weight=out_weight,
            tan_locked=_flag(parser, words[4], line, "tanLocked"),
            weight_locked=_flag(parser, words[5], line, "weightLocked"),
            breakdown=base == 7 and _flag(parser, words[6], line, "breakdown"),
        ))
        lines.append(line)
    return keys, lines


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
