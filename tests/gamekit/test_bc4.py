"""BC4/BC5 encoding (facerig.gamekit.bc4): the palette as decoders read it, the kernel
against the numpy steps, every block against the best of all 65,536 endpoint pairs, and
the DDS files read back."""

from __future__ import annotations

import numpy as np
import pytest
import texture2ddecoder
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from facerig.errors import InputError
from facerig.gamekit import bc4, dds
from facerig.maps.normals import encode, from_heights

RNG = np.random.default_rng(19)


def _blocks(count: int) -> np.ndarray:
    """Blocks of several kinds: uniform noise, narrow ramps, two clusters, texels at or near
    0 and 255 around a middle, flat, and normal-map-like gradients with an outlier."""
    n = count // 6
    uniform = RNG.integers(0, 256, (n, 16))
    narrow = RNG.integers(0, 40, (n, 16)) + RNG.integers(0, 216, (n, 1))
    clusters = np.where(RNG.random((n, 16)) < 0.5, RNG.integers(0, 256, (n, 1)),
                        RNG.integers(0, 256, (n, 1))) + RNG.integers(-3, 4, (n, 16))
    extremes = np.where(RNG.random((n, 16)) < 0.3, RNG.choice([0, 1, 3, 252, 254, 255], (n, 16)),
                        RNG.integers(60, 200, (n, 1)) + RNG.integers(-20, 21, (n, 16)))
    flat = np.repeat(RNG.integers(0, 256, (n, 1)), 16, axis=1)
    ramp = (np.linspace(0, 1, 16)[None] * RNG.integers(10, 80, (n, 1))
            + RNG.integers(60, 120, (n, 1)))
    ramp[:, RNG.integers(0, 16)] += RNG.integers(-40, 40, n)
    return np.clip(np.concatenate([uniform, narrow, clusters, extremes, flat, ramp]),
                   0, 255).astype(np.uint8)


def _errors(texels: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    e0, e1, _ = bc4.unpack(blocks)
    return bc4.texel_errors(texels, e0, e1)[1]


def test_the_exact_palette_is_what_texture2ddecoder_truncates_for_every_endpoint_pair():
    e0, e1 = (e.ravel() for e in np.meshgrid(np.arange(256), np.arange(256), indexing="ij"))
    index = np.tile(np.arange(8), 2)
    blocks = bc4._pack(e0, e1, np.broadcast_to(index, (len(e0), 16)))
    decoded = np.frombuffer(texture2ddecoder.decode_bc4(blocks.astype("<u8").tobytes(),
                                                        1024, 1024), np.uint8)
    texels = decoded.reshape(1024, 1024, 4)[..., 2]  # BGRA: red
    got = texels.reshape(256, 4, 256, 4).transpose(0, 2, 1, 3).reshape(-1, 16)[:, :8]
    assert np.array_equal(got, np.floor(bc4.palette(e0, e1)))


def test_the_kernel_and_the_numpy_steps_give_the_same_blocks():
    texels = _blocks(120)
    compiled = bc4.encode_blocks(texels)
    assert compiled.dtype == np.uint64 and compiled.shape == (len(texels),)
    assert np.array_equal(compiled, bc4.encode_blocks(texels, compiled=False))


def test_the_indices_are_the_nearest_levels_of_the_endpoints():
    texels = _blocks(600)
    e0, e1, index = bc4.unpack(bc4.encode_blocks(texels))
    levels = bc4.palette(e0, e1)
    stored = np.take_along_axis(levels, index, axis=1)
    nearest = np.abs(levels[:, None, :] - texels[:, :, None]).min(axis=2)
    assert np.allclose(np.abs(stored - texels), nearest)


def test_every_sampled_block_is_within_a_level_of_the_best_pair():
    texels = _blocks(120)
    worst = _errors(texels, bc4.encode_blocks(texels)).max(axis=1)
    best = np.array([bc4.exhaustive(block) for block in texels])
    assert np.all(worst - best <= bc4.UNITS), (worst - best).max() / bc4.UNITS


@settings(max_examples=40, deadline=None)
@given(hnp.arrays(np.uint8, 16, elements=st.integers(0, 255)))
def test_any_block_is_within_a_level_of_the_best_pair(block):
    worst = _errors(block[None], bc4.encode_blocks(block[None])).max()
    assert worst - bc4.exhaustive(block) <= bc4.UNITS


@pytest.mark.parametrize("block, best", [
    ([7] * 16, 0),
    ([0, 255] * 8, 0),
    ([10, 20, 30, 40, 50, 60, 70, 80] * 2, 0),  # eight levels 10 apart: exact
    # an unused lower endpoint fits best: the best pair is (162, 70), 3.57 levels
    ([84, 107, 112, 119, 119, 121, 121, 122, 124, 125, 125, 126, 138, 139, 139, 164], 125),
    # three texels off a flat block: the least-squares fits miss (3 levels), the best is 1.6
    ([0, 72, 45] + [134] * 13, 56),
    # texels near 0 and 255 and spread between: the six-level mode, 10.6 levels
    ([2, 69, 79, 80, 97, 110, 110, 122, 125, 125, 130, 177, 198, 220, 249, 251], 371),
])
def test_hard_blocks_reach_the_best_pair_within_a_level(block, best):
    block = np.array(block, dtype=np.uint8)
    assert bc4.exhaustive(block) == best
    assert _errors(block[None], bc4.encode_blocks(block[None])).max() <= best + bc4.UNITS


def _normal_map(size: int) -> np.ndarray:
    """A wrinkled normal map (bumps and a crease), encoded 0..1 and rounded to 8 bits."""
    v, u = np.mgrid[0:size, 0:size] / size
    heights = (0.02 * np.sin(40 * u) * np.cos(23 * v) + 0.05 * np.exp(-((v - 0.5) / 0.02) ** 2)
               + 0.004 * RNG.standard_normal((size, size)))
    return np.rint(encode(from_heights(heights.astype(np.float32))) * 255) / 255


def test_bc5_beats_etcpak_on_a_normal_map_as_two_decoders_read_it(tmp_path):
    import OpenImageIO as oiio

    pixels = _normal_map(64)
    codes = np.rint(pixels[..., :2] * 255)
    errors = {}
    for name, data in (("etcpak", dds.require_etcpak().compress_bc5(
            dds._rgba8(pixels).tobytes(), 64, 64)), ("facerig", dds.compress(pixels, "bc5"))):
        decoded = np.frombuffer(texture2ddecoder.decode_bc5(data, 64, 64), np.uint8)
        errors[name] = np.abs(decoded.reshape(64, 64, 4)[..., [2, 1]] - codes)
    # the nearest of a block's levels is at most half a step away (spread / 14), plus the
    # decoder's rounding; etcpak's indices miss it
    blocks = codes.reshape(16, 4, 16, 4, 2)
    spread = (blocks.max(axis=(1, 3)) - blocks.min(axis=(1, 3)))[:, None, :, None]
    assert np.all(errors["facerig"].reshape(blocks.shape) < spread / 14 + 1)
    assert not np.all(errors["etcpak"].reshape(blocks.shape) < spread / 14 + 1)
    assert errors["facerig"].max() < errors["etcpak"].max()
    path = dds.write_dds(tmp_path / "n.dds", [pixels], "bc5")
    image = oiio.ImageInput.open(str(path))
    assert image is not None, oiio.geterror()
    assert image.spec().get_string_attribute("compression") == "BC5"
    read = image.read_image(format="float")
    image.close()
    assert np.abs(read[..., :2] * 255 - codes).max() <= errors["facerig"].max() + 1


def test_bc4_dds_holds_one_channel_that_openimageio_reads_within_a_level(tmp_path):
    import OpenImageIO as oiio

    mask = np.clip(_normal_map(32)[..., :1] * 1.3 - 0.15, 0, 1)
    path = dds.write_dds(tmp_path / "m.dds", [mask, mask[::2, ::2]], "bc4")
    raw = path.read_bytes()
    assert raw[84:88] == b"ATI1" and len(raw) == 128 + 8 * (64 + 16)
    e0, e1, index = bc4.unpack(np.frombuffer(raw[128:128 + 8 * 64], "<u8"))
    exact = np.take_along_axis(bc4.palette(e0, e1), index, axis=1)
    image = oiio.ImageInput.open(str(path))
    assert image is not None, oiio.geterror()
    assert (image.spec().get_string_attribute("compression"), image.spec().nchannels) == ("BC4", 1)
    read = image.read_image(format="float")[..., 0] * 255
    image.close()
    assert np.abs(bc4.blocks_of(np.rint(read).astype(np.uint8)) - exact).max() < 1
    source = bc4.blocks_of(np.rint(mask[..., 0] * 255).astype(np.uint8))
    assert np.allclose(np.abs(exact - source), bc4.texel_errors(source, e0, e1)[1] / bc4.UNITS)


@pytest.mark.parametrize("call, message", [
    (lambda: bc4.encode_blocks(np.zeros((3, 16), np.int32)), "texels must be"),
    (lambda: bc4.encode_blocks(np.zeros((3, 15), np.uint8)), "texels must be"),
    (lambda: bc4.encode(np.zeros((4, 4, 3), np.uint8)), "codes must be"),
    (lambda: bc4.blocks_of(np.zeros((6, 4), np.uint8)), "not whole 4x4 blocks"),
])
def test_bad_input_is_refused_naming_it(call, message):
    with pytest.raises(InputError, match=message):
        call()
