"""glTF 2.0 morph-weight animations built byte by byte, read back as worked by hand."""

from __future__ import annotations

import base64
import csv
import json
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from facerig.curves.readers import read_curves
from facerig.errors import InputError
from facerig.curves.readers.gltf import parse_gltf


class Builder:
    """A minimal glTF document: one mesh with morph targets and one weights animation."""

    def __init__(self, targets=("browInnerUp", "jawOpen")) -> None:
        self.blob = bytearray()
        self.doc = {
            "asset": {"version": "2.0"},
            "buffers": [], "bufferViews": [], "accessors": [],
            "meshes": [{"primitives": [{"attributes": {}, "targets": [{}] * len(targets)}],
                        "extras": {"targetNames": list(targets)} if targets else {}}],
            "nodes": [{"mesh": 0, "name": "face"}],
            "animations": [{"name": "take", "channels": [], "samplers": []}],
        }

    def accessor(self, values, dtype="<f4", component=5126, normalized=False, stride=None):
        array = np.asarray(values, dtype=dtype).reshape(-1, 1)
        raw = array.tobytes()
        if stride:  # interleave with padding bytes to exercise byteStride
            item = array.dtype.itemsize
            raw = b"".join(raw[i:i + item] + b"\xee" * (stride - item)
                           for i in range(0, len(raw), item))
        while len(self.blob) % 4:
            self.blob.append(0)
        view = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(raw)}
        if stride:
            view["byteStride"] = stride
        self.blob += raw
        self.doc["bufferViews"].append(view)
        spec = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": component,
                "count": array.shape[0], "type": "SCALAR"}
        if normalized:
            spec["normalized"] = True
        self.doc["accessors"].append(spec)
        return len(self.doc["accessors"]) - 1

    def animate(self, times, weights, mode="LINEAR", **options):
        animation = self.doc["animations"][0]
        animation["samplers"].append({"input": self.accessor(times),
                                      "output": self.accessor(weights, **options),
                                      "interpolation": mode})
        animation["channels"].append({"sampler": len(animation["samplers"]) - 1,
                                      "target": {"node": 0, "path": "weights"}})
        return self

    def gltf(self) -> bytes:
        payload = base64.b64encode(bytes(self.blob)).decode()
        self.doc["buffers"] = [{"byteLength": len(self.blob),
                                "uri": f"data:application/octet-stream;base64,{payload}"}]
        return json.dumps(self.doc).encode()

    def glb(self) -> bytes:
        self.doc["buffers"] = [{"byteLength": len(self.blob)}]
        text = json.dumps(self.doc).encode()
        text += b" " * (-len(text) % 4)
        blob = bytes(self.blob) + b"\0" * (-len(self.blob) % 4)
        body = (struct.pack("<II", len(text), 0x4E4F534A) + text
                + struct.pack("<II", len(blob), 0x004E4942) + blob)
        return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


# Two targets over three keys, interleaved per key as glTF stores them.
TIMES = [0.0, 1.0, 2.0]
WEIGHTS = [0.0, 1.0, 1.0, 0.0, 0.5, 0.5]


def test_linear():
    curves = parse_gltf(Builder().animate(TIMES, WEIGHTS).gltf())
    assert list(curves) == ["browInnerUp", "jawOpen"]
    np.testing.assert_allclose(curves["browInnerUp"].evaluate([0.5, 1.5, 3]), [0.5, 0.75, 0.5])
    np.testing.assert_allclose(curves["jawOpen"].evaluate([0.5, 1.5, -1]), [0.5, 0.25, 1.0])


def test_step():
    curves = parse_gltf(Builder().animate(TIMES, WEIGHTS, "STEP").gltf())
    np.testing.assert_allclose(curves["browInnerUp"].evaluate([0.5, 1.0, 1.99]), [0, 1, 1])


def test_cubicspline_is_the_spec_hermite():
    # Key 0: in 9, value 0, out 1.5; key 1 (2 s later): in -0.5, value 1, out 9.
    # Spec, at s = 0.5: h10 = 1/8, h11 = -1/8, so 2 * 1.5 / 8 + 1/2 + 2 * 0.5 / 8 = 1.
    builder = Builder(targets=("smile",))
    curves = parse_gltf(builder.animate([0.0, 2.0], [9, 0, 1.5, -0.5, 1, 9],
                                        "CUBICSPLINE").gltf())
    smile = curves["smile"]
    assert smile.evaluate(1.0) == pytest.approx(1.0, abs=1e-9)
    s = np.linspace(0, 1, 9)
    spec = ((2 * s**3 - 3 * s**2 + 1) * 0 + 2 * (s**3 - 2 * s**2 + s) * 1.5
            + (-2 * s**3 + 3 * s**2) * 1 + 2 * (s**3 - s**2) * -0.5)
    np.testing.assert_allclose(smile.evaluate(2 * s), spec, atol=1e-9)


def test_normalized_integers_and_byte_stride():
    weights = np.array([0, 255, 128, 51, 255, 0], dtype=np.uint8)
    curves = parse_gltf(Builder().animate(TIMES, weights, dtype="<u1", component=5121,
                                          normalized=True, stride=4).gltf())
    np.testing.assert_allclose(curves["browInnerUp"].values, [0, 128 / 255, 1])
    np.testing.assert_allclose(curves["jawOpen"].values, [1, 51 / 255, 0])
    signed = np.array([0, 32767, -32767, 16384, 0, 0], dtype=np.int16)
    curves = parse_gltf(Builder().animate(TIMES, signed, dtype="<i2", component=5122,
                                          normalized=True).gltf())
    np.testing.assert_allclose(curves["browInnerUp"].values, [0, -1, 0])


def test_glb_and_external_buffer(tmp_path):
    builder = Builder().animate(TIMES, WEIGHTS)
    (tmp_path / "take.glb").write_bytes(builder.glb())
    glb = read_curves(tmp_path / "take.glb")
    (tmp_path / "take data.bin").write_bytes(bytes(builder.blob))
    builder.doc["buffers"] = [{"byteLength": len(builder.blob), "uri": "take%20data.bin"}]
    (tmp_path / "take.gltf").write_text(json.dumps(builder.doc))
    external = read_curves(tmp_path / "take.gltf")
    for curves in (glb, external):
        np.testing.assert_allclose(curves["jawOpen"].evaluate(1.5), 0.25)
    (tmp_path / "take data.bin").unlink()
    with pytest.raises(InputError, match="take data.bin: glTF buffer does not exist"):
        read_curves(tmp_path / "take.gltf")


def test_unnamed_targets():
    builder = Builder(targets=()).animate(TIMES, WEIGHTS)
    builder.doc["meshes"][0]["primitives"][0]["targets"] = [{}, {}]
    assert list(parse_gltf(builder.gltf())) == ["target0", "target1"]


def _named_by(builder: Builder, mesh=None, accessors=None, primitive=None) -> list[str]:
    doc = builder.doc
    doc["meshes"][0]["extras"] = {"targetNames": mesh} if mesh else {}
    primitive_spec = doc["meshes"][0]["primitives"][0]
    primitive_spec["targets"] = [{}, {}]
    if accessors:  # each target's POSITION accessor, named as some exporters name it
        primitive_spec["targets"] = []
        for name in accessors:
            index = builder.accessor([0.0, 0.0, 0.0])
            doc["accessors"][index]["name"] = name
            primitive_spec["targets"].append({"NORMAL": index, "POSITION": index})
    if primitive:
        primitive_spec["extras"] = {"targetNames": primitive}
    return list(parse_gltf(builder.gltf()))


def test_target_names_from_where_exporters_put_them():
    def build():
        return Builder(targets=()).animate(TIMES, WEIGHTS)

    every = {"mesh": ["browInnerUp", "jawOpen"], "accessors": ["brow", "jaw"],
             "primitive": ["b", "j"]}
    assert _named_by(build(), **every) == ["browInnerUp", "jawOpen"]   # mesh.extras first
    assert _named_by(build(), accessors=["brow", "jaw"], primitive=["b", "j"]) == ["brow", "jaw"]
    assert _named_by(build(), primitive=["b", "j"]) == ["b", "j"]
    # a source that does not name every target once is passed over
    assert _named_by(build(), mesh=["only one"], accessors=["brow", "brow"],
                     primitive=["b", "j"]) == ["b", "j"]
    assert _named_by(build(), accessors=["brow", ""]) == ["target0", "target1"]


def test_animation_by_name_or_index():
    builder = Builder().animate(TIMES, WEIGHTS)
    first = builder.doc["animations"][0]
    builder.doc["animations"] = [first, {**first, "name": "blink"},
                                 {k: v for k, v in first.items() if k != "name"}]
    builder.doc["animations"][1]["channels"] = [dict(first["channels"][0], sampler=1)]
    builder.doc["animations"][1]["samplers"] = [first["samplers"][0],
                                                {**first["samplers"][0], "interpolation": "STEP"}]
    gltf = builder.gltf()
    linear = parse_gltf(gltf)["jawOpen"].evaluate(0.5)
    assert linear == pytest.approx(0.5)
    assert parse_gltf(gltf, animation="take")["jawOpen"].evaluate(0.5) == pytest.approx(0.5)
    for chosen in ("blink", 1, "1"):
        assert parse_gltf(gltf, animation=chosen)["jawOpen"].evaluate(0.5) == 1.0  # STEP
    with pytest.raises(InputError, match="bad.gltf: no animation named or numbered 'walk'; it "
                                         "has #0 'take', #1 'blink', #2 '\\(unnamed\\)'"):
        parse_gltf(gltf, source="bad.gltf", animation="walk")
    with pytest.raises(InputError, match="named or numbered 3; it has #0"):
        parse_gltf(gltf, source="bad.gltf", animation=3)


@pytest.mark.parametrize("change, message", [
    (lambda b: b.doc["animations"][0]["samplers"][0].update(interpolation="CUBIC"),
     "unknown interpolation 'CUBIC'"),
    (lambda b: b.doc["accessors"][1].update(count=99), "run past the end of bufferView"),
    (lambda b: b.doc["accessors"][1].update(count=5), "5 output values for 3 keys"),
    (lambda b: b.doc["animations"][0]["channels"][0].update(sampler=4), "sampler 4 does not"),
    (lambda b: b.doc["nodes"][0].pop("mesh"), "has no mesh"),
    (lambda b: b.doc.update(animations=[]), "holds no animations"),
    (lambda b: b.doc["asset"].update(version="1.0"), "expected 2.x"),
])
def test_bad_documents(change, message):
    builder = Builder().animate(TIMES, WEIGHTS)
    change(builder)
    with pytest.raises(InputError, match=message):
        parse_gltf(builder.gltf(), source="bad.gltf")


def test_times_out_of_order():
    with pytest.raises(InputError, match="key 2 at 0.5 s does not come after key 1"):
        parse_gltf(Builder().animate([0.0, 1.0, 0.5], WEIGHTS).gltf(), source="bad.gltf")


def test_not_json():
    with pytest.raises(InputError, match="bad.gltf:1:2: not valid JSON"):
        parse_gltf(b"{nope", source="bad.gltf")
    with pytest.raises(InputError, match="GLB header is truncated"):
        parse_gltf(b"glTF? no", source="bad.glb")


# --- `facerig weights --animation` in a real process ---------------------------------------

@pytest.fixture
def two_takes(tmp_path: Path, two_layer_rig: Path) -> tuple[Path, Path]:
    """A rig reading browInnerUp and jawOpen, and a glTF of two animations of them:
    #0 'take' over 0..2 s and #1 'blink' over 0..1 s, with other keys."""
    builder = Builder().animate(TIMES, WEIGHTS)
    sampler = {"input": builder.accessor([0.0, 0.5, 1.0]),
               "output": builder.accessor([0.2, 0.9, 0.6, 0.3, 1.0, 0.0]),
               "interpolation": "LINEAR"}
    builder.doc["animations"].append({"name": "blink", "samplers": [sampler], "channels": [
        {"sampler": 0, "target": {"node": 0, "path": "weights"}}]})
    (tmp_path / "face.gltf").write_bytes(builder.gltf())
    return two_layer_rig, tmp_path / "face.gltf"


def run_weights(rig: Path, curves: Path, *options: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "facerig", "weights", str(rig), str(curves),
                           "--fps", "4", "-o", str(curves.parent / "w.csv"), *options],
                          capture_output=True, text=True, timeout=120, check=False)


def read_rows(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(newline="") as stream:
        header, *rows = list(csv.reader(stream))
    return header, np.array(rows, dtype=np.float64)


# The keys of each animation joined by straight lines at 4 fps, worked out by hand.
TAKE_ROWS = {"brow": [0, 0.25, 0.5, 0.75, 1, 0.875, 0.75, 0.625, 0.5],
             "jaw": [1, 0.75, 0.5, 0.25, 0, 0.125, 0.25, 0.375, 0.5]}
BLINK_ROWS = {"brow": [0.2, 0.4, 0.6, 0.8, 1.0], "jaw": [0.9, 0.6, 0.3, 0.15, 0.0]}


@pytest.mark.parametrize("options, expected", [
    ((), TAKE_ROWS), (("--animation", "take"), TAKE_ROWS), (("--animation", "0"), TAKE_ROWS),
    (("--animation", "blink"), BLINK_ROWS), (("--animation", "1"), BLINK_ROWS),
])
def test_weights_follow_the_animation_chosen(two_takes, options, expected):
    rig, gltf = two_takes
    done = run_weights(rig, gltf, *options)
    assert done.returncode == 0, done.stderr
    header, table = read_rows(gltf.parent / "w.csv")
    assert header == ["frame", "seconds", "brow", "jaw"]
    frames = np.arange(len(expected["brow"]))
    np.testing.assert_array_equal(table[:, 0], frames)
    np.testing.assert_allclose(table[:, 1], frames / 4, atol=1e-6)
    np.testing.assert_allclose(table[:, 2], expected["brow"], atol=1e-6)
    np.testing.assert_allclose(table[:, 3], expected["jaw"], atol=1e-6)


@pytest.mark.parametrize("chosen, shown", [("walk", "'walk'"), ("2", "'2'")])
def test_an_unknown_animation_is_refused_with_the_files_list(two_takes, chosen, shown):
    rig, gltf = two_takes
    before = sorted(p.name for p in gltf.parent.iterdir())
    done = run_weights(rig, gltf, "--animation", chosen)
    assert done.returncode == 2, done.stderr
    assert done.stderr == (f"facerig ERROR: weights: {gltf}: no animation named or numbered "
                           f"{shown}; it has #0 'take', #1 'blink'\n"), done.stderr
    assert sorted(p.name for p in gltf.parent.iterdir()) == before  # no weights written
