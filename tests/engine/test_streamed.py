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
from facerig.engine.streamed import (MaskFile, _decode_planes, _encode_into, fold_files,
                                     reuse_freed_memory)
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, read_normals, write_normals
from facerig.maps.blend import blend_stack, method_names
from facerig.maps.normals import decode, encode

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


def bits(values: np.ndarray) -> np.ndarray:
    """The float32 values' bit patterns, so that -0.0, NaN and every rounding count."""
    return np.ascontiguousarray(values, dtype=np.float32).view(np.uint32)


CODINGS = [("gl", "encoded"), ("dx", "encoded"), ("gl", "signed"), ("dx", "signed")]


@pytest.mark.parametrize("convention, encoding", CODINGS)
@pytest.mark.parametrize("channels", [3, 4])
def test_decoding_into_planes_is_decode_bit_for_bit(convention, encoding, channels,
                                                    random_normals, rng):
    """Stored values that are not unit length (scaled 0.2-3x), flat and at the steepest
    tilt allowed, with an alpha channel or not: the planes hold decode's values."""
    n = random_normals(*SIZE, min_z=0.05) * rng.uniform(0.2, 3.0, SIZE + (1,)).astype(np.float32)
    n[0, :5] = [0, 0, 1]
    stored = encode(n, convention=convention, encoding=encoding)
    pixels = np.concatenate([stored, rng.random(SIZE + (1,), np.float32)], -1)[..., :channels]
    planes = np.empty((3, *SIZE), np.float32)
    assert _decode_planes(pixels, planes, np.empty((2, *SIZE), np.float32), convention,
                          encoding)
    expected = decode(pixels, convention=convention, encoding=encoding, compiled=False)
    np.testing.assert_array_equal(bits(planes.transpose(1, 2, 0)), bits(expected))


@pytest.mark.parametrize("texel, refused", [
    ([np.nan, 0.5, 1.0], True), ([0.5, np.inf, 1.0], True), ([0.5, 0.5, np.nan], True),
    ([0.5, 0.5, 0.5], True), ([0.5, 0.5, 0.2], True), ([1e20, 0.5, 1.0], False)])
def test_decoding_into_planes_leaves_to_decode_what_its_scan_finds(texel, refused,
                                                                   random_normals):
    """NaN, infinity, z = 0 (a zero vector) and z < 0, which decode refuses, and a length
    that overflows, which decode's slower sequence normalises: the planes take none."""
    pixels = encode(random_normals(*SIZE))
    pixels[40, 7] = texel
    assert not _decode_planes(pixels, np.empty((3, *SIZE), np.float32),
                              np.empty((2, *SIZE), np.float32), "gl", "encoded")
    if refused:
        with pytest.raises(InputError, match="1 texel"):
            decode(pixels, compiled=False)


@pytest.mark.parametrize("convention, encoding", CODINGS)
@pytest.mark.parametrize("planar", [True, False])
def test_encoding_into_a_strip_is_encode_bit_for_bit(convention, encoding, planar,
                                                     random_normals):
    n = random_normals(*SIZE)
    n[0, 0] = [-0.0, 0.0, 1.0]
    normals = np.ascontiguousarray(n.transpose(2, 0, 1)).transpose(1, 2, 0) if planar else n
    out = np.empty((*SIZE, 3), np.float32)
    _encode_into(normals, out, convention, encoding)
    np.testing.assert_array_equal(bits(out), bits(encode(n, convention=convention,
                                                         encoding=encoding)))


@pytest.mark.parametrize("method", ["compound", "rnm", "surface"])
@pytest.mark.parametrize("case", ["dx signed", "two channels", "rgba", "repaired"])
def test_every_decoding_folds_as_the_whole_map(method, case, tmp_path, random_normals):
    """The planes' path and decode's own (a two-channel map, a block that is repaired, a
    valid block whose low texel is lifted) give the whole-map fold's bits, in any mix."""
    options = {"dx signed": dict(convention="dx", encoding="signed"),
               "repaired": dict(repair=True)}.get(case, {})
    n = [random_normals(*SIZE) for _ in range(3)]
    stored = [encode(v, **{k: v for k, v in options.items() if k != "repair"}) for v in n]
    if case == "two channels":
        stored[1] = stored[1][..., :2]
    if case == "rgba":
        stored[2] = np.concatenate([stored[2], np.ones(SIZE + (1,), np.float32)], -1)
    if case == "repaired":
        stored[0][20, 3] = np.nan
        stored[2][50:52, 9] = [0.5, 0.5, 0.45]  # z < 0
        stored[1][60, 4] = [1.0, 0.5, 0.50005]  # valid, but below the horizon's floor
    paths = [write_image(tmp_path / f"{i}.exr", pixels, bits="32")
             for i, pixels in enumerate(stored)]
    out = tmp_path / "out.exr"
    fold_files(paths[0], paths[1:], out, method=method, weights=[1.0, 0.6], bits="32",
               rows=32, **options)
    whole = [read_normals(path, **options) for path in paths]
    expected = blend_stack(whole[0], whole[1:], method, weights=[1.0, 0.6])
    coding = {k: v for k, v in options.items() if k != "repair"}
    np.testing.assert_array_equal(bits(read_image(out)), bits(encode(expected, **coding)))


@pytest.mark.parametrize("method", ["compound", "average", "overlay"])
def test_layers_weighted_0_over_a_block_leave_the_whole_map_fold(method, tmp_path,
                                                                random_normals):
    """A mask that is 0 over the first 40 rows, and a layer at weight 0: the blocks they
    leave as they are still hold the whole-map fold (average and overlay alter a base
    under a flat layer, so a block wrongly passed by would show)."""
    paths = [write_normals(tmp_path / f"{i}.exr", random_normals(*SIZE), bits="32")
             for i in range(3)]
    mask = np.ones(SIZE, np.float32)
    mask[:40] = 0.0
    mask_path = write_image(tmp_path / "mask.exr", mask, bits="32")
    out = tmp_path / "out.exr"
    fold_files(paths[0], paths[1:], out, method=method, weights=[0.8, 0.0],
               masks=[MaskFile(mask_path), None], bits="32", rows=16)
    whole = [read_normals(path) for path in paths]
    expected = blend_stack(whole[0], whole[1:], method, weights=[0.8, 0.0],
                           masks=[read_mask(mask_path), None])
    np.testing.assert_array_equal(bits(read_image(out)), bits(encode(expected)))


@pytest.mark.skipif(sys.platform != "linux", reason="glibc's allocator")
def test_glibc_takes_the_allocator_options_and_a_fold_still_holds(inputs, tmp_path):
    base, l1, _, _ = inputs
    assert reuse_freed_memory()
    out = tmp_path / "out.exr"
    fold_files(base, [l1], out, bits="32", rows=16)
    expected = blend_stack(read_normals(base), [read_normals(l1)])
    np.testing.assert_array_equal(bits(read_image(out)), bits(encode(expected)))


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
