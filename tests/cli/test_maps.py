"""`facerig blend` and `facerig methods` on real files, in-process and as a subprocess."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from facerig.maps.blend import blend_stack, describe, method_names
from facerig.cli import main
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, read_normals, write_normals

FACERIG = Path(sys.executable).with_name("facerig")
SIZE = (12, 10)  # rows, columns


@pytest.fixture
def maps(tmp_path, random_normals):
    """A base and two layers as 16-bit PNGs, and an RGBA mask, in tmp_path/in."""
    folder = tmp_path / "in"
    folder.mkdir()
    paths = {name: write_normals(folder / f"{name}.png", random_normals(*SIZE))
             for name in ("base", "l1", "l2")}
    mask = np.zeros((*SIZE, 4), np.float32)
    mask[..., 1] = np.linspace(0, 1, SIZE[1])  # green: a ramp, 0 at column 0
    mask[..., 3] = 1.0
    paths["mask"] = write_image(folder / "mask.png", mask, bits=8)
    return paths


@pytest.fixture
def out_dir(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    return folder


def run(capsys, *args):
    code = main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def library(maps, method, **options):
    read = {k: v for k, v in options.items() if k in ("convention", "encoding")}
    layers = [read_normals(maps["l1"], **read), read_normals(maps["l2"], **read)]
    return blend_stack(read_normals(maps["base"], **read), layers, method,
                       weights=options.get("weights"), masks=options.get("masks"))


@pytest.mark.parametrize("method", [*method_names(), "udk"])
def test_blend_equals_the_library_call(method, maps, out_dir, capsys, disk_format):
    out = out_dir / "r.exr"
    code, _, err = run(capsys, "blend", maps["base"], maps["l1"], maps["l2"],
                       "--method", method, "--float", "-o", out)
    assert (code, err) == (0, "")
    assert disk_format(out) == "float"
    np.testing.assert_allclose(read_image(out), library(maps, method) * 0.5 + 0.5, atol=1e-7)


@pytest.mark.parametrize("name, options, on_disk, step", [
    ("r.png", [], "uint16", 1 / 65535),
    ("r.png", ["--bits", "8"], "uint8", 1 / 255),
    ("r.tif", ["--bits", "32"], "float", 0),
    ("r.exr", [], "half", 2.0**-11),
    ("r.exr", ["--bits", "16"], "half", 2.0**-11),
    ("r.tga", [], "uint8", 1 / 255),
])
def test_output_depth_follows_the_format(name, options, on_disk, step, maps, out_dir, capsys,
                                         disk_format):
    out = out_dir / name
    code, _, err = run(capsys, "blend", maps["base"], maps["l1"], "-o", out, *options)
    assert (code, err) == (0, "")
    assert disk_format(out) == on_disk
    expected = blend_stack(read_normals(maps["base"]), [read_normals(maps["l1"])]) * 0.5 + 0.5
    np.testing.assert_allclose(read_image(out), expected, atol=step / 2 + 1e-7)
    assert sorted(p.name for p in out_dir.iterdir()) == [name]


def test_weights_and_masks(maps, out_dir, capsys):
    out = out_dir / "r.exr"
    code, _, err = run(capsys, "blend", maps["base"], maps["l1"], maps["l2"], "--method", "rnm",
                       "--weights", "0.5, 2", "--masks", f"none,{maps['mask']}:G",
                       "--float", "-o", out)
    assert (code, err) == (0, "")
    ramp = read_mask(maps["mask"], "G")
    expected = library(maps, "rnm", weights=[0.5, 2.0], masks=[None, ramp])
    np.testing.assert_allclose(read_image(out), expected * 0.5 + 0.5, atol=1e-7)
    # column 0 of the mask is 0: there only layer 1, at half weight, shows
    only_l1 = library(maps, "rnm", weights=[0.5, 0.0])
    np.testing.assert_allclose(read_image(out)[:, 0], only_l1[:, 0] * 0.5 + 0.5, atol=1e-7)
    assert not np.allclose(read_image(out), only_l1 * 0.5 + 0.5, atol=1e-3)


def test_zero_weights_return_the_base(maps, out_dir, capsys):
    out = out_dir / "r.exr"
    code, _, _ = run(capsys, "blend", maps["base"], maps["l1"], maps["l2"], "--method", "average",
                     "--weights", "0,0", "--float", "-o", out)
    assert code == 0
    np.testing.assert_allclose(read_normals(out), read_normals(maps["base"]), atol=1e-7)


def test_directx_convention(tmp_path, random_normals, out_dir, capsys):
    n = {k: random_normals(*SIZE) for k in ("base", "l1")}
    dx = {k: write_normals(tmp_path / f"{k}.png", v, convention="dx") for k, v in n.items()}
    out = out_dir / "r.exr"
    code, _, _ = run(capsys, "blend", dx["base"], dx["l1"], "--convention", "dx", "--method",
                     "whiteout", "--float", "-o", out)
    assert code == 0
    expected = blend_stack(read_normals(dx["base"], convention="dx"),
                           [read_normals(dx["l1"], convention="dx")], "whiteout")
    np.testing.assert_allclose(read_normals(out, convention="dx"), expected, atol=1e-6)
    # the output is DirectX too: its stored green is the OpenGL result's, flipped
    np.testing.assert_allclose(read_image(out)[..., 1], 0.5 - expected[..., 1] * 0.5, atol=1e-7)
    np.testing.assert_allclose(expected, blend_stack(n["base"], [n["l1"]], "whiteout"),
                               atol=2e-4)


def test_signed_encoding(tmp_path, random_normals, out_dir, capsys):
    n = {k: random_normals(*SIZE) for k in ("base", "l1")}
    signed = {k: write_normals(tmp_path / f"{k}.exr", v, encoding="signed", bits=32)
              for k, v in n.items()}
    out = out_dir / "r.exr"
    code, _, _ = run(capsys, "blend", signed["base"], signed["l1"], "--encoding", "signed",
                     "--method", "derivative", "--float", "-o", out)
    assert code == 0
    stored = read_image(out)
    assert stored.min() < 0
    np.testing.assert_allclose(stored, blend_stack(n["base"], [n["l1"]], "derivative"), atol=1e-6)


def test_methods_lists_every_method_with_its_source(capsys):
    code, out, _ = run(capsys, "methods")
    assert code == 0
    lines = out.splitlines()
    assert len(lines) == len(method_names())
    for line, name in zip(lines, method_names()):
        assert line.split()[0] == name and line.endswith(describe(name))
    assert "udn (udk)" in out


def test_subprocess_blend_and_error(maps, out_dir, disk_format):
    assert FACERIG.exists()
    out = out_dir / "r.png"
    done = subprocess.run([FACERIG, "blend", maps["base"], maps["l1"], "--method", "surface",
                           "--bits", "8", "-o", out], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert disk_format(out) == "uint8"
    expected = blend_stack(read_normals(maps["base"]), [read_normals(maps["l1"])], "surface")
    np.testing.assert_allclose(read_image(out), expected * 0.5 + 0.5, atol=0.5 / 255 + 1e-7)
    missing = maps["base"].with_name("nope.png")
    done = subprocess.run([FACERIG, "blend", maps["base"], missing, "-o", out_dir / "x.png"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr == f"facerig ERROR: blend: {missing}: does not exist\n"
    assert sorted(p.name for p in out_dir.iterdir()) == ["r.png"]


# --- bad input: exit code 2, a message naming the file, and nothing written ----------------

def _text_png(folder: Path) -> Path:
    path = folder / "notes.png"
    path.write_text("this is not a PNG\n")
    return path


def _grey(folder: Path) -> Path:
    return write_image(folder / "grey.png", np.full(SIZE, 0.5, np.float32), bits=8)


def _small(folder: Path) -> Path:
    return write_normals(folder / "small.png", np.broadcast_to(np.float32([0, 0, 1]), (4, 4, 3)))


def _nan(folder: Path) -> Path:
    px = np.full((*SIZE, 3), [0.5, 0.5, 1.0], np.float32)
    px[3, 7] = np.nan
    px[5, 2, 2] = np.nan
    return write_image(folder / "nan.exr", px, bits=32)


BAD = {  # case: (the arguments before -o, given the maps and their folder; the message's parts)
    "missing layer": (lambda m, f: [m["base"], f / "nope.png"], ["nope.png: does not exist"]),
    "missing base": (lambda m, f: [f / "nope.exr", m["l1"]], ["nope.exr: does not exist"]),
    "text as png": (lambda m, f: [m["base"], _text_png(f)],
                    ["notes.png: exists but cannot be read"]),
    "sizes": (lambda m, f: [m["base"], _small(f)], ["small.png is 4x4 but", "base.png is 10x12"]),
    "one channel": (lambda m, f: [m["base"], _grey(f)],
                    ["grey.png: expected 2 or 3 channels", "(12, 10, 1)"]),
    "method": (lambda m, f: [m["base"], m["l1"], "--method", "multiply"],
               ["unknown blend method 'multiply'; valid methods: average, overlay, photoshop, "
                "udn, compound, whiteout, derivative, rnm, surface, udk"]),
    "nan": (lambda m, f: [m["base"], _nan(f)],
            ["nan.exr: 2 texel(s) with z <= 0 or NaN, the first at row 3, column 7", "--repair"]),
    "weights count": (lambda m, f: [m["base"], m["l1"], m["l2"], "--weights", "0.5"],
                      ["--weights has 1 item(s) for 2 layer(s)"]),
    "weights value": (lambda m, f: [m["base"], m["l1"], "--weights", "half"],
                      ["--weights: 'half' is not a number"]),
    "weights nan": (lambda m, f: [m["base"], m["l1"], "--weights", "nan"],
                    ["--weights: 'nan' is not a finite number"]),
    "weights inf": (lambda m, f: [m["base"], m["l1"], "--weights=-inf"],
                    ["--weights: '-inf' is not a finite number"]),
    "weights overflow": (lambda m, f: [m["base"], m["l1"], "--weights", "1e400"],
                         ["--weights: '1e400' is not a finite number"]),
    "masks count": (lambda m, f: [m["base"], m["l1"], "--masks", "a.png,b.png"],
                    ["--masks has 2 item(s) for 1 layer(s)"]),
    "mask channel": (lambda m, f: [m["base"], m["l1"], "--masks", f"{m['base']}:A"],
                     ["base.png: mask channel 'A' does not exist; it has R, G, B"]),
    "mask size": (lambda m, f: [m["base"], m["l1"], "--masks", f"{_small(f)}:R"],
                  ["small.png is 4x4 but", "base.png is 10x12"]),
    "bits for png": (lambda m, f: [m["base"], m["l1"], "--float"],
                     ["r.png: PNG cannot store 32-bit data"]),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input(case, maps, out_dir, capsys):
    make_args, expected = BAD[case]
    args = make_args(maps, maps["base"].parent)
    before = sorted(p.name for p in maps["base"].parent.iterdir())
    code, out, err = run(capsys, "blend", *args, "-o", out_dir / "r.png")
    assert code == 2
    assert err.startswith("facerig ERROR: blend: ") and err.count("\n") == 1
    for text in expected:
        assert text in err
    assert out == ""
    assert list(out_dir.iterdir()) == []
    assert sorted(p.name for p in maps["base"].parent.iterdir()) == before


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads files whatever their mode")
def test_unreadable_permissions(maps, out_dir, capsys):
    maps["l1"].chmod(0)
    code, _, err = run(capsys, "blend", maps["base"], maps["l1"], "-o", out_dir / "r.png")
    assert code == 2 and f"{maps['l1']}: exists but cannot be read" in err
    assert list(out_dir.iterdir()) == []


def test_nan_texels_accepted_with_repair(maps, out_dir, capsys):
    nan = _nan(maps["base"].parent)
    code, _, err = run(capsys, "blend", maps["base"], nan, "--repair", "-o", out_dir / "r.exr")
    assert (code, err) == (0, "")
    out = read_normals(out_dir / "r.exr")
    assert np.all(out[..., 2] > 0)
    np.testing.assert_allclose(out[3, 7], read_normals(maps["base"])[3, 7], atol=1e-3)


@pytest.mark.parametrize("target, expected", [
    (lambda d: d / "missing" / "r.png", "cannot write, folder"),
    (lambda d: d / "folder.png", "folder.png: cannot write, it is a folder"),
])
def test_unwritable_output(target, expected, maps, out_dir, capsys):
    (out_dir / "folder.png").mkdir()
    out = target(out_dir)
    code, _, err = run(capsys, "blend", maps["base"], maps["l1"], "-o", out)
    assert code == 2
    assert expected in err and str(out) in err
    assert [p.name for p in out_dir.iterdir()] == ["folder.png"]
    assert list((out_dir / "folder.png").iterdir()) == []
