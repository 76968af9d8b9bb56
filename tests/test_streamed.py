"""The strip-by-strip fold behind `facerig blend`, on real files: the whole-map fold's
values across every strip boundary, errors placed in the whole file, nothing left behind."""

from __future__ import annotations

import signal
import subprocess
import sys

import numpy as np
import OpenImageIO as oiio
import pytest

import facerig.engine.streamed as streamed
from facerig.cli import main
from facerig.errors import InputError
from facerig.engine.streamed import MaskFile, fold_files
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, read_normals, write_normals
from facerig.maps.blend import blend_stack, method_names
from facerig.maps.normals import encode

SIZE = (70, 45)  # rows: no strip size below divides them


@pytest.fixture
def inputs(tmp_path, random_normals, rng):
    """A 16-bit PNG base, an EXR and a TIFF layer, and a float EXR mask with zeros."""
    base = write_normals(tmp_path / "base.png", random_normals(*SIZE))
    l1 = write_normals(tmp_path / "l1.exr", random_normals(*SIZE, min_z=0.5), bits="32")
    l2 = write_normals(tmp_path / "l2.tif", random_normals(*SIZE))
    mask = np.zeros((*SIZE, 3), np.float32)
    mask[..., 1] = rng.random(SIZE) * (rng.random(SIZE) > 0.3)
    return base, l1, l2, write_image(tmp_path / "mask.exr", mask, bits="32")


@pytest.mark.parametrize("method", method_names())
@pytest.mark.parametrize("rows, folds", [(1, 3), (16, 1), (16, 3), (64, 2), (128, 2)])
def test_strips_hold_the_whole_map_fold_exactly(method, rows, folds, inputs, tmp_path,
                                                 monkeypatch):
    base, l1, l2, mask = inputs
    monkeypatch.setattr(streamed, "FOLDS", folds)
    out = tmp_path / "out.exr"
    fold_files(base, [l1, l2], out, method=method, weights=[0.7, -1.3],
               masks=[None, MaskFile(mask, "G")], bits="32", rows=rows)
    expected = blend_stack(read_normals(base), [read_normals(l1), read_normals(l2)], method,
                           weights=[0.7, -1.3], masks=[None, read_mask(mask, "G")])
    np.testing.assert_array_equal(read_image(out), encode(expected))
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_directx_and_signed_maps_fold_as_whole_maps(tmp_path, random_normals):
    n = [random_normals(*SIZE) for _ in range(2)]
    dx = [write_normals(tmp_path / f"{i}.exr", v, convention="dx", encoding="signed",
                        bits="32") for i, v in enumerate(n)]
    out = tmp_path / "out.exr"
    fold_files(dx[0], [dx[1]], out, method="rnm", convention="dx", encoding="signed",
               bits="32", rows=16)
    expected = blend_stack(n[0], [n[1]], "rnm")
    np.testing.assert_allclose(read_normals(out, convention="dx", encoding="signed"), expected,
                               atol=1e-6)
    assert read_image(out)[..., 1].mean() * expected[..., 1].mean() < 0  # green stored flipped


def test_a_bad_texel_deep_in_the_map_is_placed_in_the_whole_file(inputs, tmp_path, capsys):
    base, _, _, _ = inputs
    pixels = read_image(base)
    pixels[65, 3] = np.nan  # both in the second strip of 64 rows
    pixels[68, 40, 2] = 0.2  # z < 0 once decoded
    bad = write_image(tmp_path / "bad.exr", pixels, bits="32")
    out = tmp_path / "out"
    out.mkdir()
    code = main(["blend", str(base), str(bad), "-o", str(out / "r.exr")])
    err = capsys.readouterr().err
    assert code == 2
    assert err == (f"facerig ERROR: blend: {bad}: 2 texel(s) with z <= 0 or NaN, the first at "
                   f"row 65, column 3; pass --repair to fix them\n")
    assert list(out.iterdir()) == []


def test_a_mask_with_nan_is_refused_and_nothing_is_written(inputs, tmp_path, capsys):
    base, l1, _, _ = inputs
    mask = np.ones(SIZE, np.float32)
    mask[69, 44] = np.inf
    path = write_image(tmp_path / "m.exr", mask, bits="32")
    out = tmp_path / "out"
    out.mkdir()
    code = main(["blend", str(base), str(l1), "--masks", str(path), "-o", str(out / "r.png")])
    assert code == 2
    assert f"{path}: mask holds NaN or infinite values" in capsys.readouterr().err
    assert list(out.iterdir()) == []


@pytest.mark.parametrize("options, codec", [([], "piz"), (["--compression", "zip"], "zip"),
                                            (["--compression", "none"], "none")])
def test_exr_codec_default_and_choice(options, codec, inputs, tmp_path, capsys):
    base, l1, _, _ = inputs
    out = tmp_path / "r.exr"
    assert main(["blend", str(base), str(l1), "-o", str(out), *options]) == 0
    image = oiio.ImageInput.open(str(out))
    assert image.spec().get_string_attribute("compression") == codec
    image.close()
    expected = blend_stack(read_normals(base), [read_normals(l1)]) * 0.5 + 0.5
    np.testing.assert_allclose(read_image(out), expected, atol=2.0**-11)


@pytest.mark.parametrize("name, codec, message", [
    ("r.exr", "dwaa", "--compression dwaa is lossy (for half-bit data) and its pixels are data"),
    ("r.exr", "lzw", "--compression lzw: not a OpenEXR codec"),
    ("r.png", "zip", "--compression zip: PNG files take no codec"),
])
def test_a_codec_the_output_cannot_take_is_refused(name, codec, message, inputs, tmp_path,
                                                   capsys):
    base, l1, _, _ = inputs
    out = tmp_path / "out"
    out.mkdir()
    code = main(["blend", str(base), str(l1), "--compression", codec, "-o", str(out / name)])
    assert code == 2 and message in capsys.readouterr().err
    assert list(out.iterdir()) == []


def test_counts_and_weights_are_checked_before_anything_is_read(inputs, tmp_path):
    base, l1, l2, _ = inputs
    out = tmp_path / "out.exr"
    with pytest.raises(InputError, match=r"^2 layer\(s\) but 1 weight\(s\) and 2 mask\(s\)$"):
        fold_files(base, [l1, l2], out, weights=[1.0])
    with pytest.raises(InputError, match=r"weights \[1.0, nan\]: expected finite numbers"):
        fold_files(base, [l1, l2], out, weights=[1.0, float("nan")])
    assert not out.exists()


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_mid_blend_stops_every_thread_and_leaves_the_old_output(sig, code, tmp_path,
                                                                          random_normals,
                                                                          wait_for_write):
    """A real process, its reader, folds and writer busy on 2048 rows: the signal ends it
    promptly, with the old output and no temporary left."""
    maps = [write_normals(tmp_path / f"{i}.exr", random_normals(2048, 2048), bits="32")
            for i in range(2)]
    out = tmp_path / "out"
    out.mkdir()
    old = write_normals(out / "r.exr", random_normals(8, 8))
    before = old.read_bytes()
    run = subprocess.Popen([sys.executable, "-m", "facerig", "blend", str(maps[0]),
                            str(maps[1]), "--method", "surface", "--compression", "zip",
                            "-o", str(old)], stderr=subprocess.PIPE, text=True)
    wait_for_write(run, out)
    run.send_signal(sig)
    _, err = run.communicate(timeout=30)
    assert run.returncode == code, err
    assert "nothing was written" in err
    assert sorted(p.name for p in out.iterdir()) == ["r.exr"]
    assert old.read_bytes() == before
