"""How a baked frame's maps become files: the channels asked for, each file type's depth
and codec (lossless for data), and each channel's pixels and colour space."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from facerig.batch.outputs import (CHANNELS, check_encoding, frame_pixels, parse_channels,
                                   write_frame)
from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.io.mapfiles import read_normals


def test_channels_keep_the_order_given_each_once_and_unknown_ones_are_named():
    assert CHANNELS == ("normal", "albedo", "roughness", "cavity")
    assert parse_channels("albedo, normal,albedo") == ("albedo", "normal")
    assert parse_channels(["cavity"]) == ("cavity",)
    with pytest.raises(InputError, match=r"^--channels 'normal,gloss': gloss is not a channel; "
                                         r"channels: normal, albedo, roughness, cavity$"):
        parse_channels("normal,gloss")


def test_each_file_type_gets_its_depth_and_a_codec_lossless_for_data():
    exr = check_encoding(Path("f.0001.EXR"), ["normal"], bits=None, compression=None,
                         convention="gl")
    assert (exr.suffix, exr.bits, exr.compression) == (".exr", "half", "piz")
    png = check_encoding(Path("f.0001.png"), ["normal"], bits=None, compression=None,
                         convention="dx")
    assert (png.suffix, png.bits, png.compression, png.convention) == (".png", "16", None, "dx")
    # a lossy codec for albedo alone is the user's choice; for a data channel it is refused
    albedo = check_encoding(Path("f.exr"), ["albedo"], bits="32", compression="dwaa",
                            convention="gl")
    assert albedo.compression == "dwaa"
    with pytest.raises(InputError, match="--compression dwaa is lossy .* normal are data"):
        check_encoding(Path("f.exr"), ["normal", "albedo"], bits=None, compression="dwaa",
                       convention="gl")


def test_normals_are_encoded_in_their_convention_albedo_srgb_and_data_kept():
    normal = np.array([[[0.0, 0.6, 0.8]]], np.float32)
    gl = check_encoding(Path("f.png"), ["normal"], bits=None, compression=None, convention="gl")
    dx = check_encoding(Path("f.png"), ["normal"], bits=None, compression=None, convention="dx")
    pixels, space = frame_pixels("normal", normal, gl)
    np.testing.assert_allclose(pixels, [[[0.5, 0.8, 0.9]]], atol=1e-6)
    assert space == "Raw"
    np.testing.assert_allclose(frame_pixels("normal", normal, dx)[0], [[[0.5, 0.2, 0.9]]],
                               atol=1e-6)  # DirectX: green down
    pixels, space = frame_pixels("albedo", np.full((1, 1, 3), 0.5, np.float32), gl)
    np.testing.assert_allclose(pixels, 1.055 * 0.5 ** (1 / 2.4) - 0.055, atol=1e-6)
    assert space == "sRGB"
    cavity = np.full((1, 1), 0.25, np.float32)
    pixels, space = frame_pixels("cavity", cavity, gl)
    assert pixels is cavity and space == "Raw"


def test_a_frame_is_written_one_file_a_channel(tmp_path, random_normals):
    normal = random_normals(8, 8)
    albedo = np.full((8, 8, 3), 0.2, np.float32)
    encoding = check_encoding(tmp_path / "f.png", ["normal", "albedo"], bits=None,
                              compression=None, convention="dx")
    outputs = {"normal": tmp_path / "n.png", "albedo": tmp_path / "a.png"}
    write_frame(outputs, {"normal": normal, "albedo": albedo}, encoding)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png", "n.png"]
    np.testing.assert_allclose(read_normals(outputs["normal"], convention="dx"), normal,
                               atol=2e-4)
    np.testing.assert_allclose(read_image(outputs["albedo"]), frame_pixels("albedo", albedo,
                                                                           encoding)[0],
                               atol=1 / 65535)
