"""Block-compressed DDS from ``facerig prepare``: BC5 normals within the block budget,
BC1 colour and BC7 (or BC3) masks read back through OpenImageIO with every mip, the BC7
DX10 header, BC7 keeping four packed channels apart where BC3 bleeds, and the block format
each kind's ``dds`` setting picks. BC4 and BC5 blocks themselves: test_bc4.py."""

from __future__ import annotations

import struct

import numpy as np
import pytest
import texture2ddecoder

from facerig.gamekit import dds, plan_prepare, run_prepare
from facerig.io.images import read_image
from facerig.maps.normals import decode, reconstruct_z

from support.gamekit import SIZE, STEP, blob, make_config


def test_bc5_dds_decodes_within_the_block_budget(tmp_path):
    config = make_config(tmp_path, "dds: [normal, mask]\nmips: true\n")
    run_prepare(plan_prepare(config))
    raw = (tmp_path / "out" / "tiny_base_normal.dds").read_bytes()
    assert raw[:4] == b"DDS " and raw[84:88] == b"ATI2"
    assert int.from_bytes(raw[28:32], "little") == 7  # 64, 32, ..., 1
    decoded = np.frombuffer(texture2ddecoder.decode_bc5(raw[128:128 + SIZE * SIZE], SIZE, SIZE),
                            np.uint8).reshape(SIZE, SIZE, 4)
    png = np.rint(read_image(tmp_path / "out" / "tiny_base_normal.png") * 255)
    for decoded_channel, channel in ((2, 0), (1, 1)):  # BGRA out: R and G
        source = png[..., channel].reshape(16, 4, 16, 4)
        spread = source.max(axis=(1, 3)) - source.min(axis=(1, 3))
        error = np.abs(decoded[..., decoded_channel] - png[..., channel]).reshape(16, 4, 16, 4)
        # a block holds 8 levels between two 8-bit endpoints: with the block's min and max
        # as endpoints the nearest is half a step (spread / 14) away, which the encoder
        # never does worse than, plus the decoder's rounding (under a level)
        assert np.all(error.max(axis=(1, 3)) < spread / 14 + 1.0)
    xy = decoded[..., [2, 1]] / 255 * 2 - 1
    assert np.degrees(np.arccos(np.clip(np.einsum(
        "...i,...i", reconstruct_z(xy), decode(png / 255)), -1, 1))).max() < 3.0


def test_every_dds_reads_back_through_openimageio_with_its_mips(tmp_path):
    import OpenImageIO as oiio

    run_prepare(plan_prepare(make_config(tmp_path, "dds: [normal, colour, mask]\nmips: true\n")))
    out = tmp_path / "out"
    for name, compression, channels in (("tiny_base_normal", "BC5", 2),
                                        ("tiny_base_albedo", "DXT1", 4),
                                        ("tiny_masks1", "BC7", 4)):
        image = oiio.ImageInput.open(str(out / f"{name}.dds"))
        assert image is not None, oiio.geterror()
        spec = image.spec()
        assert (spec.get_string_attribute("compression"), spec.nchannels) == (compression,
                                                                             channels)
        pixels = image.read_image(format="float")
        levels = 1
        while image.seek_subimage(0, levels):
            levels += 1
        image.close()
        assert levels == 7
        png = read_image(out / f"{name}.png")
        assert np.abs(pixels[..., :2] - png[..., :2]).mean() < 4 * STEP


def test_bc7_mask_dds_has_the_dx10_header_and_every_mip_through_openimageio(tmp_path):
    import OpenImageIO as oiio

    run_prepare(plan_prepare(make_config(tmp_path, "dds: [mask]\nmips: true\n")))
    path = tmp_path / "out" / "tiny_masks1.dds"
    raw = path.read_bytes()
    assert raw[84:88] == b"DX10"
    # DDS_HEADER_DXT10: BC7_UNORM, TEXTURE2D, no misc flags, one texture, alpha mode unknown
    assert struct.unpack("<5I", raw[128:148]) == (98, 3, 0, 1, 0)
    sizes = [SIZE >> level for level in range(7)]  # 64, 32, ..., 1
    assert len(raw) == 148 + sum(16 * ((size + 3) // 4) ** 2 for size in sizes)
    image = oiio.ImageInput.open(str(path))
    assert image is not None, oiio.geterror()
    assert image.spec().get_string_attribute("compression") == "BC7"
    png = read_image(tmp_path / "out" / "tiny_masks1.png")
    for level, size in enumerate(sizes):
        assert image.seek_subimage(0, level)
        spec = image.spec()
        assert (spec.width, spec.height, spec.nchannels) == (size, size, 4)
        if level == 0:
            pixels = image.read_image(format="float")
            assert np.abs(pixels - png).max() <= 6 * STEP  # measured 4 levels
    assert not image.seek_subimage(0, 7)
    image.close()


def test_bc7_keeps_four_packed_channels_apart_where_bc3_bleeds(tmp_path):
    import OpenImageIO as oiio

    # four overlapping blobs, one per channel: every block holds unrelated R, G, B and A
    mask = np.stack([blob(0.3, 0.3, 0.35), blob(0.7, 0.3, 0.35), blob(0.3, 0.7, 0.35),
                     blob(0.6, 0.6, 0.4)], axis=-1)
    codes = np.rint(mask * 255)
    errors = {}
    for block_format in ("bc3", "bc7"):
        path = dds.write_dds(tmp_path / f"{block_format}.dds", [codes / 255], block_format)
        image = oiio.ImageInput.open(str(path))
        assert image is not None, oiio.geterror()
        errors[block_format] = np.abs(image.read_image(format="float") * 255 - codes)
        image.close()
    bc3_max, bc7_max = (errors[f].max(axis=(0, 1)) for f in ("bc3", "bc7"))
    bc3_mean, bc7_mean = (errors[f].mean(axis=(0, 1)) for f in ("bc3", "bc7"))
    # measured (levels of 255), max R G B A: BC3 35 35 38 6, BC7 19 25 20 17; mean: BC3
    # 2.9 2.2 2.4 0.8, BC7 0.9 0.9 0.9 1.1. BC3 draws R, G and B from one line per block;
    # BC7 splits a block into up to three subsets with lines of their own, so the colour
    # channels bleed far less, while its alpha is no longer a block of its own
    assert np.all(bc3_max[:3] >= 32) and np.all(bc7_max[:3] <= 28)
    assert np.all(bc3_mean[:3] >= 2.0) and np.all(bc7_mean[:3] <= 1.2)
    assert bc7_max.max() < bc3_max.max() and bc7_mean.mean() < bc3_mean.mean() / 1.5


@pytest.mark.parametrize("dds_setting, fourcc", [("[mask]", b"DX10"), ("{mask: bc7}", b"DX10"),
                                                 ("{mask: bc3}", b"DXT5")])
def test_the_config_picks_each_kind_s_block_format(tmp_path, dds_setting, fourcc):
    run_prepare(plan_prepare(make_config(tmp_path, f"dds: {dds_setting}\nmips: true\n")))
    import OpenImageIO as oiio

    raw = (tmp_path / "out" / "tiny_masks1.dds").read_bytes()
    assert raw[84:88] == fourcc
    image = oiio.ImageInput.open(str(tmp_path / "out" / "tiny_masks1.dds"))
    pixels = image.read_image(format="float")
    image.close()
    png = read_image(tmp_path / "out" / "tiny_masks1.png")
    assert pixels.shape[:2] == png.shape[:2]
    assert np.abs(pixels[..., :3] - png[..., :3]).mean() < 4 / 255  # the same mask, encoded
