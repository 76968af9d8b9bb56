"""Tangent-space normal vectors: encoding, green-channel convention, Z reconstruction,
slopes, and the weighting of a layer.

Conventions (docs/conventions.md, "Normal maps"): OpenGL tangent space (+Y up, towards
row 0) internally;
files hold ``c = n * 0.5 + 0.5``; decoded arrays are float32, HxWx3, unit length, z > 0.
A normal ``(x, y, z)`` is the surface ``h(u, v)`` with slopes ``h_u = -x/z``, ``h_v = -y/z``.
"""

from __future__ import annotations

import sys
from typing import Literal

import numpy as np

from facerig.errors import InputError

__all__ = [
    "FLAT",
    "CONVENTIONS",
    "ENCODINGS",
    "dot",
    "normalize",
    "check_channels",
    "decode",
    "encode",
    "to_convention",
    "reconstruct_z",
    "invalid_texels",
    "to_hemisphere",
    "slopes",
    "from_slopes",
    "from_heights",
    "weighted",
]

Convention = Literal["gl", "dx"]
Encoding = Literal["encoded", "signed"]

#: The unperturbed tangent-space normal U = (0, 0, 1).
FLAT = np.array([0.0, 0.0, 1.0], dtype=np.float32)
CONVENTIONS = ("gl", "dx")
ENCODINGS = ("encoded", "signed")

#: Smallest z a repaired texel or a composite keeps, so its slopes stay finite.
Z_FLOOR = 1e-3


def dot(a: np.ndarray, b: np.ndarray, *, out: np.ndarray | None = None,
        term: np.ndarray | None = None) -> np.ndarray:
    """The dot product along the last axis, summed in order, ``(a0 b0 + a1 b1) + a2 b2``,
    as the compiled kernels sum it and, for float32, bit for bit as ``einsum`` does; on
    3-vectors three times as fast as ``einsum``, which runs a general loop over the short
    axis. ``out`` (the result) and ``term`` (scratch), arrays of the result's shape, spare
    a caller that holds them the two it would allocate."""
    with np.errstate(over="ignore", invalid="ignore"):  # inf and NaN are the callers' to judge
        out = np.multiply(a[..., 0], b[..., 0], out=out)
        term = np.empty_like(out) if term is None else term
        for k in range(1, a.shape[-1]):
            np.multiply(a[..., k], b[..., k], out=term)
            out += term
    return out


def normalize(v: np.ndarray) -> np.ndarray:
    """Scale vectors along the last axis to unit length (float32); zero vectors become U."""
    v = np.asarray(v, dtype=np.float32)
    length = np.sqrt(dot(v, v))
    out = v / np.where(length > 0, length, 1.0)[..., None]
    zero = length == 0
    if np.any(zero):
        out[zero] = FLAT
    return out


def _check_choice(name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise InputError(f"{name} {value!r} is not one of {', '.join(choices)}")


def to_convention(n: np.ndarray, convention: Convention) -> np.ndarray:
    """Convert between OpenGL (+Y up) and DirectX (+Y down) by flipping green; its own inverse."""
    _check_choice("convention", convention, CONVENTIONS)
    if convention == "gl":
        return n
    out = np.array(n, dtype=np.float32, copy=True)
    out[..., 1] = -out[..., 1]
    return out


def reconstruct_z(xy: np.ndarray) -> np.ndarray:
    """Rebuild a unit normal from its X and Y (two-channel, BC5-style maps)."""
    xy = np.asarray(xy, dtype=np.float32)
    z = np.sqrt(np.maximum(0.0, 1.0 - dot(xy, xy)))
    return np.concatenate([xy, z[..., None]], axis=-1)


def invalid_texels(n: np.ndarray) -> np.ndarray:
    """Boolean HxW mask of texels that are not usable normals: NaN/inf or z <= 0."""
    finite = np.all(np.isfinite(n), axis=-1)
    return ~finite | ~(n[..., 2] > 0)


def to_hemisphere(n: np.ndarray, *, copy: bool = True) -> np.ndarray:
    """Unit normals ``n`` with z at least :data:`Z_FLOOR`: lower ones are laid on the horizon.

    A composite of two steep tilts can point into the surface (compound's z is
    ``b.z + a.z - 1``). Such a texel keeps its direction across the surface and gets
    z = Z_FLOOR, so it stays a usable base for the next layer; one with no direction
    across (straight down, within Z_FLOOR) becomes U. Texels above the floor are left as they are; ``n``
    must be unit length (as every blend method returns) and is returned itself when no
    texel is low; ``copy=False`` lifts the low texels of a float32 ``n`` in place.
    """
    low = n[..., 2] < Z_FLOOR
    if not np.any(low):
        return n
    v = np.array(n, dtype=np.float32, copy=copy)
    xy = v[low, :2]
    length = np.linalg.norm(xy, axis=-1, keepdims=True)
    # below Z_FLOOR across, the direction is rounding noise: such a texel becomes U
    has_direction = length > Z_FLOOR
    across = np.sqrt(1.0 - Z_FLOOR**2) / np.where(has_direction, length, 1.0)
    lifted = np.concatenate([xy * across, np.full_like(length, Z_FLOOR)], axis=-1)
    v[low] = np.where(has_direction, lifted, FLAT)
    return v


def _describe_invalid(bad: np.ndarray) -> str:
    rows, cols = np.nonzero(bad)
    return f"{rows.size} texel(s) with z <= 0 or NaN, the first at row {rows[0]}, column {cols[0]}"


def check_channels(shape: tuple[int, ...], source: str = "normal map") -> None:
    """Refuse pixels of ``shape`` that cannot hold normals: HxWxC with C of at least 2."""
    if len(shape) != 3 or shape[2] < 2:
        raise InputError(f"{source}: expected 2 or 3 channels (X, Y[, Z]), got shape "
                         f"{tuple(shape)}")


def decode(
    pixels: np.ndarray,
    *,
    convention: Convention = "gl",
    encoding: Encoding = "encoded",
    repair: bool = False,
    source: str = "normal map",
    copy: bool = True,
    compiled: bool | None = None,
) -> np.ndarray:
    """Turn stored pixel values (HxWx2 or HxWx3+, any float range) into unit OpenGL normals.

    Texels that are NaN or point into the surface (z <= 0) are refused with their count and
    first location, unless ``repair`` is set: NaN texels then become U and, once renormalised,
    texels with z below :data:`Z_FLOOR` are laid on the horizon (:func:`to_hemisphere`).
    ``copy=False`` lets decode work in ``pixels`` itself when it is a float32 HxWx3 array
    (a reader's own, freshly read), sparing a copy of the map. ``compiled`` picks the
    compiled pass (True) or the numpy sequence (False), which give the same bits; by
    default the compiled pass runs where it pays (see :data:`COMPILED_FROM`).
    """
    _check_choice("encoding", encoding, ENCODINGS)
    _check_choice("convention", convention, CONVENTIONS)
    pixels = np.asarray(pixels, dtype=np.float32)
    check_channels(pixels.shape, source)
    if compiled is None:
        compiled = _compiled_pays(pixels)
    # In place where allowed; otherwise (two channels, more than three, a caller's array)
    # into one float32 copy.
    in_place = not copy and pixels.shape[2] == 3 and pixels.flags.writeable
    v = pixels if in_place else np.empty(pixels.shape[:2] + (min(pixels.shape[2], 3),),
                                         dtype=np.float32)
    if pixels.shape[2] >= 3 and pixels.flags.c_contiguous and compiled:
        return _decode_3(pixels, v, convention, encoding, repair, source)
    if encoding == "encoded":
        np.multiply(pixels[..., :3], 2.0, out=v)
        v -= 1.0
    else:
        np.copyto(v, pixels[..., :3])
    if v.shape[2] == 2:
        v = reconstruct_z(v)
    if convention == "dx":
        v[..., 1] *= -1.0
    squared = dot(v, v)
    # a NaN or infinite component makes its squared length non-finite: one scan finds both
    if np.isfinite(squared).all() and (v[..., 2] > 0).all():
        length = np.sqrt(squared, out=squared)
        v /= length[..., None]
        return to_hemisphere(v, copy=False) if repair else v
    return _refuse_or_repair(v, np.ones(v.shape[:2], dtype=bool), repair, source)


#: Texels from which decoding in the compiled pass pays for loading numba (~0.6 s, once per
#: process) by itself: the numpy sequence costs ~20 ns per texel more, so a 4K map.
COMPILED_FROM = 4096 * 4096


def _compiled_pays(pixels: np.ndarray) -> bool:
    """True where the compiled pass is the faster: numba is loaded already (a frame was
    composited, a map decoded), or the map is large enough to pay for loading it."""
    return "numba" in sys.modules or pixels.shape[0] * pixels.shape[1] >= COMPILED_FROM


def _refuse_or_repair(v: np.ndarray, left: np.ndarray, repair: bool, source: str) -> np.ndarray:
    """Decode's end for a map the one scan found fault with: ``v`` decoded, its texels
    ``left`` (HxW) still unnormalised and the rest unit length. Invalid texels are refused
    or, with ``repair``, NaN ones become U before ``left`` is normalised."""
    bad = invalid_texels(v)
    if np.any(bad):
        if not repair:
            raise InputError(f"{source}: {_describe_invalid(bad)}; pass --repair to fix them")
        nan = ~np.all(np.isfinite(v), axis=-1)
        v[nan] = FLAT
    v[left] = normalize(v[left])
    return to_hemisphere(v, copy=False) if repair else v


def _decode_3(pixels: np.ndarray, v: np.ndarray, convention: Convention, encoding: Encoding,
              repair: bool, source: str) -> np.ndarray:
    """Decode of C-contiguous float32 pixels with X, Y, Z into ``v`` (HxWx3, may be
    ``pixels``): one compiled pass over the map (:mod:`facerig.maps.decode_kernel`), the
    numpy sequence's results bit for bit, instead of seven; only the texels it leaves
    unnormalised are worked on again."""
    from facerig.maps.decode_kernel import decode_pass

    invalid, left = decode_pass(pixels, v, encoding == "encoded", convention == "dx")
    if left:
        squared = dot(v, v)
        unnormalised = ~(np.isfinite(squared) & (v[..., 2] > 0) & (squared != 0))
        if not invalid:  # only zero lengths: divided by, as the numpy sequence does
            v[unnormalised] /= np.sqrt(squared[unnormalised])[..., None]
        else:
            return _refuse_or_repair(v, unnormalised, repair, source)
    return to_hemisphere(v, copy=False) if repair else v


def encode(
    n: np.ndarray, *, convention: Convention = "gl", encoding: Encoding = "encoded"
) -> np.ndarray:
    """Turn unit OpenGL normals into the values a file holds (float32, 0..1 when encoded)."""
    _check_choice("encoding", encoding, ENCODINGS)
    v = to_convention(np.asarray(n, dtype=np.float32), convention)
    return v * 0.5 + 0.5 if encoding == "encoded" else v


def slopes(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The height-field slopes ``(h_u, h_v)`` a normal map stands for."""
    return -n[..., 0] / n[..., 2], -n[..., 1] / n[..., 2]


def from_slopes(h_u: np.ndarray, h_v: np.ndarray) -> np.ndarray:
    """The unit normal of a height field with slopes ``(h_u, h_v)``."""
    h_u = np.asarray(h_u, dtype=np.float32)
    h_v = np.asarray(h_v, dtype=np.float32)
    return normalize(np.stack([-h_u, -h_v, np.ones_like(h_u)], axis=-1))


def from_heights(height: np.ndarray, region: np.ndarray | None = None) -> np.ndarray:
    """Unit OpenGL normals of a height field (HxW, UV units) spread over the whole 0..1 map.

    ``region`` (HxW, > 0 inside) keeps the map exactly flat wherever it is 0, at any size.
    """
    rows, cols = height.shape
    h_u = np.gradient(height, 1.0 / cols, axis=1)
    h_v = -np.gradient(height, 1.0 / rows, axis=0)  # v grows towards row 0
    if region is not None:
        inside = region > 0
        h_u, h_v = h_u * inside, h_v * inside
    return from_slopes(h_u, h_v)


def weighted(n: np.ndarray, weight: float | np.ndarray) -> np.ndarray:
    """Scale the height a normal map stands for by ``weight`` (a scalar or an HxW map).

    Weight 1 returns the layer, weight 0 the flat normal U; negative weights invert it.
    """
    w = np.asarray(weight, dtype=np.float32)
    if w.ndim == 0 and w == 1.0:
        return n
    w3 = w[..., None] if w.ndim else w
    # normalize(-w h_u, -w h_v, 1) == normalize(w x, w y, z) for z > 0.
    out = np.empty(np.broadcast_shapes(n.shape, np.shape(w3)), dtype=np.float32)
    np.multiply(n[..., :2], w3, out=out[..., :2])
    out[..., 2] = n[..., 2]
    return normalize(out)
