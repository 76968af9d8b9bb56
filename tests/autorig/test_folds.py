"""Fold maps from strain: the folds run across the compression (measured from the
decoded normals, as a doubled-angle mean weighted by slope), their depth and spacing
follow its magnitude, and no compression or no coverage is the flat normal exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from facerig.autorig.folds import FoldParams, amplitude, fold_error, synthesise, wavelength
from facerig.errors import InputError
from facerig.heads.strain import head_plan, shape_strain
from facerig.heads.uvraster import UVRaster


def uv_grid(size: int) -> tuple[np.ndarray, np.ndarray]:
    """Each texel centre's (u, v), v up: row 0 is the top."""
    rows, cols = np.mgrid[0:size, 0:size]
    return (cols + 0.5) / size, 1.0 - (rows + 0.5) / size


def unit(theta: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(theta), np.sin(theta)], axis=-1)


def test_the_measure_of_a_fold_map_made_by_hand():
    """A height h = sin(k (u cos 30 + v sin 30)) varies along 30 degrees; its normals are
    normalize(-h_u, -h_v, 1). Measured against 30 degrees it is exact, against 75 or -15
    (either sign) 45 off, and against 50 degrees on every second column (whose slopes are
    alike on average) its bias is -10 and its spread 10."""
    size = 128
    u, v = uv_grid(size)
    k = 2 * math.pi * 6
    along = math.radians(30)
    slope = k * np.cos(k * (u * math.cos(along) + v * math.sin(along)))
    normals = np.stack([-slope * math.cos(along), -slope * math.sin(along),
                        np.ones_like(u)], axis=-1)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    full = np.ones((size, size), bool)
    bias, spread = fold_error(normals, unit(np.full((size, size), along)), full)
    assert bias == pytest.approx(0, abs=1e-9) and spread == pytest.approx(0, abs=1e-9)
    assert fold_error(normals, unit(np.full((size, size), math.radians(75))), full) \
        == pytest.approx((-45, 45))
    assert fold_error(normals, -unit(np.full((size, size), math.radians(-15))), full) \
        == pytest.approx((45, 45))
    tilted = np.where((np.arange(size) % 2 == 0)[None, :], math.radians(50), along)
    assert fold_error(normals, unit(tilted), full) == pytest.approx((-10, 10), abs=0.2)
    with pytest.raises(InputError, match="no slope"):
        fold_error(np.dstack([0 * u, 0 * u, 1 + 0 * u]), unit(tilted), full)


def test_folds_run_across_a_constant_direction():
    size = 192
    full = np.ones((size, size), bool)
    compression = np.full((size, size), 0.2)
    along = unit(np.full((size, size), math.radians(30)))
    bias, spread = fold_error(synthesise(compression, along, full), along, full)
    assert abs(bias) < 3 and spread < 10
    # the sign of the green channel matters: the mirror image, -30 degrees, is 60 away
    mirrored = along * (1, -1)
    assert fold_error(synthesise(compression, mirrored, full), along, full)[0] \
        == pytest.approx(-60, abs=3)
    # either sign of an axial direction is the same folds
    np.testing.assert_array_equal(synthesise(compression, -along, full),
                                  synthesise(compression, along, full))


@pytest.mark.parametrize("turn", [0.0, math.pi / 2], ids=["radial", "around"])
def test_folds_follow_a_curving_direction(turn):
    size = 256
    u, v = uv_grid(size)
    radius = np.hypot(u - 0.5, v - 0.5)
    direction = unit(np.arctan2(v - 0.5, u - 0.5) + turn)
    compression = np.clip(0.5 * (1 - radius / 0.45), 0, None)
    normals = synthesise(compression, direction, radius < 0.45)
    bias, spread = fold_error(normals, direction, (radius > 0.08) & (radius < 0.42))
    assert abs(bias) < 3 and spread < 10


def test_no_compression_and_no_coverage_are_flat_exactly():
    size = 96
    u, v = uv_grid(size)
    direction = unit(np.full((size, size), 0.7))
    flat = np.zeros((size, size, 3), np.float32)
    flat[..., 2] = 1
    np.testing.assert_array_equal(synthesise(np.zeros((size, size)), direction,
                                             np.ones((size, size), bool)), flat)
    covered = u < 0.5
    normals = synthesise(np.full((size, size), 0.3), direction, covered)
    np.testing.assert_array_equal(normals[~covered], flat[~covered])
    assert np.mean(normals[covered][:, 2] < 1) > 0.9  # the covered part does fold


@settings(max_examples=12)
@given(seed=st.integers(0, 2**16),
       compression=hnp.arrays(np.float64, (24, 24), elements=st.floats(0, 2)),
       coverage=hnp.arrays(np.bool_, (24, 24)))
@example(seed=0, compression=np.full((24, 24), 1e-308), coverage=np.ones((24, 24), bool))
@example(seed=0, compression=np.full((24, 24), 1e300), coverage=np.ones((24, 24), bool))
def test_normals_are_unit_and_face_out(seed, compression, coverage):
    theta = np.random.default_rng(seed).uniform(0, 2 * math.pi, (24, 24))
    normals = synthesise(compression, unit(theta), coverage, FoldParams(seed=seed))
    assert normals.dtype == np.float32 and normals.shape == (24, 24, 3)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=-1), 1, atol=1e-5)
    assert np.all(normals[..., 2] > 0)
    assert np.all(normals[~coverage] == (0, 0, 1))


def test_the_formulas():
    params = FoldParams(spacing=12, tightening=0.5, longest=48, depth=0.5)
    c = np.array([0.25, 4.0, 0.01, 100.0, 0.0])
    np.testing.assert_allclose(wavelength(c, params), [24, 6, 48, 3, 48])
    np.testing.assert_allclose(amplitude(c, params),
                               0.5 * np.array([24, 6, 48, 3, 48])
                               * np.sqrt(np.exp(c) - 1) / math.pi)
    # depth 1 keeps the skin's length: a sine of that amplitude is 1 / s2 = e^c times as
    # long as its span (to first order, so close for slight compression)
    for slight in (0.01, 0.05):
        lam, a = float(wavelength(slight)), float(amplitude(slight, FoldParams(depth=1)))
        x = np.linspace(0, lam, 20001)
        arc = np.trapezoid(np.hypot(1, 2 * math.pi * a / lam * np.cos(2 * math.pi * x / lam)), x)
        assert arc / lam == pytest.approx(math.exp(slight), rel=slight ** 2)


def test_more_compression_folds_deeper_and_tighter():
    size = 256
    full = np.ones((size, size), bool)
    across_u = unit(np.zeros((size, size)))
    # same wavelength, same noise: the slopes scale exactly as sqrt(exp(c) - 1)
    same = FoldParams(sharpness=0, tightening=0)
    slopes = []
    for c in (0.1, 0.4):
        normals = synthesise(np.full((size, size), c), across_u, full, same)
        slopes.append(-normals[..., 0] / normals[..., 2])
    np.testing.assert_allclose(slopes[1], slopes[0] * math.sqrt(math.expm1(0.4) / math.expm1(0.1)),
                               rtol=1e-4, atol=1e-6)
    # the folds' spacing, as the peak of the slopes' spectrum along u, follows wavelength()
    for c in (0.1, 0.4):
        normals = synthesise(np.full((size, size), c), across_u, full)
        power = np.mean(np.abs(np.fft.rfft(normals[..., 0], axis=1)) ** 2, axis=0)
        peak = 1 / np.fft.rfftfreq(size)[1 + np.argmax(power[1:])]
        assert peak == pytest.approx(float(wavelength(c)), rel=0.15)


def test_seeds_and_bad_input():
    size = 64
    c, d, cov = np.full((size, size), 0.3), unit(np.ones((size, size))), np.ones((size, size), bool)
    np.testing.assert_array_equal(synthesise(c, d, cov), synthesise(c, d, cov))
    assert not np.array_equal(synthesise(c, d, cov), synthesise(c, d, cov, FoldParams(seed=1)))
    with pytest.raises(InputError, match="negative or not finite"):
        synthesise(-c, d, cov)
    with pytest.raises(InputError, match="direction must be 64x64x2"):
        synthesise(c, d[:, :, :1], cov)
    with pytest.raises(InputError, match="fold spacing must be a finite number >= 3"):
        FoldParams(spacing=0)
    with pytest.raises(InputError, match="must be at least spacing"):
        FoldParams(spacing=20, longest=10)


@pytest.fixture(scope="module")
def ict_raster(ict_head):
    return UVRaster(ict_head.uv[ict_head.faces], 512), head_plan(ict_head)


@pytest.mark.parametrize("shape", ["browInnerUp_L", "mouthSmile_L"])
def test_ict_folds_run_across_its_shapes_compression(ict_head, ict_raster, shape):
    raster, plan = ict_raster
    strain = shape_strain(ict_head, shape, plan=plan)
    compression, direction = raster(strain.compression), raster(strain.direction)
    normals = synthesise(compression, direction, raster.coverage)
    bias, spread = fold_error(normals, direction, raster.coverage & (compression > 0.05))
    assert abs(bias) < 3 and spread < 10
