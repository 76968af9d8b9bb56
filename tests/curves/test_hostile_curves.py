"""Hostile and careless curve files through ``facerig weights``: every one exits 2 with a
``facerig ERROR: weights:`` message that names the file (and, for a limit, the limit's
number), prints no traceback and writes nothing. Real files in a temporary folder, read
by the CLI in-process, a few by real ``facerig`` processes."""

from __future__ import annotations

import base64
import json
import struct
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.cli import main
from facerig.curves.curve import MAX_KEYS, Curve
from facerig.curves.readers import anim, livelink, read_curves
from facerig.curves.readers.livelink import BLENDSHAPE_COLUMNS
from facerig.errors import InputError

@pytest.fixture
def rig(two_layer_rig: Path) -> Path:
    """The rig every hostile file is read for (browInnerUp and jawOpen drive it)."""
    return two_layer_rig


# --- file makers -------------------------------------------------------------------------

def anim_file(keys: str, *, block: str = "", header: str = "timeUnit film;") -> str:
    """A one-curve .anim with the key lines given (and animData settings before them)."""
    return (f"animVersion 1.1;\nmayaVersion 2024;\n{header}\n"
            "anim weight.browInnerUp browInnerUp blendShape1 0 0 0;\n"
            f"animData {{\n  input time;\n  output unitless;\n{block}  keys {{\n{keys}  }}\n}}\n")


def take(rows: list[str], *, columns: tuple[str, ...] = BLENDSHAPE_COLUMNS) -> str:
    """A Live Link take with the rows given after its header (52 shapes, no rotations)."""
    return "Timecode,BlendShapeCount," + ",".join(columns) + "\n" + "\n".join(rows) + "\n"


def row(timecode: str, value: str = "0.5") -> str:
    return ",".join([timecode, "52", value] + ["0.1"] * (len(BLENDSHAPE_COLUMNS) - 1))


def keyframes(keys: str, top: str = "fps: 24") -> str:
    return f"{top}\nchannels:\n  browInnerUp:\n    keys:\n{keys}"


def gltf(change: Callable[[dict], None] | None = None, *, times=(0.0, 0.5, 1.0),
         values=(0.0, 1.0, 0.25), glb: bool = False) -> bytes:
    """A one-target weights animation in a base64 buffer (or a GLB), changed as given."""
    blob = np.asarray(times, "<f4").tobytes() + np.asarray(values, "<f4").tobytes()
    n = len(times)
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(blob)} if glb else
                    {"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64,"
                            + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 4 * n},
                        {"buffer": 0, "byteOffset": 4 * n, "byteLength": 4 * len(values)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": n, "type": "SCALAR"},
                      {"bufferView": 1, "componentType": 5126, "count": len(values),
                       "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {}, "targets": [{}]}],
                    "extras": {"targetNames": ["browInnerUp"]}}],
        "nodes": [{"mesh": 0, "name": "face"}],
        "animations": [{"name": "take", "samplers": [{"input": 0, "output": 1}],
                        "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}],
    }
    if change is not None:
        change(doc)
    text = json.dumps(doc).encode()
    if not glb:
        return text
    text += b" " * (-len(text) % 4)
    blob += b"\0" * (-len(blob) % 4)
    body = (struct.pack("<II", len(text), 0x4E4F534A) + text
            + struct.pack("<II", len(blob), 0x004E4942) + blob)
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def _changer(path: str, act: Callable[[dict | list, object], None]) -> Callable[[dict], None]:
    """A change that acts on the member ``doc[a][b]...`` named ``a.0.b``."""
    *parents, last = [int(p) if p.isdigit() else p for p in path.split(".")]

    def change(doc: dict) -> None:
        owner = doc
        for part in parents:
            owner = owner[part]
        act(owner, last)
    return change


def setter(path: str, value: object) -> Callable[[dict], None]:
    return _changer(path, lambda owner, key: owner.__setitem__(key, value))


def deleter(path: str) -> Callable[[dict], None]:
    return _changer(path, lambda owner, key: owner.__delitem__(key))


def raw_json(text: str) -> Callable[[dict], None]:
    """A marker: the whole document is replaced by ``text`` (see :func:`content`)."""
    return lambda doc: doc.update(__raw__=text)


def content(made: bytes | str) -> bytes:
    data = made.encode() if isinstance(made, str) else made
    if b'"__raw__": ' in data:  # a document replaced by raw text
        data = json.loads(data)["__raw__"].encode()
    return data


KEY = "    0 0 linear linear 1 0 0;\n"
CASES: list[tuple[str, str, bytes | str, str]] = [
    # --- .anim: numbers, limits, nesting, shape
    ("anim-value-1e308", "a.anim", anim_file(KEY + "    10 1e308 linear linear 1 0 0;\n"),
     "limit of ±1e+06"),
    ("anim-value-neg-1e308", "a.anim", anim_file(KEY + "    10 -1e308 linear linear 1 0 0;\n"),
     "limit of ±1e+06"),
    ("anim-value-1e400", "a.anim", anim_file(KEY + "    10 1e400 linear linear 1 0 0;\n"),
     "not a finite number"),
    ("anim-value-inf", "a.anim", anim_file(KEY + "    10 inf linear linear 1 0 0;\n"),
     "not a finite number"),
    ("anim-value-nan", "a.anim", anim_file(KEY + "    10 nan linear linear 1 0 0;\n"),
     "not a finite number"),
    ("anim-time-nan", "a.anim", anim_file(KEY + "    NaN 1 linear linear 1 0 0;\n"),
     "not a finite number"),
    ("anim-time-huge", "a.anim", anim_file(KEY + "    1e12 1 linear linear 1 0 0;\n"),
     "limit of ±1e+07"),
    ("anim-time-hours", "a.anim",
     anim_file(KEY + "    1e5 1 linear linear 1 0 0;\n", header="timeUnit hour;"),
     "limit of ±1e+07"),
    ("anim-keys-too-close", "a.anim", anim_file(KEY + "    1e-9 1 linear linear 1 0 0;\n"),
     "limit of 1e-06 s"),
    ("anim-weight-huge", "a.anim",
     anim_file(KEY + "    10 1 fixed linear 1 0 0 45 1e300;\n", block="  weighted 1;\n"),
     "limit of ±1e+06"),
    ("anim-weight-tiny", "a.anim",
     anim_file(KEY + "    10 1 fixed linear 1 0 0 89.99999999 5e-324;\n",
               block="  weighted 1;\n  preInfinity linear;\n"), "limit of 1e-06"),
    ("anim-angle-90", "a.anim", anim_file(KEY + "    10 1 fixed linear 1 0 0 90 1;\n"),
     "between -90 and 90"),
    ("anim-deep-nesting", "a.anim", "animVersion 1.1;\n" + "animData {\n" * 100000,
     "limit of 8"),
    ("anim-unclosed", "a.anim", anim_file(KEY).rstrip("}\n"), "never closed"),
    ("anim-not-utf8", "a.anim", b"animVersion 1.1;\n\xff\xfe;\n", "not UTF-8"),
    ("anim-garbage", "a.anim", b"\x00" * 1000, "lacks its ';'"),
    ("anim-fps-tiny", "a.anim", anim_file(KEY, header="timeUnit 1e-9fps;"),
     "outside the limits of 0.000277778"),
    ("anim-fps-huge", "a.anim", anim_file(KEY, header="timeUnit 5000000fps;"),
     "to 1e+06 frames per second"),
    ("anim-fps-name", "a.anim", anim_file(KEY, header="timeUnit films;"), "unknown time unit"),
    # --- Live Link Face takes
    ("take-huge-cell", "t.csv", take([row("00:00:00:00", "1" * 200_000)]), "limit of 65,536"),
    ("take-value-1e308", "t.csv", take([row("00:00:00:00"), row("00:00:00:01", "1e308")]),
     "limit of ±1e+06"),
    ("take-value-1e400", "t.csv", take([row("00:00:00:00", "1e400")]), "not a finite number"),
    ("take-value-nan", "t.csv", take([row("00:00:00:00", "nan")]), "not a finite number"),
    ("take-value-inf", "t.csv", take([row("00:00:00:00", "-inf")]), "not a finite number"),
    ("take-nul-cell", "t.csv", take([row("00:00:00:00", "0\x00.5")]), "not a finite number"),
    ("take-hours-99", "t.csv", take([row("99:00:00:00")]), "hours must be below 24"),
    ("take-timecode-digits", "t.csv", take([row("0" * 5000 + ":00:00:00")]),
     "is not HH:MM:SS:FF"),
    ("take-fraction-digits", "t.csv", take([row("00:00:00:00." + "9" * 5000)]),
     "is not HH:MM:SS:FF"),
    ("take-days-of-jumps", "t.csv",
     take([row(("23:00:00:00", "01:00:00:00")[i % 2]) for i in range(40)]),
     "limit of 1,000,000 frames"),
    ("take-count-huge", "t.csv",
     take([row("00:00:00:00").replace(",52,", ",1e300,", 1)]), "BlendShapeCount is 1e+300"),
    ("take-unclosed-quote", "t.csv", take([row("00:00:00:00"), '"00:00:00:01,52']),
     "fields; expected"),
    # --- keyframes (YAML, JSON)
    ("keys-value-1e308", "k.yaml", keyframes("      - {frame: 0, value: 1.0e+308}\n"),
     "limit of ±1e+06"),
    ("keys-value-1e400", "k.yaml", keyframes("      - {frame: 0, value: 1.0e+400}\n"),
     "must be a finite number"),
    ("keys-value-nan", "k.yaml", keyframes("      - {frame: 0, value: .nan}\n"),
     "must be a finite number"),
    ("keys-value-400-digits", "k.yaml", keyframes(f"      - {{frame: 0, value: {'9' * 400}}}\n"),
     "must be a finite number"),
    ("keys-frame-huge", "k.yaml",
     keyframes("      - {frame: 0, value: 0}\n      - {frame: 1.0e+12, value: 1}\n"),
     "limit of ±1e+07"),
    ("keys-span-days", "k.yaml",
     keyframes("      - {time: 0, value: 0}\n      - {time: 1000000, value: 1}\n"),
     "limit of 1,000,000 frames"),
    ("keys-weight-huge", "k.yaml",
     keyframes("      - {frame: 0, value: 0, in: fixed, in_angle: 10, in_weight: 1.0e+9}\n"),
     "limit of ±1e+06"),
    ("keys-fps-mapping", "k.yaml", keyframes("      - {frame: 0, value: 0}\n", "fps: {a: 1}"),
     "not a frame rate"),
    ("keys-fps-tiny", "k.yaml", keyframes("      - {frame: 0, value: 0}\n", "fps: 1e-9"),
     "outside the limits"),
    ("keys-json-deep", "k.json", "[" * 200_000 + "]" * 200_000, "nested deeper"),
    ("keys-json-digits", "k.json", '{"channels": ' + "9" * 5000 + "}", "not valid JSON"),
    # --- glTF: numbers
    ("gltf-time-nan", "g.gltf", gltf(times=(0.0, float("nan"), 1.0)), "not a finite number"),
    ("gltf-value-inf", "g.gltf", gltf(values=(0.0, float("inf"), 1.0)), "not a finite number"),
    ("gltf-value-1e30", "g.gltf", gltf(values=(0.0, 1e30, 1.0)), "limit of ±1e+06"),
    ("gltf-times-back", "g.gltf", gltf(times=(0.0, 1.0, 0.5)), "increasing time order"),
    ("gltf-json-nan", "g.gltf", gltf(raw_json('{"asset": {"version": "2.0"}, "x": NaN}')),
     "NaN is not a number"),
    ("gltf-json-1e400", "g.gltf", gltf(raw_json('{"asset": {"version": "2.0"}, "x": 1e400}')),
     "not finite"),
    ("gltf-json-digits", "g.gltf", gltf(setter("accessors.0.count", 0)).replace(
        b'"count": 0', b'"count": ' + b"9" * 5000), "not valid JSON"),
    ("gltf-json-deep", "g.gltf", gltf(raw_json("[" * 100_000 + "]" * 100_000)),
     "nested deeper"),
    # --- glTF: shape
    ("gltf-asset-list", "g.gltf", gltf(setter("asset", [1, 2])), "no 'asset' object"),
    ("gltf-version-number", "g.gltf", gltf(setter("asset.version", 2)), "expected 2.x"),
    ("gltf-not-object", "g.gltf", gltf(raw_json("[1, 2, 3]")), "not a glTF document"),
    ("gltf-no-bytelength", "g.gltf", gltf(deleter("bufferViews.0.byteLength")),
     "has no 'byteLength'"),
    ("gltf-buffer-no-bytelength", "g.gltf", gltf(deleter("buffers.0.byteLength")),
     "has no 'byteLength'"),
    ("gltf-negative-offset", "g.gltf", gltf(setter("bufferViews.1.byteOffset", -8)),
     "expected at least 0"),
    ("gltf-negative-accessor-offset", "g.gltf", gltf(setter("accessors.0.byteOffset", -4)),
     "expected at least 0"),
    ("gltf-count-string", "g.gltf", gltf(setter("accessors.0.count", "3")),
     "expected a JSON int"),
    ("gltf-count-float", "g.gltf", gltf(setter("accessors.0.count", 3.5)),
     "expected a JSON int"),
    ("gltf-count-bool", "g.gltf", gltf(setter("accessors.0.count", True)),
     "expected a JSON int"),
    ("gltf-count-zero", "g.gltf", gltf(setter("accessors.0.count", 0)), "expected at least 1"),
    ("gltf-count-huge", "g.gltf", gltf(setter("accessors.0.count", 10**15)),
     "limit of 30,000,000 values"),
    ("gltf-count-past-buffer", "g.gltf", gltf(setter("accessors.0.count", 1000)),
     "run past the end"),
    ("gltf-zeros-huge", "g.gltf", gltf(lambda d: (d["accessors"][1].pop("bufferView"),
                                                   d["accessors"][1].update(count=10**9))),
     "limit of 30,000,000 values"),
    ("gltf-base64-cut", "g.gltf",
     gltf(lambda d: d["buffers"][0].update(uri=d["buffers"][0]["uri"][:-3])),
     "not whole base64"),
    ("gltf-base64-junk", "g.gltf",
     gltf(setter("buffers.0.uri", "data:application/octet-stream;base64,@@@@")),
     "not whole base64"),
    ("gltf-uri-missing", "g.gltf", gltf(setter("buffers.0.uri", "gone.bin")),
     "buffer 0: "),
    ("gltf-uri-nul", "g.gltf", gltf(setter("buffers.0.uri", "a%00b.bin")), "NUL character"),
    ("gltf-uri-too-long", "g.gltf", gltf(setter("buffers.0.uri", "x" * 5000)),
     "cannot be read"),
    ("gltf-uri-folder", "g.gltf", gltf(setter("buffers.0.uri", ".")), "is a folder"),
    ("gltf-uri-number", "g.gltf", gltf(setter("buffers.0.uri", 7)), "expected a JSON str"),
    ("gltf-accessor-missing", "g.gltf", gltf(setter("animations.0.samplers.0.input", 9)),
     "accessors index 9 does not exist"),
    ("gltf-accessor-negative", "g.gltf", gltf(setter("animations.0.samplers.0.output", -1)),
     "accessors index -1 does not exist"),
    ("gltf-accessor-string", "g.gltf", gltf(setter("animations.0.samplers.0.input", "0")),
     "accessors index '0' does not exist"),
    ("gltf-component-type", "g.gltf", gltf(setter("accessors.0.componentType", 5127)),
     "is not one glTF defines"),
    ("gltf-component-string", "g.gltf", gltf(setter("accessors.0.componentType", "5126")),
     "is not one glTF defines"),
    ("gltf-type-vec7", "g.gltf", gltf(setter("accessors.0.type", "VEC7")),
     "is not one glTF defines"),
    ("gltf-times-vec2", "g.gltf",
     gltf(lambda d: d["accessors"][0].update(type="VEC2", count=1)), "one value per key"),
    ("gltf-stride-small", "g.gltf", gltf(setter("bufferViews.0.byteStride", 1)),
     "expected at least 4"),
    ("gltf-view-buffer-missing", "g.gltf", gltf(setter("bufferViews.0.buffer", 3)),
     "buffers index 3 does not exist"),
    ("gltf-view-not-object", "g.gltf", gltf(setter("bufferViews.0", 12)),
     "bufferViews 0 is not an object"),
    ("gltf-accessors-dict", "g.gltf", gltf(setter("accessors", {"0": {}})),
     "expected a JSON list"),
    ("gltf-animations-dict", "g.gltf", gltf(setter("animations", {"a": 1})),
     "expected a JSON list"),
    ("gltf-channels-number", "g.gltf", gltf(setter("animations.0.channels", 5)),
     "expected a JSON list"),
    ("gltf-channel-string", "g.gltf", gltf(setter("animations.0.channels.0", "x")),
     "channel 0 is not an object"),
    ("gltf-target-missing", "g.gltf", gltf(deleter("animations.0.channels.0.target")),
     "has no 'target'"),
    ("gltf-target-list", "g.gltf", gltf(setter("animations.0.channels.0.target", [])),
     "expected a JSON dict"),
    ("gltf-node-string", "g.gltf", gltf(setter("animations.0.channels.0.target.node", "0")),
     "nodes index '0' does not exist"),
    ("gltf-node-unhashable", "g.gltf", gltf(setter("animations.0.channels.0.target.node", [0])),
     "nodes index [0] does not exist"),
    ("gltf-mesh-string", "g.gltf", gltf(setter("nodes.0.mesh", "0")),
     "meshes index '0' does not exist"),
    ("gltf-primitives-dict", "g.gltf", gltf(setter("meshes.0.primitives", {})),
     "expected a JSON list"),
    ("gltf-primitive-number", "g.gltf", gltf(setter("meshes.0.primitives", [3])),
     "primitive 0 is not an object"),
    ("gltf-targets-dict", "g.gltf", gltf(setter("meshes.0.primitives.0.targets", {})),
     "expected a JSON list"),
    ("gltf-sampler-missing", "g.gltf", gltf(setter("animations.0.channels.0.sampler", 4)),
     "sampler 4 does not exist"),
    ("gltf-sampler-not-object", "g.gltf", gltf(setter("animations.0.samplers.0", None)),
     "sampler 0 does not exist"),
    ("gltf-interpolation-list", "g.gltf",
     gltf(setter("animations.0.samplers.0.interpolation", ["LINEAR"])),
     "unknown interpolation"),
    ("gltf-sparse-past-count", "g.gltf",
     gltf(setter("accessors.1.sparse", {"count": 9, "indices": {"bufferView": 0,
                                                                "componentType": 5125},
                                        "values": {"bufferView": 1}})), "past the accessor's"),
    ("gltf-sparse-index-float", "g.gltf",
     gltf(setter("accessors.1.sparse", {"count": 1, "indices": {"bufferView": 0,
                                                                "componentType": 5126},
                                        "values": {"bufferView": 1}})), "componentType 5126"),
    ("gltf-sparse-index-range", "g.gltf",
     gltf(setter("accessors.1.sparse", {"count": 1, "indices": {"bufferView": 1,
                                                                "byteOffset": 4,
                                                                "componentType": 5125},
                                        "values": {"bufferView": 1}})), "is past count 3"),
    ("gltf-sparse-no-values", "g.gltf",
     gltf(setter("accessors.1.sparse", {"count": 1, "indices": {"bufferView": 0,
                                                                "componentType": 5121}})),
     "has no 'values'"),
    ("gltf-targets-many", "g.gltf", gltf(setter("meshes.0.weights", [0] * 70_000)
                                         ).replace(b'"targets": [{}]', b'"targets": []'),
     "limit of 65,536"),
    ("gltf-animation-digits", "g.gltf", gltf(setter("animations.0.name", "x")), "no animation"),
    ("gltf-cubic-short", "g.gltf", gltf(setter("animations.0.samplers.0.interpolation",
                                               "CUBICSPLINE")), "output values for 3 keys"),
    ("glb-truncated", "g.glb", gltf(glb=True)[:30], "but the file has 30"),
    ("glb-header-only", "g.glb", gltf(glb=True)[:12], "GLB header is truncated"),
    ("glb-json-not-utf8", "g.glb", gltf(glb=True).replace(b'"2.0"', b'"\xff\xfe0"'),
     "not UTF-8"),
    ("glb-length-lies", "g.glb", gltf(glb=True)[:8] + struct.pack("<I", 10**9) + gltf(glb=True)[12:],
     "GLB says 1000000000 bytes"),
    ("gltf-not-utf8", "g.gltf", b"\xff\xfe{}", "not UTF-8"),
]


EXTRA = {"gltf-animation-digits": ("--animation", "9" * 5000)}


def weights(capsys: pytest.CaptureFixture, rig: Path, curves: Path, *extra: str
            ) -> tuple[int, str, str]:
    code = main(["weights", str(rig), str(curves), "-o", str(curves.parent / "w.csv"),
                 "--plot", str(curves.parent / "w.png"), *extra])
    out, err = capsys.readouterr()
    return code, out, err


def assert_refused(code: int, err: str, path: Path, expected: str, before: set[str]) -> None:
    assert code == 2, err
    assert err.startswith("facerig ERROR: weights: "), err
    assert str(path) in err, err
    assert expected in err, err
    assert "Traceback" not in err and "Error:" not in err.split("weights: ", 1)[1], err
    assert {p.name for p in path.parent.iterdir()} == before  # nothing written, no temps


@pytest.mark.parametrize("name, filename, made, expected", CASES, ids=[c[0] for c in CASES])
def test_hostile_file_is_refused(name: str, filename: str, made: bytes | str, expected: str,
                                 rig: Path, tmp_path: Path, capsys) -> None:
    path = tmp_path / filename
    path.write_bytes(content(made))
    before = {p.name for p in tmp_path.iterdir()}
    code, _, err = weights(capsys, rig, path, *EXTRA.get(name, ()))
    assert_refused(code, err, path, expected, before)


def test_the_cases_cover_every_reader() -> None:
    suffixes = {Path(filename).suffix for _, filename, _, _ in CASES}
    assert suffixes == {".anim", ".csv", ".yaml", ".json", ".gltf", ".glb"}
    assert len(CASES) >= 90


def test_the_unchanged_files_are_read(rig: Path, tmp_path: Path, capsys) -> None:
    """The makers' files, unchanged, are good: each case fails by its change alone."""
    good = {"a.anim": anim_file(KEY + "    10 1 linear linear 1 0 0;\n"),
            "t.csv": take([row("00:00:00:00"), row("00:00:00:01", "0.75")]),
            "k.yaml": keyframes("      - {frame: 0, value: 0}\n      - {frame: 5, value: 1}\n"),
            "g.gltf": gltf(), "g.glb": gltf(glb=True)}
    for filename, made in good.items():
        path = tmp_path / filename
        path.write_bytes(content(made))
        code, _, err = weights(capsys, rig, path)
        assert code == 0, err
        assert (tmp_path / "w.csv").stat().st_size > 0
        (tmp_path / "w.csv").unlink()
        (tmp_path / "w.png").unlink()


# --- frame ranges and rates on the command line ------------------------------------------

@pytest.mark.parametrize("extra, expected", [
    (("--frames", "1-1000000000"), "limit of 1,000,000 frames"),
    (("--frames", "1-600000,1-600000"), "limit of 1,000,000 frames"),
    (("--frames", "99999999999999999999"), "limit of ±1,000,000,000"),
    (("--frames=-2000000000-0",), "limit of ±1,000,000,000"),
    (("--frames", "1" * 5000), "is not FRAME"),
    (("--fps", "1e-9"), "outside the limits"),
    (("--fps", "1e9"), "outside the limits"),
    (("--fps", "1e400"), "positive number"),
    (("--fps", "nan"), "positive number"),
    (("--take-fps", "inf"), "positive number"),
])
def test_hostile_ranges_and_rates(extra: tuple[str, ...], expected: str, rig: Path,
                                  tmp_path: Path, capsys) -> None:
    path = tmp_path / "k.yaml"
    path.write_text(keyframes("      - {frame: 0, value: 0}\n"))
    before = {p.name for p in tmp_path.iterdir()}
    code, _, err = weights(capsys, rig, path, *extra)
    assert code == 2 and err.startswith("facerig ERROR: weights: ") and expected in err, err
    assert "Traceback" not in err
    assert {p.name for p in tmp_path.iterdir()} == before


def test_a_range_past_the_limit_allocates_nothing() -> None:
    """A billion frames is refused by counting, before any array: instantly."""
    from facerig.curves.timing import parse_frame_range

    with pytest.raises(InputError, match="1,000,000 frames"):
        parse_frame_range("0-" + "9" * 9)
    assert parse_frame_range("1-1000000").size == 1_000_000
    assert parse_frame_range("1-10x99999999999999999999").tolist() == [1]


# --- counts past their limits (the limit lowered so that the file stays small) -----------

def test_anim_with_more_keys_than_the_limit(rig: Path, tmp_path: Path, capsys,
                                            monkeypatch) -> None:
    monkeypatch.setattr(anim, "MAX_KEYS", 50)
    path = tmp_path / "a.anim"
    path.write_text(anim_file("".join(f"    {i} 0 linear linear 1 0 0;\n" for i in range(60))))
    before = {p.name for p in tmp_path.iterdir()}
    code, _, err = weights(capsys, rig, path)
    assert_refused(code, err, path, "more than 50 keys", before)
    assert f"{path}:" in err  # placed at the line past the limit


def test_take_with_more_rows_than_the_limit(rig: Path, tmp_path: Path, capsys,
                                            monkeypatch) -> None:
    monkeypatch.setattr(livelink, "MAX_KEYS", 30)
    path = tmp_path / "t.csv"
    path.write_text(take([row(f"00:00:{i // 60:02d}:{i % 60:02d}") for i in range(40)]))
    before = {p.name for p in tmp_path.iterdir()}
    code, _, err = weights(capsys, rig, path)
    assert_refused(code, err, path, "more than 30 rows", before)
    assert f"{path}:32:" in err  # the header, 30 rows, then the row past the limit


def test_take_with_more_keys_than_a_file_may_hold(rig: Path, tmp_path: Path, capsys,
                                                  monkeypatch) -> None:
    monkeypatch.setattr(livelink, "MAX_FILE_KEYS", 52 * 9)
    path = tmp_path / "t.csv"
    path.write_text(take([row(f"00:00:00:{i:02d}") for i in range(10)]))
    before = {p.name for p in tmp_path.iterdir()}
    code, _, err = weights(capsys, rig, path)
    assert_refused(code, err, path, f"{52 * 9} keys a take may hold", before)
    assert f"{path}:11:" in err and "more than 9 rows of 52 curves" in err


def test_curve_key_count_limit() -> None:
    with pytest.raises(InputError, match=f"limit of {MAX_KEYS} keys"):
        Curve(np.arange(MAX_KEYS + 1, dtype=np.float64) * 1e-5, np.zeros(MAX_KEYS + 1))


# --- evaluation never returns NaN ---------------------------------------------------------

@pytest.mark.parametrize("infinity", ["linear", "cycleRelative"])
def test_far_evaluation_is_refused_not_nan(infinity: str) -> None:
    curve = Curve([0.0, 1e-6], [-1e6, 1e6], in_types="linear", out_types="linear",
                  post_infinity=infinity, name="steep")
    assert np.isfinite(curve.evaluate(np.array([0.0, 5e-7, 1e3]))).all()
    with pytest.raises(InputError, match="steep: evaluating at 1e\\+300 s overflows"):
        curve.evaluate(np.array([0.5, 1e300]))


def test_curves_at_every_limit_evaluate_finite() -> None:
    """Keys at the value, time, spacing and weight limits, every tangent rule: finite."""
    times = np.array([-1e7, -1e7 + 1e-6, 0.0, 1e-6, 1e7 - 1e-6, 1e7])
    values = np.array([1e6, -1e6, 1e6, -1e6, 1e6, -1e6])
    probe = np.concatenate([np.linspace(-1.1e7, 1.1e7, 2001), times, times + 5e-7])
    for tangent in ("linear", "flat", "spline", "clamped", "plateau", "auto", "fixed", "step"):
        for weighted in (False, True):
            curve = Curve(times, values, in_types=tangent, out_types=tangent,
                          in_angles=89.9999, out_angles=-89.9999, in_weights=1e6,
                          out_weights=1e6, weighted=weighted, pre_infinity="oscillate",
                          post_infinity="linear")
            assert np.isfinite(curve.evaluate(probe)).all(), (tangent, weighted)


# --- real processes -------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["anim-deep-nesting", "take-huge-cell", "gltf-base64-cut",
                                  "keys-value-1e308"])
def test_hostile_file_in_a_real_process(name: str, rig: Path, tmp_path: Path) -> None:
    _, filename, made, expected = next(c for c in CASES if c[0] == name)
    path = tmp_path / filename
    path.write_bytes(content(made))
    before = {p.name for p in tmp_path.iterdir()}
    done = subprocess.run([sys.executable, "-m", "facerig", "weights", str(rig), str(path),
                           "-o", str(tmp_path / "w.csv")], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith("facerig ERROR: weights: ") and str(path) in done.stderr
    assert expected in done.stderr and "Traceback" not in done.stderr
    assert done.stdout == "" or "Traceback" not in done.stdout
    assert {p.name for p in tmp_path.iterdir()} == before


def test_frame_bomb_in_a_real_process(rig: Path, tmp_path: Path) -> None:
    path = tmp_path / "k.yaml"
    path.write_text(keyframes("      - {frame: 0, value: 0}\n"))
    done = subprocess.run([sys.executable, "-m", "facerig", "weights", str(rig), str(path),
                           "--frames", "1-1000000000", "-o", str(tmp_path / "w.csv")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "limit of 1,000,000 frames" in done.stderr, done.stderr
    assert not (tmp_path / "w.csv").exists()


# --- any change to a good file: a curve or an InputError, nothing else ---------------------

JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-2**70, 2**70)
    | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner,
                                                                max_size=3),
    max_leaves=6)


def _members(value: object, path: tuple = ()) -> list[tuple]:
    """The path of every member of a JSON document."""
    found = [path] if path else []
    items = value.items() if isinstance(value, dict) else (
        enumerate(value) if isinstance(value, list) else ())
    for key, child in items:
        found += _members(child, path + (key,))
    return found


def _read_all(path: Path) -> None:
    """Read a curve file as ``weights`` does; every curve must evaluate finite."""
    try:
        curves = read_curves(path, fps=24.0)
    except InputError:
        return
    for curve in curves.values():
        try:
            values = curve.evaluate(np.linspace(-10, 10, 41))
        except InputError:
            continue
        assert np.isfinite(values).all()


@settings(max_examples=300)
@given(data=st.data(), glb=st.booleans())
def test_any_member_of_a_gltf_changed(data: st.DataObject, glb: bool, tmp_path_factory) -> None:
    doc = json.loads(gltf())
    if glb:
        doc["buffers"][0].pop("uri")
    for _ in range(data.draw(st.integers(1, 3))):
        members = _members(doc)
        where = data.draw(st.sampled_from(members))
        owner = doc
        for key in where[:-1]:
            owner = owner[key]
        if data.draw(st.booleans()):
            owner[where[-1]] = data.draw(JSON_VALUES)
        elif isinstance(owner, dict):
            del owner[where[-1]]
        else:
            owner.pop(where[-1])
    folder = tmp_path_factory.mktemp("gltf")
    path = folder / ("g.glb" if glb else "g.gltf")
    path.write_bytes(gltf(lambda d: (d.clear(), d.update(doc)), glb=glb))
    _read_all(path)


GOOD_TEXT = {
    "a.anim": anim_file(KEY + "    10 1 fixed spline 1 0 0 30 2;\n    20 0.5 auto auto 1 0 0;\n",
                        block="  weighted 1;\n  postInfinity cycleRelative;\n"),
    "t.csv": take([row("23:59:59:58"), "23:59:59:59,0", row("00:00:00:01", "0.75")]),
    "k.yaml": keyframes("      - {frame: 0, value: 0, in: fixed, in_angle: 30}\n"
                        "      - {time: 2.5, value: 1, tangent: spline}\n"),
    "k.json": json.dumps({"fps": 30, "channels": {"browInnerUp": {"keys": [
        {"frame": 0, "value": 0}, {"frame": 9, "value": 1, "tangent": "flat"}]}}}),
    "g.gltf": gltf().decode(),
}
GOOD_BYTES = {name: text.encode() for name, text in GOOD_TEXT.items()} | {
    "g.glb": gltf(glb=True)}
TOKENS = ["", "0", "-1", "\x00\x00\x00\x00", "\xff\xff\xff\x7f", "glTF", "null", "[]", "{}", "1e308", "1e400", "nan", "inf", "-inf", "1e-300", "99999999999999999999",
          "{", "}", ";", ",", ":", "\"", "'", "\n", "\x00", "\xff", "[", "]", "&a", "*a",
          "fixed", "step", "24:00:00:00", "9" * 400, "0.5", " ", "#", "//"]


@settings(max_examples=400)
@given(name=st.sampled_from(sorted(GOOD_BYTES)), data=st.data())
def test_any_edit_of_a_curve_file(name: str, data: st.DataObject, tmp_path_factory) -> None:
    text = GOOD_BYTES[name]
    for _ in range(data.draw(st.integers(1, 4))):
        at = data.draw(st.integers(0, len(text)))
        cut = data.draw(st.integers(0, 6))
        token = data.draw(st.sampled_from(TOKENS)).encode("latin-1")
        text = text[:at] + token + text[at + cut:]
    path = tmp_path_factory.mktemp("text") / name
    path.write_bytes(text)
    _read_all(path)


def _or_refused(parse: Callable[[str], object], text: str) -> object:
    """What ``parse`` makes of ``text``, or None where it refuses it (an InputError)."""
    try:
        return parse(text)
    except InputError:
        return None


@settings(max_examples=300)
@given(st.text(alphabet="0123456789-x,. :;", max_size=30))
def test_any_frame_range_is_frames_or_refused(text: str) -> None:
    from facerig.curves.timing import MAX_FRAME_NUMBER, MAX_FRAMES, parse_frame_range

    frames = _or_refused(parse_frame_range, text)
    if frames is None:
        return
    assert frames.dtype == np.int64 and 1 <= frames.size <= MAX_FRAMES
    assert np.abs(frames).max() <= MAX_FRAME_NUMBER


@settings(max_examples=300)
@given(st.text(alphabet="0123456789:;.", max_size=30))
def test_any_timecode_is_parts_or_refused(text: str) -> None:
    from facerig.curves.timing import split_timecode

    parts = _or_refused(split_timecode, text)
    if parts is None:
        return
    assert parts.hours < 24 and parts.minutes < 60 and parts.seconds < 60
    assert parts.frame < 1000 and 0 <= parts.fraction < 1


def test_a_take_of_thousands_of_unknown_columns_reports_ten(tmp_path: Path) -> None:
    columns = (*BLENDSHAPE_COLUMNS, *(f"Extra{i}" for i in range(5000)))
    path = tmp_path / "t.csv"
    path.write_text(take([row(f"00:00:00:0{i}") + ",7" * 5000 for i in range(2)],
                         columns=columns))
    lines: list[str] = []
    curves = read_curves(path, report=lines.append)
    ignored = next(line for line in lines if "ignoring column" in line)
    assert "'Extra9' (column 64" in ignored and "'Extra10'" not in ignored
    assert ignored.endswith(" and 4990 more") and len(curves) == 52
