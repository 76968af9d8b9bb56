"""Fold normal maps synthesised from strain, for a head that has no painted wrinkle maps.

Skin that a shape compresses buckles into folds that run across the direction of greatest
compression: the fold's height varies along that direction. The height is oriented noise
(Gabor noise made by filtering one field of white noise with a bank of oriented band-pass
filters, each texel reading the filters nearest its own direction and wavelength), so the
folds follow a curving direction field without a phase to solve for, and break up as
real creases do. docs/folds-and-tension.md gives the formulas; :class:`FoldParams` holds
what a user may turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from facerig.errors import InputError

__all__ = ["MOST", "FoldParams", "wavelength", "amplitude", "synthesise", "fold_error"]

#: The shortest fold wavelength drawn, in texels: shorter aliases (Nyquist is 2).
SHORTEST = 3.0
#: The compression a fold map reads at most (skin shortened to e^-10, 0.005 % of its length:
#: no real shape comes near), so no slope overflows.
MOST = 10.0
#: Neighbouring wavelength bands of the filter bank differ by this ratio.
_BAND_RATIO = math.sqrt(2.0)
#: Each filter's radial bandwidth (Gaussian sigma) as a fraction of its frequency.
_RADIAL_WIDTH = 0.25


@dataclass(frozen=True)
class FoldParams:
    """What shapes the synthesised folds (docs/folds-and-tension.md, "Fold maps").

    ``spacing``: the fold wavelength in texels at compression 1; it grows as
    ``compression ** -tightening`` where the compression is slighter, up to ``longest``
    texels. ``depth``: the folds' amplitude as a fraction of the one that keeps the skin's
    length (1: all of the compression goes into the folds). ``sharpness``: the profile,
    0 a sine, larger values narrow creases between flat skin. ``length``: how long a fold
    runs along itself, in wavelengths. ``smoothing``: the Gaussian sigma in texels over
    which the compression and its direction are smoothed first. ``seed``: the noise.
    """

    spacing: float = 12.0
    tightening: float = 0.5
    longest: float = 48.0
    depth: float = 0.5
    sharpness: float = 2.0
    length: float = 1.5
    smoothing: float = 4.0
    seed: int = 0

    def __post_init__(self) -> None:
        lowest = {"spacing": SHORTEST, "longest": SHORTEST, "length": 0.25}
        for item in fields(self):
            value = getattr(self, item.name)
            if item.name == "seed":
                if not isinstance(value, int) or value < 0:
                    raise InputError(f"fold seed must be a whole number >= 0, not {value!r}")
                continue
            low = lowest.get(item.name, 0.0)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value < low:
                raise InputError(f"fold {item.name} must be a finite number >= {low:g}, "
                                 f"not {value!r}")
        if self.longest < self.spacing:
            raise InputError(f"fold longest ({self.longest:g}) must be at least spacing "
                             f"({self.spacing:g})")


def wavelength(compression: np.ndarray, params: FoldParams = FoldParams()) -> np.ndarray:
    """The fold wavelength in texels, ``clip(spacing * c ** -tightening, 3, longest)``."""
    c = np.asarray(compression, np.float64)
    with np.errstate(divide="ignore"):
        raw = params.spacing * np.where(c > 0, c, 0.0) ** -params.tightening
    return np.clip(raw, min(SHORTEST, params.longest), params.longest)


def amplitude(compression: np.ndarray, params: FoldParams = FoldParams()) -> np.ndarray:
    """The fold amplitude in texels, ``depth * wavelength * sqrt(exp(c) - 1) / pi``.

    A sine of amplitude ``A`` and wavelength ``L`` is ``1 + (pi A / L)^2`` times as long as
    its span, to first order; skin shortened to ``s2 = exp(-c)`` of its length keeps that
    length when ``A = L sqrt(1 / s2 - 1) / pi``. Its steepest slope, ``2 sqrt(exp(c) - 1)``
    times ``depth``, depends on the compression alone, not on the wavelength."""
    c = np.maximum(np.asarray(compression, np.float64), 0.0)
    return params.depth * wavelength(c, params) * np.sqrt(np.expm1(c)) / math.pi


def _smoothed(values: np.ndarray, weight: np.ndarray, sigma: float) -> np.ndarray:
    """Normalised convolution: the Gaussian mean of ``values`` weighted by ``weight``
    (each channel of a HxWxC array alike), 0 where no weight is near."""
    from scipy.ndimage import gaussian_filter

    if sigma <= 0:
        return np.asarray(values, np.float64).copy()
    weight = np.asarray(weight, np.float32)
    total = gaussian_filter(weight, sigma, mode="nearest", truncate=3.0)
    stack = values if values.ndim == 3 else values[..., None]
    out = np.stack([gaussian_filter((stack[..., k] * weight).astype(np.float32), sigma,
                                    mode="nearest", truncate=3.0)
                    for k in range(stack.shape[-1])], axis=-1).astype(np.float64)
    out = np.where(total[..., None] > 1e-12, out / np.maximum(total, 1e-30)[..., None], 0.0)
    return out if values.ndim == 3 else out[..., 0]


def _pixel_angles(direction: np.ndarray, height: int, width: int) -> np.ndarray:
    """UV-space directions as image angles (radians from +column towards +row, mod pi):
    ``(du, dv)`` is ``(du W, -dv H)`` in texels, rows growing downward."""
    return np.mod(np.arctan2(-direction[..., 1] * height, direction[..., 0] * width), math.pi)


class _Bank:
    """The band-pass filters of one H x W noise field, on its rfft grid: filter (i, j)
    passes frequencies near ``(cos t_i, sin t_i) / L_j`` and their negatives, Gaussian
    along (sigma ``0.25 / L_j``) and across (``1 / (2 pi length L_j)``)."""

    def __init__(self, shape: tuple[int, int], angles: int, wavelengths: np.ndarray,
                 length: float):
        height, width = shape
        self.shape = shape
        self.fy = np.fft.fftfreq(height)
        self.fx = np.fft.rfftfreq(width)
        # each frequency's count in the full plane: the rfft's inner columns stand for two
        self.count = np.where((self.fx == 0) | (self.fx == 0.5), 1.0, 2.0)
        self.angles = np.arange(angles) * (math.pi / angles)
        self.wavelengths = wavelengths
        self.across = 1.0 / (2.0 * math.pi * length)  # angular sigma, radians
        self.slopes = ((2j * math.pi * self.fx)[None, :].astype(np.complex64),
                       (2j * math.pi * self.fy)[:, None].astype(np.complex64))

    def response(self, i: int, j: int) -> tuple[tuple[np.ndarray, np.ndarray], np.ndarray]:
        """Filter (i, j) where it is not negligible: the rows and columns of the rfft grid
        within 5 sigmas of its lobes, and its gain there, scaled so unit white noise gives
        unit variance."""
        f0 = 1.0 / self.wavelengths[j]
        c, s = math.cos(self.angles[i]), math.sin(self.angles[i])
        radius = f0 * (1.0 + 5.0 * max(_RADIAL_WIDTH, self.across))
        rows = np.flatnonzero(np.abs(self.fy) <= radius)
        cols = np.flatnonzero(self.fx <= radius)
        fy, fx = self.fy[rows][:, None], self.fx[cols][None, :]
        gain = np.zeros((len(rows), len(cols)))
        for sign in (1.0, -1.0):
            along = c * fx + s * fy - sign * f0
            side = -s * fx + c * fy
            gain += np.exp(-0.5 * ((along / (_RADIAL_WIDTH * f0)) ** 2
                                   + (side / (self.across * f0)) ** 2))
        variance = np.sum(self.count[cols] * gain * gain) / (self.shape[0] * self.shape[1])
        return (rows, cols), gain / math.sqrt(max(variance, 1e-300))

    def correlation(self, a: tuple, b: tuple) -> float:
        """The correlation of two filters' (unit-variance) outputs of the same noise."""
        (rows_a, cols_a), gain_a = a
        (rows_b, cols_b), gain_b = b
        _, ra, rb = np.intersect1d(rows_a, rows_b, return_indices=True)
        cols, ca, cb = np.intersect1d(cols_a, cols_b, return_indices=True)
        overlap = gain_a[np.ix_(ra, ca)] * gain_b[np.ix_(rb, cb)]
        return float(np.sum(self.count[cols] * overlap) / (self.shape[0] * self.shape[1]))

    def fields(self, spectrum: np.ndarray, i: int, j: int) -> list[np.ndarray]:
        """Filter (i, j)'s output of the noise whose rfft is ``spectrum``, and its slopes
        per texel of column and of row: three H x W fields. The inverse transform runs
        down the columns the filter spans only, then along every row."""
        import scipy.fft

        (rows, cols), gain = self.response(i, j)
        height, width = self.shape
        band = np.zeros((height, len(cols)), np.complex64)
        band[rows] = spectrum[np.ix_(rows, cols)] * gain.astype(np.float32)
        down = scipy.fft.ifft(band, axis=0, workers=-1)
        down_v = scipy.fft.ifft(band * self.slopes[1], axis=0, workers=-1)
        out = []
        for part in (down, down * self.slopes[0][:, cols], down_v):
            full = np.zeros((height, width // 2 + 1), np.complex64)
            full[:, cols] = part
            out.append(scipy.fft.irfft(full, n=width, axis=1, workers=-1))
        return out


def _noise(shape: tuple[int, int], angle: np.ndarray, length_px: np.ndarray,
           active: np.ndarray, params: FoldParams) -> tuple[np.ndarray, np.ndarray]:
    """Oriented noise of unit variance and its slopes (per texel of column and row) at
    the active texels: the white noise filtered to stripes whose gradient lies at
    ``angle`` with wavelength ``length_px``, read by bilinear interpolation over the
    bank's nearest angles and wavelengths and rescaled by the blend's own standard
    deviation (neighbouring filters' outputs are correlated).

    The slopes are each filter's exact gradient, blended with the same weights: the
    blend weights' own change across texels is left out, since where the direction turns
    it would tilt the slopes along the folds (by about ``wavelength * length / radius``)."""
    import scipy.fft

    across = 1.0 / (2.0 * math.pi * params.length)
    count = max(8, math.ceil(math.pi / (1.5 * across)))
    where = np.flatnonzero(active)
    lengths = length_px.reshape(-1)[where]
    lo, hi = float(lengths.min()), float(lengths.max())
    bands = max(1, math.ceil(math.log(hi / lo) / math.log(_BAND_RATIO) - 1e-9) + 1)
    bank = _Bank(shape, count, lo * _BAND_RATIO ** np.arange(bands), params.length)
    noise = np.random.default_rng(params.seed).standard_normal(shape).astype(np.float32)
    spectrum = scipy.fft.rfft2(noise, workers=-1)

    t = angle.reshape(-1)[where] / (math.pi / count)
    i0 = np.floor(t).astype(np.int64) % count
    ta = t - np.floor(t)
    b = np.log(lengths / lo) / math.log(_BAND_RATIO)
    j0 = np.clip(np.floor(b).astype(np.int64), 0, max(bands - 2, 0))
    tb = np.clip(b - j0, 0.0, 1.0) if bands > 1 else np.zeros_like(b)
    total = np.zeros((3, len(where)))
    order = np.argsort(i0, kind="stable")
    starts = np.searchsorted(i0[order], np.arange(count + 1))
    for i in range(count):
        lower = order[starts[i]:starts[i + 1]]  # texels reading angle i as the lower one
        upper = order[starts[(i - 1) % count]:starts[(i - 1) % count + 1]]
        at = np.concatenate([lower, upper])
        w_angle = np.concatenate([1 - ta[lower], ta[upper]])
        for j in range(bands):
            w = w_angle * (np.where(j0[at] == j, 1 - tb[at], 0.0)
                           + np.where(j0[at] + 1 == j, tb[at], 0.0))
            used = w != 0
            if not used.any():
                continue
            at_used = at[used]
            for k, field in enumerate(bank.fields(spectrum, i, j)):
                total[k, at_used] += w[used] * field.reshape(-1)[where[at_used]]
    # filter correlations, by symmetry one per band (pair): across angles, bands, both
    base = [bank.response(0, j) for j in range(bands)]
    turned = [bank.response(1, j) for j in range(bands)]
    rho_angle = np.array([bank.correlation(base[j], turned[j]) for j in range(bands)])
    rho_band, rho_both = (np.array([bank.correlation(base[j], other[j + 1])
                                    for j in range(bands - 1)] or [0.0])
                          for other in (base, turned))
    wa = np.stack([1 - ta, ta])
    wb = np.stack([1 - tb, tb])
    variance = ((wa[0] ** 2 + wa[1] ** 2) * (wb[0] ** 2 + wb[1] ** 2)
                + 2 * wa[0] * wa[1] * (wb[0] ** 2 * rho_angle[j0]
                                       + wb[1] ** 2 * rho_angle[np.minimum(j0 + 1, bands - 1)])
                + 2 * wb[0] * wb[1] * (wa[0] ** 2 + wa[1] ** 2) * rho_band[j0]
                + 4 * wa[0] * wa[1] * wb[0] * wb[1] * rho_both[j0])
    out = np.zeros((3, shape[0] * shape[1]))
    out[:, where] = total / np.sqrt(np.maximum(variance, 1e-12))
    return out[0].reshape(shape), out[1:].reshape(2, *shape)


def _checked(compression: np.ndarray, direction: np.ndarray, coverage: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    compression = np.asarray(compression, np.float64)
    direction = np.asarray(direction, np.float64)
    coverage = np.asarray(coverage, bool)
    if compression.ndim != 2:
        raise InputError(f"compression must be an HxW image, not shape {compression.shape}")
    shape = compression.shape
    if direction.shape != (*shape, 2) or coverage.shape != shape:
        raise InputError(f"direction must be {shape[0]}x{shape[1]}x2 and coverage "
                         f"{shape[0]}x{shape[1]}, not {direction.shape} and {coverage.shape}")
    bad = ~np.isfinite(compression) | (compression < 0) | ~np.isfinite(direction).all(-1)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise InputError(f"{int(bad.sum())} texels of compression or direction are negative "
                         f"or not finite (the first at row {row}, column {col}: "
                         f"{compression[row, col]!r}, {direction[row, col].tolist()}); "
                         f"expected compression >= 0 and finite directions")
    return compression, direction, coverage


def synthesise(compression: np.ndarray, direction: np.ndarray, coverage: np.ndarray,
               params: FoldParams = FoldParams()) -> np.ndarray:
    """A fold normal map (HxWx3 float32 unit tangent-space normals, OpenGL's +Y up) from
    a region's compression (HxW, ``max(0, -ln s2)``), its direction of greatest
    compression (HxWx2 unit UV-space vectors, either sign) and the texels the region
    covers (HxW bool).

    The compression and its direction are smoothed over ``params.smoothing`` texels
    within the coverage (directions as ``(cos 2t, sin 2t)``, weighted by compression, so
    opposite signs agree); the height is :func:`amplitude` times the crease profile of
    oriented noise whose stripes vary along the direction, at :func:`wavelength`. Zero
    compression, and every texel outside the coverage, is the flat normal exactly; a
    compression over :data:`MOST` reads as MOST.
    """
    compression, direction, coverage = _checked(compression, direction, coverage)
    height, width = compression.shape
    normals = np.zeros((height, width, 3), np.float32)
    normals[..., 2] = 1.0
    rows, cols = np.nonzero(coverage & (compression > 0))
    if not rows.size:
        return normals
    # the region's box, with room for the smoothing to reach in and spread out (3 sigmas
    # each way): only the box is filtered, so a small region costs a small transform
    margin = math.ceil(6 * params.smoothing) + 2
    box = (slice(max(rows.min() - margin, 0), min(rows.max() + margin + 1, height)),
           slice(max(cols.min() - margin, 0), min(cols.max() + margin + 1, width)))
    theta = _pixel_angles(direction[box], height, width)
    normals[box] = _folds(np.minimum(compression[box], MOST), theta, coverage[box],
                          height / width, params)
    return normals


def _folds(compression: np.ndarray, theta: np.ndarray, coverage: np.ndarray, aspect: float,
           params: FoldParams) -> np.ndarray:
    """:func:`synthesise` in a box of the map: ``theta`` the directions as texel angles,
    ``aspect`` the whole map's height over its width."""
    import scipy.fft

    normals = np.zeros((*compression.shape, 3), np.float32)
    normals[..., 2] = 1.0
    inside = coverage.astype(np.float64)
    c = _smoothed(compression, inside, params.smoothing) * inside
    doubled = np.stack([np.cos(2 * theta), np.sin(2 * theta)], axis=-1)
    doubled = _smoothed(doubled, compression * inside, params.smoothing)
    angle = np.mod(0.5 * np.arctan2(doubled[..., 1], doubled[..., 0]), math.pi)
    active = c > 0
    if not active.any():  # compression too slight to survive the smoothing's float32
        return normals
    # the transforms run on a size they are fast at, the box in its top-left corner
    fast = tuple(scipy.fft.next_fast_len(n, real=True) for n in compression.shape)
    pad = [(0, f - n) for f, n in zip(fast, compression.shape)]
    value, slopes = _noise(fast, np.pad(angle, pad), np.pad(wavelength(c, params), pad,
                                                            constant_values=1.0),
                           np.pad(active, pad), params)
    crop = tuple(slice(0, n) for n in compression.shape)
    value, (d_col, d_row) = value[crop], (slope[crop] for slope in slopes)
    # a unit sine has standard deviation 1/sqrt(2); the profile's slope is 1 at 0
    s = value / math.sqrt(2.0)
    beta = params.sharpness
    bend = np.ones_like(s) if beta == 0 else 2.0 / (1.0 + np.exp(np.clip(beta * s, -50, 50)))
    scale = np.where(active, amplitude(c, params) * bend / math.sqrt(2.0), 0.0)
    # slopes in texels of u: h_u = dh/dcol, h_v = -(H / W) dh/drow (v grows towards row 0)
    vector = np.stack([-scale * d_col, aspect * scale * d_row, np.ones_like(s)], axis=-1)
    vector /= np.linalg.norm(vector, axis=-1, keepdims=True)
    normals[coverage] = vector[coverage].astype(np.float32)
    return normals


def fold_error(normals: np.ndarray, direction: np.ndarray, region: np.ndarray
               ) -> tuple[float, float]:
    """How far a map's folds run from across ``direction`` (HxWx2 UV-space, either sign)
    over ``region`` (HxW bool or weights), in degrees: the bias, half the angle of the
    doubled-angle mean of the differences, and the spread, their mean absolute value;
    both weighted by slope. The folds' gradient is the height's, read from the normals
    (HxWx3) as ``(h_u, h_v) = (-x / z, -y / z)``."""
    normals = np.asarray(normals, np.float64)
    h_u, h_v = -normals[..., 0] / normals[..., 2], -normals[..., 1] / normals[..., 2]
    weight = np.hypot(h_u, h_v) * np.asarray(region, np.float64)
    if not weight.any():
        raise InputError("the region holds no fold to measure (no slope there)")
    turn = np.exp(2j * (np.arctan2(h_v, h_u) - np.arctan2(direction[..., 1],
                                                           direction[..., 0])))
    bias = math.degrees(float(np.angle(np.sum(weight * turn))) / 2)
    spread = math.degrees(float(np.sum(weight * np.abs(np.angle(turn)))) / 2
                          / float(np.sum(weight)))
    return bias, spread
