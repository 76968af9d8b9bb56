"""Blend methods against vectors worked by hand, and the invariants docs/conventions.md
promises ("Normal maps", "Blend methods")."""

from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.maps import blend as fb
from facerig.errors import InputError
from facerig.maps.normals import FLAT, slopes

ALL = fb.method_names()
# Methods where a flat layer (or a flat base) changes nothing, by the arithmetic below.
FLAT_LAYER_EXACT = ["udn", "compound", "whiteout", "derivative", "rnm", "surface"]
FLAT_BASE_EXACT = ["compound", "whiteout", "derivative", "rnm", "surface"]
# Methods whose formula keeps z positive for any pair of valid normals (z > 0); the others'
# formulas only while both tilts stay under 45 degrees, and blend() raises them to the
# horizon beyond (see test_steep_pairs_stay_above_the_horizon).
Z_ALWAYS_POSITIVE = ["average", "overlay", "udn", "whiteout", "derivative"]
COS45 = math.sqrt(0.5)


def unit(x: float, y: float, z: float) -> tuple[float, float, float]:
    length = math.sqrt(x * x + y * y + z * z)
    return x / length, y / length, z / length


def texel(v: tuple[float, float, float]) -> np.ndarray:
    return np.array(v, dtype=np.float32).reshape(1, 1, 3)


# The tilted pair: b = (0.3, -0.2, 0.9) / sqrt(0.94), a = (-0.1, 0.4, 0.8) / 0.9.
B = unit(0.3, -0.2, 0.9)
A = unit(-0.1, 0.4, 0.8)
bx, by, bz = B
ax, ay, az = A


def _overlay_channel(cb: float, ca: float) -> float:
    return 2 * cb * ca if cb < 0.5 else 1 - 2 * (1 - cb) * (1 - ca)


def _by_hand() -> dict[str, tuple[float, float, float]]:
    """Each method's result for (B, A), written out component by component."""
    enc_b = [c * 0.5 + 0.5 for c in B]
    enc_a = [c * 0.5 + 0.5 for c in A]
    mixed = [_overlay_channel(cb, ca) * 2 - 1 for cb, ca in zip(enc_b, enc_a)]
    b8 = [round(c * 127.5 + 127.5) for c in B]  # round() is half-to-even, as np.rint
    a8 = [round(c * 127.5 + 127.5) for c in A]
    ps = [min(255, max(0, p + q - f)) / 127.5 - 1 for p, q, f in zip(b8, a8, (128, 128, 255))]
    # rnm: t = b + (0,0,1), u = (-a.x, -a.y, a.z), t * (t.u) / t.z - u
    tx, ty, tz = bx, by, bz + 1
    ux, uy, uz = -ax, -ay, az
    d = (tx * ux + ty * uy + tz * uz) / tz
    # surface: slopes h = -x/z, P_u = (1, 0, h_u) + a_u b, P_v = (0, 1, h_v) + a_v b
    hu, hv, au, av = -bx / bz, -by / bz, -ax / az, -ay / az
    pu = (1 + au * bx, au * by, hu + au * bz)
    pv = (av * bx, 1 + av * by, hv + av * bz)
    return {
        "average": unit(bx + ax, by + ay, bz + az),
        "overlay": unit(*mixed),
        "photoshop": unit(*ps),
        "udn": unit(bx + ax, by + ay, bz),
        "compound": unit(bx + ax, by + ay, bz + az - 1),
        "whiteout": unit(bx + ax, by + ay, bz * az),
        "derivative": unit(bx / bz + ax / az, by / bz + ay / az, 1),
        "rnm": unit(tx * d - ux, ty * d - uy, tz * d - uz),
        "surface": unit(
            pu[1] * pv[2] - pu[2] * pv[1],
            pu[2] * pv[0] - pu[0] * pv[2],
            pu[0] * pv[1] - pu[1] * pv[0],
        ),
    }


HAND = _by_hand()


def test_pair_worked_by_hand_has_the_expected_numbers():
    # Pinned figures, so that a change in the arithmetic above shows too.
    assert B == pytest.approx((0.3094, -0.2063, 0.9283), abs=1e-4)
    assert A == pytest.approx((-0.1111, 0.4444, 0.8889), abs=1e-4)
    assert HAND["compound"] == pytest.approx(unit(0.1983, 0.2381, 0.8172), abs=2e-4)
    assert HAND["derivative"] == pytest.approx(unit(0.2083, 0.2778, 1.0), abs=2e-4)


@pytest.mark.parametrize("method", ALL)
def test_tilted_pair_matches_the_hand_derivation(method):
    out = fb.blend(texel(B), texel(A), method)
    assert out.dtype == np.float32
    np.testing.assert_allclose(out[0, 0], HAND[method], atol=2e-6)


def test_registry_is_the_design_table_and_udk_is_udn():
    assert ALL == ["average", "overlay", "photoshop", "udn", "compound", "whiteout",
                   "derivative", "rnm", "surface"]
    np.testing.assert_array_equal(fb.blend(texel(B), texel(A), "udk"),
                                  fb.blend(texel(B), texel(A), "udn"))
    assert fb.resolve(" UDK ") == "udn"
    for name in ALL:
        assert fb.describe(name) and "\n" not in fb.describe(name)


def test_unknown_method_lists_every_valid_name():
    with pytest.raises(InputError) as info:
        fb.blend(texel(B), texel(A), "multiply")
    message = str(info.value)
    assert "'multiply'" in message
    for name in [*ALL, "udk"]:
        assert name in message


@pytest.mark.parametrize("method", FLAT_LAYER_EXACT)
def test_flat_layer_is_the_identity(method, random_normals):
    b = random_normals(8, 8)
    flat = np.broadcast_to(FLAT, b.shape)
    np.testing.assert_allclose(fb.blend(b, flat, method), b, atol=1e-6)


def test_flat_layer_under_photoshop_is_the_base_quantised_to_8_bits(random_normals):
    b = random_normals(8, 8)
    out = fb.blend(b, np.broadcast_to(FLAT, b.shape), "photoshop")
    # The flat layer encodes to exactly (128, 128, 255): the result is the base's 8-bit code.
    expected = np.rint(b * 127.5 + 127.5) / 127.5 - 1
    expected /= np.linalg.norm(expected, axis=-1, keepdims=True)
    np.testing.assert_allclose(out, expected, atol=1e-6)
    np.testing.assert_allclose(out, b, atol=2 / 255)


@pytest.mark.parametrize("method, expected, degrees", [
    ("average", unit(bx, by, bz + 1), 10.0),  # normalize(b + U): about half the tilt
    # encoded flat x, y are 0.5, which leave B's x, y as they are (2B * 0.5, 1 - (1 - B));
    # encoded flat z is 1, which saturates z: 1 - 2(1 - B)(1 - 1) = 1
    ("overlay", unit(bx, by, 1), 1.4),
])
def test_flat_layer_alters_the_base_under_average_and_overlay(method, expected, degrees):
    out = fb.blend(texel(B), np.broadcast_to(FLAT, (1, 1, 3)), method)[0, 0]
    np.testing.assert_allclose(out, expected, atol=1e-6)
    angle = math.degrees(math.acos(min(1.0, float(np.dot(out, B)))))
    assert angle > degrees


@pytest.mark.parametrize("method", FLAT_BASE_EXACT)
def test_flat_base_returns_the_layer(method, random_normals):
    a = random_normals(8, 8)
    np.testing.assert_allclose(fb.blend(np.broadcast_to(FLAT, a.shape), a, method), a, atol=1e-6)


def test_flat_base_under_photoshop_is_the_layer_quantised_to_8_bits(random_normals):
    a = random_normals(8, 8)
    out = fb.blend(np.broadcast_to(FLAT, a.shape), a, "photoshop")
    np.testing.assert_allclose(out, a, atol=2 / 255)


@pytest.mark.parametrize("method", ["average", "overlay", "udn"])
def test_flat_base_does_not_return_the_layer(method):
    out = fb.blend(np.broadcast_to(FLAT, (1, 1, 3)), texel(A), method)[0, 0]
    expected = {
        "average": unit(ax, ay, az + 1),
        # encoded U is (0.5, 0.5, 1): 0.5 is not < 0.5, so 1 - 2 * 0.5 * (1 - A) = A; z -> 1
        "overlay": unit(ax, ay, 1),
        "udn": unit(ax, ay, 1),  # keeps the base's blue
    }[method]
    np.testing.assert_allclose(out, expected, atol=1e-6)
    assert not np.allclose(out, A, atol=1e-2)


# --- properties -------------------------------------------------------------------------

SHAPES = st.tuples(st.integers(1, 5), st.integers(1, 5))
FEW = settings(max_examples=40, deadline=None)


def _pair(data, normal_arrays, min_z):
    shape = data.draw(SHAPES)
    return data.draw(normal_arrays(shape, min_z)), data.draw(normal_arrays(shape, min_z))


@FEW
@given(data=st.data())
@pytest.mark.parametrize("method", ALL)
def test_unit_length_and_z_positive_for_tilts_under_45_degrees(method, data, normal_arrays):
    b, a = _pair(data, normal_arrays, COS45 + 0.01)
    out = fb.blend(b, a, method)
    assert out.dtype == np.float32 and out.shape == b.shape
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-5)
    assert np.all(out[..., 2] > 0)


@FEW
@given(data=st.data())
@pytest.mark.parametrize("method", Z_ALWAYS_POSITIVE)
def test_z_positive_for_any_valid_pair(method, data, normal_arrays):
    b, a = _pair(data, normal_arrays, 0.02)
    out = fb.blend(b, a, method)
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-5)
    assert np.all(out[..., 2] > 0)


@pytest.mark.parametrize("method", sorted(set(ALL) - set(Z_ALWAYS_POSITIVE)))
def test_steep_pairs_stay_above_the_horizon(method):
    # Two 80-degree tilts the same way: the combined tilt passes 90 degrees. compound's
    # z = b.z + a.z - 1 < 0; photoshop clamps 2 * 0.17 * 127.5 + ... below 127.5; rnm and
    # surface turn the layer past the horizon. The formula says so; blend() lifts the
    # result to the horizon, keeping its direction across the surface.
    s, c = math.sin(math.radians(80)), math.cos(math.radians(80))
    b = a = texel((s, 0, c))
    raw = fb.METHODS[method].function(b, a)
    assert raw[0, 0, 2] <= 0
    out = fb.blend(b, a, method)
    assert out[0, 0, 2] == pytest.approx(1e-3, rel=1e-3)
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-6)
    # the direction across the surface is the formula's (photoshop's y is 8-bit 128's 1/255)
    across = raw[0, 0, :2] / np.linalg.norm(raw[0, 0, :2])
    np.testing.assert_allclose(out[0, 0, :2] / np.linalg.norm(out[0, 0, :2]), across, atol=1e-6)


@pytest.mark.parametrize("method", ["compound", "rnm", "surface", "photoshop"])
def test_a_stack_of_steep_layers_stays_finite(method):
    s, c = math.sin(math.radians(60)), math.cos(math.radians(60))
    layer = texel((s, 0, c))
    out = fb.blend_stack(layer, [layer] * 4, method)
    assert np.all(np.isfinite(out)) and out[0, 0, 2] > 0
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1, atol=1e-6)


@FEW
@given(data=st.data(), weight=st.sampled_from([0.0, -0.0]))
@pytest.mark.parametrize("method", ALL)
def test_weight_zero_is_the_identity(method, data, weight, normal_arrays):
    b, a = _pair(data, normal_arrays, 0.05)
    out = fb.blend(b, a, method, weight=weight)
    np.testing.assert_array_equal(out, b)
    assert out.dtype == np.float32
    # a mask of zeros and ones: the zeros keep the base, the ones are the unmasked blend
    mask = (np.arange(b.shape[0] * b.shape[1]).reshape(b.shape[:2]) % 2).astype(np.float32)
    out = fb.blend(b, a, method, mask=mask)
    np.testing.assert_array_equal(out[mask == 0], b[mask == 0])
    # a per-texel weight of 1 rounds differently from the scalar 1; where a composite is
    # laid on the horizon its direction across is divided by a length down to Z_FLOOR,
    # which scales that rounding by up to 1 / Z_FLOOR
    np.testing.assert_allclose(out[mask == 1], fb.blend(b, a, method)[mask == 1], atol=2e-5)
    np.testing.assert_array_equal(fb.blend(b, a, method, weight=weight, mask=mask), b)


@FEW
@given(data=st.data(), weight=st.floats(-2, 2, width=32),
       values=st.lists(st.floats(0, 1, width=32), min_size=1, max_size=4))
@pytest.mark.parametrize("method", ["compound", "rnm", "surface"])
def test_mask_times_weight_is_a_per_texel_weight(method, data, weight, values, normal_arrays):
    b, a = _pair(data, normal_arrays, 0.8)
    mask = np.resize(np.array(values, np.float32), b.shape[:2])
    out = fb.blend(b, a, method, weight=weight, mask=mask)
    for row, col in np.ndindex(*mask.shape):
        texel_out = fb.blend(b[row:row + 1, col:col + 1], a[row:row + 1, col:col + 1], method,
                             weight=float(np.float32(weight) * mask[row, col]))
        np.testing.assert_allclose(out[row, col], texel_out[0, 0], atol=1e-6)


@FEW
@given(data=st.data(), weights=st.lists(st.floats(0, 1.5, width=32), min_size=3, max_size=3))
def test_derivative_does_not_depend_on_layer_order(data, weights, normal_arrays):
    shape = data.draw(SHAPES)
    base = data.draw(normal_arrays(shape, 0.2))
    layers = [data.draw(normal_arrays(shape, 0.2)) for _ in range(3)]
    masks = [None, np.full(shape, 0.5, np.float32), None]
    results = [
        fb.blend_stack(base, [layers[i] for i in order], "derivative",
                       weights=[weights[i] for i in order], masks=[masks[i] for i in order])
        for order in itertools.permutations(range(3))
    ]
    for result in results:
        np.testing.assert_allclose(result, results[0], atol=1e-5)
    # the slopes add, whatever the order; the mask halves the second layer's
    h_u = slopes(results[0])[0]
    m = [1, 1, 0.5, 1]
    expected_hu = sum(w * m[i] * slopes(n)[0]
                      for i, (w, n) in enumerate(zip([1, *weights], [base, *layers])))
    np.testing.assert_allclose(h_u, expected_hu, rtol=1e-3, atol=1e-3)


def _shortest_arc(to: np.ndarray) -> np.ndarray:
    """Rodrigues' formula for the rotation taking U = (0, 0, 1) onto unit vector ``to``.

    With v = U x to and c = U . to: R = I + [v]x + [v]x^2 / (1 + c).
    """
    v = np.cross([0.0, 0.0, 1.0], to)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1.0 + to[2])


@FEW
@given(data=st.data())
def test_rnm_rotates_the_layer_by_the_shortest_arc_from_u_to_the_base(data, normal_arrays):
    b, a = _pair(data, normal_arrays, 0.1)
    out = fb.METHODS["rnm"].function(b, a)  # the formula, before blend() lifts it to the horizon
    for index in np.ndindex(*b.shape[:2]):
        rotation = _shortest_arc(b[index].astype(np.float64))
        np.testing.assert_allclose(rotation @ [0, 0, 1], b[index], atol=1e-6)
        np.testing.assert_allclose(out[index], rotation @ a[index], atol=2e-5)


def test_rnm_rotation_agrees_with_scipy_align_vectors():
    from scipy.spatial.transform import Rotation

    rotation, _ = Rotation.align_vectors([B], [[0, 0, 1]])
    np.testing.assert_allclose(rotation.as_matrix(), _shortest_arc(np.array(B)), atol=1e-9)
    np.testing.assert_allclose(HAND["rnm"], rotation.apply(A), atol=1e-9)


def test_stack_folds_in_order_each_layer_over_the_composite():
    layers = [texel(A), texel(unit(0.2, 0.1, 0.95))]
    expected = fb.blend(fb.blend(texel(B), layers[0], "rnm", weight=0.5), layers[1], "rnm")
    out = fb.blend_stack(texel(B), layers, "rnm", weights=[0.5, 1.0])
    np.testing.assert_array_equal(out, expected)
    reversed_order = fb.blend_stack(texel(B), layers[::-1], "rnm", weights=[1.0, 0.5])
    assert not np.allclose(out, reversed_order, atol=1e-4)  # rnm, unlike derivative, is ordered
    np.testing.assert_array_equal(fb.blend_stack(texel(B), []), texel(B))


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("weight", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("method", ["average", "photoshop", "surface"])
def test_output_is_float32_whatever_the_input_precision(method, weight, dtype):
    b, a = texel(B).astype(dtype), texel(A).astype(dtype)
    assert fb.blend(b, a, method, weight=weight).dtype == np.float32
    mask = np.zeros((1, 1), dtype)
    assert fb.blend(b, a, method, weight=weight, mask=mask).dtype == np.float32


@pytest.mark.parametrize("size", [(1, 1), (1, 7), (6, 1), (33, 17)])
def test_sizes_keep_their_shape(size, random_normals):
    b, a = random_normals(*size), random_normals(*size)
    for method in ALL:
        assert fb.blend(b, a, method).shape == (*size, 3)


@pytest.mark.parametrize("call, expected", [
    (lambda b: fb.blend(b, b[:, :2]), "layer"),
    (lambda b: fb.blend(b[..., :2], b), "base"),
    (lambda b: fb.blend(b, b[:2]), "layer is 4x2 but base is 4x3"),
    (lambda b: fb.blend(b, b, mask=np.ones((3, 3))), "mask is 3x3 but the maps are 4x3"),
    (lambda b: fb.blend_stack(b, [b, b], weights=[1.0]), "2 layer(s) but 1 weight(s)"),
])
def test_shape_errors_say_which_array_and_its_size(call, expected, random_normals):
    with pytest.raises(InputError, match=re.escape(expected)):
        call(random_normals(3, 4))
