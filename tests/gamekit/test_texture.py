"""Texture preparation: normal-aware resizing and Toksvig roughness, on arrays and in each
prepared mip; dithered quantisation; two-channel normals."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from facerig.gamekit import plan_prepare, run_prepare
from facerig.gamekit.texture import quantise, resize_normals, toksvig_roughness
from facerig.io.images import read_image
from facerig.maps.normals import decode

from support.gamekit import STEP, make_config


def test_normal_aware_resize_averages_then_renormalises_and_toksvig_widens():
    t = np.radians(30)
    n = np.zeros((4, 4, 3), np.float32)
    n[...] = [np.sin(t), 0, np.cos(t)]
    n[:, 1::2] = [-np.sin(t), 0, np.cos(t)]  # neighbours tilt opposite ways
    small, length = resize_normals(n, 2)
    assert np.allclose(small, [0, 0, 1], atol=1e-6)
    assert np.allclose(length, np.cos(t), atol=1e-6)
    rough = toksvig_roughness(0.4, length)
    expected = (0.4**4 + (1 - np.cos(t)) / np.cos(t)) ** 0.25
    assert np.allclose(rough, expected, atol=1e-6)
    assert np.allclose(toksvig_roughness(0.4, np.ones(3)), 0.4, atol=1e-7)


def test_dithered_quantisation_keeps_the_mean_and_stays_within_a_step():
    value = np.full((64, 64), 100.25 / 255, np.float32)
    rounded = quantise(value, 8)
    dithered = quantise(value, 8, dither=True)
    assert np.all(rounded == np.float32(100 / 255))
    assert np.abs(dithered - value).max() <= STEP
    assert abs(dithered.mean() - value.mean()) < STEP / 32


def test_two_channel_normals_leave_blue_at_zero_and_rebuild(tmp_path):
    config = make_config(tmp_path, "normal_channels: 2\nbits: 16\n")
    run_prepare(plan_prepare(config))
    pixels = read_image(tmp_path / "out" / "tiny_base_normal.png")
    assert np.all(pixels[..., 2] == 0)
    full = decode(read_image(tmp_path / "base_normal.png"))
    assert np.abs(decode(pixels[..., :2]) - full).max() < 1e-3


def test_mips_and_toksvig_roughness_are_written_for_each_level(tmp_path):
    config = make_config(tmp_path, "size: 32\nmips: true\ntoksvig: true\nroughness: 0.3\n")
    plan = plan_prepare(config)
    run_prepare(plan)
    out = tmp_path / "out"
    sizes = [read_image(out / f"tiny_base_roughness{suffix}.png").shape[0]
             for suffix in ["", *(f"_mip{k}" for k in range(1, 6))]]
    assert sizes == [32, 16, 8, 4, 2, 1]
    levels = [read_image(out / f"tiny_base_roughness{s}.png")[..., 0] for s in ("", "_mip3")]
    assert np.all(levels[0] >= 0.3 - STEP)
    # the 4x4 level averages 16x16 texel blocks of a bumpy map: wider than the top level
    assert levels[1].mean() > levels[0].mean() + 2 * STEP
    mip = decode(read_image(out / "tiny_base_normal_mip1.png"))
    full = decode(read_image(tmp_path / "base_normal.png"))
    assert np.abs(mip - resize_normals(full, 16)[0]).max() < 2 * STEP


@given(hnp.arrays(np.float32, (9, 11, 2), elements=st.floats(0, 1, width=32)))
def test_dithered_codes_are_within_a_step(values):
    for bits in (8, 16):
        step = 1 / ((1 << bits) - 1)
        assert np.abs(quantise(values, bits, dither=True) - values).max() <= step * (1 + 1e-5)
