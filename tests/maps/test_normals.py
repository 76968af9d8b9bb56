"""The normal codec: encoding, conventions, Z rebuilt, bad texels refused or repaired, weights."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.errors import InputError
from facerig.maps.normals import (
    FLAT, decode, encode, from_heights, from_slopes, invalid_texels, normalize, reconstruct_z, slopes,
    to_convention, weighted,
)

SHAPES = st.tuples(st.integers(1, 6), st.integers(1, 6))
FEW = settings(max_examples=40, deadline=None)


def _normals(data, normal_arrays, min_z=0.05):
    return data.draw(normal_arrays(data.draw(SHAPES), min_z))


def test_decode_by_hand():
    # encoded (0.75, 0.25, 0.9) -> signed (0.5, -0.5, 0.8), length sqrt(1.14)
    px = np.array([[[0.75, 0.25, 0.9]]], np.float32)
    r = math.sqrt(1.14)
    np.testing.assert_allclose(decode(px)[0, 0], (0.5 / r, -0.5 / r, 0.8 / r), atol=1e-6)
    np.testing.assert_allclose(decode(px, convention="dx")[0, 0], (0.5 / r, 0.5 / r, 0.8 / r),
                               atol=1e-6)
    signed = np.array([[[0.5, -0.5, 0.8]]], np.float32)
    np.testing.assert_allclose(decode(signed, encoding="signed"), decode(px), atol=1e-6)


@pytest.mark.parametrize("dtype", [np.float16, np.float32, np.float64])
def test_decoded_arrays_are_float32_unit_length(dtype, rng):
    px = rng.uniform([0, 0, 0.55], [1, 1, 1], size=(5, 7, 3)).astype(dtype)  # not unit length
    out = decode(px)
    assert out.dtype == np.float32 and out.shape == (5, 7, 3)
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-6)
    v = px.astype(np.float64) * 2 - 1
    np.testing.assert_allclose(out, v / np.linalg.norm(v, axis=-1, keepdims=True), atol=1e-6)


@pytest.mark.parametrize("extra", [0, 1])  # RGB, and RGBA whose alpha is ignored
def test_fourth_channel_is_ignored(extra, rng):
    px = rng.uniform([0, 0, 0.6, 0], [1, 1, 1, 1], size=(3, 3, 4)).astype(np.float32)
    np.testing.assert_array_equal(decode(px[..., :3 + extra]), decode(px[..., :3]))


@FEW
@given(data=st.data(), encoding=st.sampled_from(["encoded", "signed"]),
       convention=st.sampled_from(["gl", "dx"]))
def test_encode_then_decode_is_the_identity(data, encoding, convention, normal_arrays):
    n = _normals(data, normal_arrays)
    stored = encode(n, convention=convention, encoding=encoding)
    assert stored.dtype == np.float32
    expected = n * [1, -1 if convention == "dx" else 1, 1]
    if encoding == "encoded":
        expected = expected * 0.5 + 0.5
        assert stored.min() >= 0 and stored.max() <= 1
    np.testing.assert_allclose(stored, expected, atol=1e-7)
    out = decode(stored, convention=convention, encoding=encoding)
    np.testing.assert_allclose(out, n, atol=1e-6)


@FEW
@given(data=st.data())
def test_dx_to_gl_to_dx_is_the_identity(data, normal_arrays):
    n = _normals(data, normal_arrays)
    gl = to_convention(n, "dx")
    np.testing.assert_array_equal(gl[..., 1], -n[..., 1])
    np.testing.assert_array_equal(gl[..., [0, 2]], n[..., [0, 2]])
    np.testing.assert_array_equal(to_convention(gl, "dx"), n)
    np.testing.assert_array_equal(to_convention(n, "gl"), n)


def test_dx_does_not_modify_its_input():
    n = np.array([[[0.0, 0.6, 0.8]]], np.float32)
    to_convention(n, "dx")
    assert n[0, 0, 1] == np.float32(0.6)


@FEW
@given(data=st.data(), encoding=st.sampled_from(["encoded", "signed"]))
def test_two_channel_maps_rebuild_z(data, encoding, normal_arrays):
    n = _normals(data, normal_arrays, min_z=0.2)
    two = encode(n, encoding=encoding)[..., :2]
    out = decode(two, encoding=encoding)
    assert out.shape == n.shape and out.dtype == np.float32
    # z = sqrt(1 - x^2 - y^2) loses precision as z shrinks: 1e-6 in x, y is ~5e-6 in z at 0.2
    np.testing.assert_allclose(out, n, atol=1e-5)


def test_reconstruct_z_by_hand():
    out = reconstruct_z(np.array([[0.6, 0.0], [0.0, 0.0], [0.8, 0.8]], np.float32))
    np.testing.assert_allclose(out, [[0.6, 0, 0.8], [0, 0, 1], [0.8, 0.8, 0]], atol=1e-6)


GOOD = [0.7, 0.4, 0.9]


def _with_bad(shape=(4, 5)):
    px = np.full((*shape, 3), GOOD, np.float32)
    px[1, 3] = np.nan
    px[2, 0, 1] = np.nan
    px[3, 1] = [0.6, 0.5, 0.5]  # z = 0
    px[3, 4] = [0.5, 0.5, 0.2]  # z < 0
    return px


def test_bad_texels_are_refused_with_count_and_first_location():
    with pytest.raises(InputError) as info:
        decode(_with_bad(), source="wrinkle.exr")
    message = str(info.value)
    assert message.startswith("wrinkle.exr: 4 texel(s) with z <= 0 or NaN")
    assert "first at row 1, column 3" in message
    assert "--repair" in message


@pytest.mark.parametrize("value, where", [(np.inf, (0, 2)), (-np.inf, (2, 1)), (np.nan, (1, 0))])
def test_a_single_non_finite_texel_is_located(value, where):
    px = np.full((3, 3, 3), [0.5, 0.5, 1.0], np.float32)
    px[where + (0,)] = value
    with pytest.raises(InputError, match=f"1 texel\\(s\\) .* row {where[0]}, column {where[1]}"):
        decode(px)


def test_two_channel_map_outside_the_unit_disc_is_refused():
    px = np.array([[[0.5, 0.5], [1.0, 1.0]]], np.float32)  # (1, 1) has no z > 0
    with pytest.raises(InputError, match="1 texel.*row 0, column 1"):
        decode(px)


def test_repair_gives_unit_normals_facing_out():
    px = _with_bad()
    out = decode(px, repair=True)
    assert out.dtype == np.float32
    assert np.all(np.isfinite(out)) and np.all(out[..., 2] > 0)
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-6)
    np.testing.assert_array_equal(out[1, 3], FLAT)  # NaN becomes flat
    np.testing.assert_array_equal(out[2, 0], FLAT)
    good = ~invalid_texels(px * 2 - 1)
    assert good.sum() == px[..., 0].size - 4
    np.testing.assert_array_equal(out[good], np.broadcast_to(decode(px[:1, :1])[0, 0], (16, 3)))
    # z = 0 facing +x: z is raised to a floor, so the texel stays a steep +x normal
    assert out[3, 1, 0] > 0.99


def _decoded_or_refused(pixels: np.ndarray, **options) -> bytes | str:
    try:
        return decode(pixels, **options).tobytes()
    except InputError as exc:
        return str(exc)


@pytest.mark.parametrize("options", [{}, {"repair": True}, {"convention": "dx"},
                                     {"encoding": "signed", "repair": True}])
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), bad=st.integers(0, 4))
def test_compiled_pass_equals_the_numpy_sequence_bit_for_bit(options, seed, bad):
    """Contiguous X, Y, Z pixels decode in one compiled pass or, asked to, by the numpy
    sequence in place; strided ones by the numpy sequence on a copy: the same texels give
    the same bytes, or the same refusal."""
    rng = np.random.default_rng(seed)
    px = rng.uniform(-0.2, 1.2, (9, 7, 3)).astype(np.float32)
    values = [np.nan, np.inf, -np.inf, 0.0, 0.5, 1e30, 5e-46]
    px.reshape(-1)[rng.integers(0, px.size, bad)] = rng.choice(values, bad)
    px[0, 0] = [0.5, 0.5, 0.5000001] if options.get("encoding") is None else [0, 0, 1e-30]
    strided = np.repeat(px, 2, axis=1)[:, ::2]
    assert px.flags.c_contiguous and not strided.flags.c_contiguous
    compiled = _decoded_or_refused(px, compiled=True, **options)
    assert compiled == _decoded_or_refused(strided, **options)
    assert compiled == _decoded_or_refused(px.copy(), compiled=False, copy=False, **options)


@pytest.mark.parametrize("shape", [(4,), (4, 4), (4, 4, 1), (2, 2, 2, 3)])
def test_wrong_shapes_are_refused_naming_the_source(shape):
    with pytest.raises(InputError, match="mask.png: expected 2 or 3 channels"):
        decode(np.zeros(shape, np.float32) + 0.5, source="mask.png")


@pytest.mark.parametrize("option, value", [("encoding", "srgb"), ("convention", "opengl")])
def test_unknown_encoding_or_convention_is_refused(option, value):
    with pytest.raises(InputError, match=f"{option} '{value}' is not one of"):
        decode(np.full((1, 1, 3), 0.5, np.float32), **{option: value})


def test_normalize_keeps_zero_vectors_flat():
    out = normalize(np.array([[0.0, 0.0, 0.0], [0.0, 3.0, 4.0]]))
    assert out.dtype == np.float32
    np.testing.assert_allclose(out, [[0, 0, 1], [0, 0.6, 0.8]], atol=1e-7)


def test_slopes_by_hand():
    n = np.array(normalize(np.array([0.3, -0.2, 0.9])))
    h_u, h_v = slopes(n)
    assert h_u == pytest.approx(-1 / 3, abs=1e-6) and h_v == pytest.approx(2 / 9, abs=1e-6)
    np.testing.assert_allclose(from_slopes(h_u, h_v), n, atol=1e-6)


@FEW
@given(data=st.data(), weight=st.floats(-3, 3, width=32))
def test_weighted_scales_the_slopes(data, weight, normal_arrays):
    n = _normals(data, normal_arrays, min_z=0.2)
    out = weighted(n, weight)
    assert out.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-6)
    for got, want in zip(slopes(out), slopes(n)):
        np.testing.assert_allclose(got, np.float32(weight) * want, rtol=1e-5, atol=1e-5)


@FEW
@given(data=st.data())
def test_weighted_by_a_map_scales_each_texel(data, normal_arrays):
    n = _normals(data, normal_arrays, min_z=0.2)
    w = data.draw(st.lists(st.floats(0, 2, width=32), min_size=n[..., 0].size,
                           max_size=n[..., 0].size))
    w = np.array(w, np.float32).reshape(n.shape[:2])
    out = weighted(n, w)
    for got, want in zip(slopes(out), slopes(n)):
        np.testing.assert_allclose(got, w * want, rtol=1e-5, atol=1e-5)


def test_weight_edge_values():
    n = np.array([[[0.6, 0.0, 0.8]]], np.float32)
    np.testing.assert_array_equal(weighted(n, 0.0), FLAT.reshape(1, 1, 3))
    np.testing.assert_array_equal(weighted(n, 1.0), n)
    np.testing.assert_allclose(weighted(n, -1.0), [[[-0.6, 0.0, 0.8]]], atol=1e-7)  # inverted
    np.testing.assert_allclose(weighted(n, 2.0), normalize([[[1.2, 0.0, 0.8]]]), atol=1e-7)


def test_from_heights_follow_the_slope_convention() -> None:
    """h = 0.1 u - 0.2 v has slopes (0.1, -0.2): normal ∝ (-0.1, 0.2, 1); v grows up the rows."""
    u, v = np.meshgrid((np.arange(16) + 0.5) / 16, 1.0 - (np.arange(16) + 0.5) / 16)
    n = from_heights(0.1 * u - 0.2 * v)
    expected = np.array([-0.1, 0.2, 1.0]) / np.linalg.norm([-0.1, 0.2, 1.0])
    assert np.abs(n - expected).max() < 1e-6
    flat = from_heights(0.1 * u, region=np.zeros_like(u))
    assert np.all(flat == np.array([0.0, 0.0, 1.0], dtype=np.float32))
