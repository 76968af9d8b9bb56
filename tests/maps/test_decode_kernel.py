"""decode_pass, decode's compiled pass, called directly: each texel decoded (2 p - 1 when
encoded, green flipped for DirectX) and normalised, bit for bit as the numpy sequence
written out here; texels with a non-finite squared length or z <= 0 counted invalid and
left unnormalised, a length that underflows to 0 left too but not invalid; four channels
read as three, in place on three."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.maps.decode_kernel import decode_pass

SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1e-30, -1.0, 1.0], np.float32)


def _numpy(src, encoded, dx):
    """The sequence the pass must match: its operations, in its order, on whole arrays."""
    v = np.array(src[..., :3], np.float32)
    with np.errstate(all="ignore"):
        if encoded:
            v = v * np.float32(2) - np.float32(1)
        if dx:
            v[..., 1] *= np.float32(-1)
        squared = (v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1]) + v[..., 2] * v[..., 2]
        fine = np.isfinite(squared) & (v[..., 2] > 0)
        unit = fine & (squared != 0)
        v[unit] /= np.sqrt(squared[unit])[..., None]
    return v, int((~fine).sum()), int((~unit).sum())


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), height=st.integers(1, 9), width=st.integers(1, 9),
       channels=st.sampled_from([3, 4]), encoded=st.booleans(), dx=st.booleans(),
       specials=st.floats(0, 0.5))
def test_the_pass_equals_the_numpy_sequence_bit_for_bit(seed, height, width, channels,
                                                         encoded, dx, specials):
    rng = np.random.default_rng(seed)
    low = 0.0 if encoded else -1.0
    src = rng.uniform(low, 1.0, (height, width, channels)).astype(np.float32)
    pick = rng.random(src.shape) < specials
    src[pick] = rng.choice(SPECIAL, int(pick.sum()))
    dst = np.full((height, width, 3), 7.0, np.float32)
    invalid, left = decode_pass(src, dst, encoded, dx)
    expected, want_invalid, want_left = _numpy(src, encoded, dx)
    np.testing.assert_array_equal(dst, expected)  # NaN where NaN, bits elsewhere
    assert (invalid, left) == (want_invalid, want_left)


def test_hand_decoded_texels():
    # encoded (0.5, 0.5, 1) is U; (1, 0.5, 0.5) decodes to (1, 0, 0): z = 0, invalid, kept;
    # (0.5, 1, 1) decodes to (0, 1, 1), flipped for DirectX to (0, -1, 1)/sqrt 2
    src = np.array([[[0.5, 0.5, 1.0], [1.0, 0.5, 0.5], [0.5, 1.0, 1.0]]], np.float32)
    dst = np.empty((1, 3, 3), np.float32)
    assert decode_pass(src, dst, True, True) == (1, 1)
    half = np.float32(1) / np.sqrt(np.float32(2))
    np.testing.assert_array_equal(dst[0], np.array([[0, 0, 1], [1, 0, 0], [0, -half, half]],
                                                   np.float32))


def test_a_length_that_underflows_is_left_but_not_invalid():
    # z > 0 but its square underflows: the squared length is 0, nothing to divide by
    src = np.array([[[0.0, 0.0, 1e-30], [3.0, 4.0, 12.0]]], np.float32)
    dst = np.empty((1, 2, 3), np.float32)
    assert decode_pass(src, dst, False, False) == (0, 1)
    np.testing.assert_array_equal(dst[0, 0], src[0, 0])
    np.testing.assert_allclose(dst[0, 1], np.array([3, 4, 12]) / 13, rtol=1e-7)


@pytest.mark.parametrize("encoded", [True, False])
def test_in_place_on_three_channels(encoded):
    rng = np.random.default_rng(1)
    src = rng.uniform(0.2, 1.0, (5, 70, 3)).astype(np.float32)
    src[..., 2] = rng.uniform(0.6, 1.0, (5, 70))  # z > 0 decoded either way
    expected, _, _ = _numpy(src, encoded, False)
    assert decode_pass(src, src, encoded, False) == (0, 0)
    np.testing.assert_array_equal(src, expected)
    np.testing.assert_allclose(np.linalg.norm(src, axis=-1), 1, atol=1e-6)
