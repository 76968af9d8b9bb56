"""Maps as files: normal maps round-tripped at every depth and convention, signed float
maps, masks read from any channel (alpha kept apart from RGB), and the checks on them."""

from __future__ import annotations

import numpy as np
import pytest
from support.depths import CASES, IDS

from facerig.errors import InputError
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import check_same_size, read_mask, read_normals, write_normals


@pytest.mark.parametrize("suffix, bits, on_disk, error", CASES, ids=IDS)
@pytest.mark.parametrize("convention", ["gl", "dx"])
def test_normals_round_trip(suffix, bits, on_disk, error, convention, random_normals, tmp_path,
                            disk_format):
    n = random_normals(16, 16, min_z=0.2)
    path = write_normals(tmp_path / f"n{suffix}", n, convention=convention, bits=bits)
    assert disk_format(path) == on_disk
    back = read_normals(path, convention=convention)
    assert back.dtype == np.float32
    # an encoded error e is 2e decoded; renormalising moves each component by at most as much
    np.testing.assert_allclose(back, n, atol=4 * error + 1e-6)
    np.testing.assert_allclose(np.linalg.norm(back, axis=-1), 1, atol=1e-6)
    if convention == "dx":  # the file holds DirectX green: read as OpenGL, green is flipped
        other = read_normals(path)
        np.testing.assert_allclose(other[..., 1], -back[..., 1], atol=1e-6)


def test_signed_float_files(random_normals, tmp_path):
    n = random_normals(8, 8)
    path = write_normals(tmp_path / "signed.exr", n, encoding="signed", bits=32)
    assert read_image(path).min() < 0  # the file holds -1..1, not 0..1
    np.testing.assert_array_equal(read_normals(path, encoding="signed"), n / np.linalg.norm(
        n, axis=-1, keepdims=True).astype(np.float32))
    assert not np.allclose(read_normals(path, repair=True), n, atol=0.05)


@pytest.mark.parametrize("suffix, bits", [(".png", 8), (".png", 16), (".tif", 8), (".tif", 32),
                                          (".exr", None), (".tga", 8)])
def test_rgba_masks_keep_rgb_where_alpha_is_zero(suffix, bits, tmp_path):
    px = np.zeros((2, 3, 4), np.float32)
    px[..., :3] = [[[0.2, 0.4, 0.6], [0.8, 0.6, 0.4], [1.0, 0.0, 1.0]]]
    px[0, :, 3] = 0.0  # row 0 transparent: premultiplying would zero its RGB
    px[1, :, 3] = [1.0, 0.5, 0.2]
    path = write_image(tmp_path / f"mask{suffix}", px, bits=bits)
    back = read_image(path)
    assert back.shape == (2, 3, 4)
    np.testing.assert_allclose(back, px, atol=1 / 255)
    for index, channel in enumerate("RGBA"):
        np.testing.assert_allclose(read_mask(path, channel), px[..., index], atol=1 / 255)
        np.testing.assert_array_equal(read_mask(path, index), read_mask(path, channel.lower()))


def test_mask_reads_the_first_channel_and_refuses_missing_ones(tmp_path):
    path = write_image(tmp_path / "m.png", np.full((2, 2, 3), 0.25), bits=8)
    np.testing.assert_allclose(read_mask(path), 64 / 255, atol=1e-7)
    with pytest.raises(InputError, match=r"m.png: mask channel 'A' does not exist; it has R, G, B"):
        read_mask(path, "A")
    with pytest.raises(InputError, match=r"mask channel 'X' is not one of R, G, B, A"):
        read_mask(path, "X")


def test_mask_with_nan_is_refused(tmp_path):
    px = np.full((2, 2), 0.5, np.float32)
    px[1, 1] = np.nan
    path = write_image(tmp_path / "m.exr", px, bits=32)
    with pytest.raises(InputError, match="m.exr: mask holds NaN"):
        read_mask(path)


def test_check_same_size_names_both_files_width_first():
    check_same_size("m.png", (3, 5), "base.png", (3, 5, 3))
    with pytest.raises(InputError, match=r"^m.png is 4x3 but base.png is 5x3$"):
        check_same_size("m.png", (3, 4, 3), "base.png", (3, 5, 3))
