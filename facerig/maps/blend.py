"""Normal-map blend methods: one registry, one dispatcher, and the stack fold.

Every method takes ``b`` (the composite beneath) and ``a`` (the layer), both decoded unit
OpenGL normals of shape HxWx3, and returns the combined unit normals. The first line of
each docstring names the method's source; ``facerig methods`` prints it.

References
----------
"Combining normal maps" (``reference/combining-normal-maps.txt``): the test maps, the
averaging, overlay, mixing and adding methods it reviews, and compounding ``b + a - U``.
McKinley, M., "Maya Studio Projects: Game Environments and Props"; Gahan, A., "Game Art
Complete": the Photoshop mixing and overlay methods.
Barré-Brisebois, C. and Hill, S. (2012) "Blending in Detail", for whiteout, UDN,
partial derivative and reoriented normal mapping (RNM).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from facerig.errors import InputError
from facerig.maps.normals import dot, encode, normalize, slopes, to_hemisphere, weighted

__all__ = ["METHODS", "ALIASES", "method_names", "describe", "resolve", "blend", "blend_stack"]

BlendFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _stack3(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    return np.stack([x, y, z], axis=-1)


def average(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Tan; Aiad: Maya plusMinusAverage of the bump2d outputs, normalize(b + a).

    Mutes both maps towards each other; a flat layer halves the base's tilt.
    """
    return normalize(b + a)


def overlay(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Gahan, Game Art Complete: Photoshop overlay of the encoded maps.

    X and Y come out roughly right, but Z saturates to 1: depth is lost.
    """
    eb, ea = encode(b), encode(a)
    mixed = np.where(eb < 0.5, 2.0 * eb * ea, 1.0 - 2.0 * (1.0 - eb) * (1.0 - ea))
    return normalize(mixed * 2.0 - 1.0)


_PHOTOSHOP_FLAT = np.array([128.0, 128.0, 255.0], dtype=np.float32)


def photoshop(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """McKinley; Green: Photoshop "mixing", 8-bit B + A - (128, 128, 255) clamped to 0..255.

    Compounding done on encoded 8-bit values: the clamp loses the strongest tilts.
    """
    b8 = np.rint(b * 127.5 + 127.5)
    a8 = np.rint(a * 127.5 + 127.5)
    mixed = np.clip(b8 + a8 - _PHOTOSHOP_FLAT, 0.0, 255.0)
    return normalize(mixed / 127.5 - 1.0)


def udn(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """UDK tutorials (Barré-Brisebois & Hill's "UDN"): add, keep the base's blue.

    normalize(b.xy + a.xy, b.z); flattens the layer where the base is tilted.
    """
    return normalize(_stack3(b[..., 0] + a[..., 0], b[..., 1] + a[..., 1], b[..., 2]))


def compound(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """"Combining normal maps", the proposed solution: b - (U - a), two subtractions, decoded.

    normalize(b + a - U): the layer's difference from flat added to the base.
    """
    out = b + a
    out[..., 2] -= 1.0
    return normalize(out)


def whiteout(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Barré-Brisebois & Hill 2012 (Unity, Substance, Houdini): whiteout blend.

    normalize(b.xy + a.xy, b.z * a.z).
    """
    return normalize(_stack3(b[..., 0] + a[..., 0], b[..., 1] + a[..., 1], b[..., 2] * a[..., 2]))


def derivative(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Partial-derivative blending (Mikkelsen; Unity SRP BlendNormal): add the slopes.

    normalize(b.xy / b.z + a.xy / a.z, 1); independent of layer order.
    """
    bz = b[..., 2]
    az = a[..., 2]
    return normalize(
        _stack3(b[..., 0] / bz + a[..., 0] / az, b[..., 1] / bz + a[..., 1] / az, np.ones_like(bz))
    )


def rnm(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Barré-Brisebois & Hill 2012, reoriented normal mapping (Unreal BlendAngleCorrectedNormals).

    Rotates the layer by the shortest arc that takes U to the base normal.
    """
    t = b.copy()
    t[..., 2] += 1.0
    u = a * np.array([-1.0, -1.0, 1.0], dtype=np.float32)
    scale = dot(t, u) / t[..., 2]
    return normalize(t * scale[..., None] - u)


def surface(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The layer's height displaced along the base surface's normal (docs/conventions.md,
    "Blend methods").

    With T_u = (1, 0, h_u), T_v = (0, 1, h_v) from b's slopes and a_u, a_v from a's:
    normalize((T_u + a_u b) x (T_v + a_v b)); exact up to the base's curvature term.
    """
    h_u, h_v = slopes(b)
    a_u, a_v = slopes(a)
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    pu_x, pu_y, pu_z = 1.0 + a_u * bx, a_u * by, h_u + a_u * bz
    pv_x, pv_y, pv_z = a_v * bx, 1.0 + a_v * by, h_v + a_v * bz
    return normalize(
        _stack3(
            pu_y * pv_z - pu_z * pv_y,
            pu_z * pv_x - pu_x * pv_z,
            pu_x * pv_y - pu_y * pv_x,
        )
    )


#: Every blend method by its name, in the order the paper and docs/conventions.md list
#: them ("Blend methods").
METHODS: dict[str, BlendFunction] = {
    "average": average,
    "overlay": overlay,
    "photoshop": photoshop,
    "udn": udn,
    "compound": compound,
    "whiteout": whiteout,
    "derivative": derivative,
    "rnm": rnm,
    "surface": surface,
}

#: Other names a method is known by.
ALIASES: dict[str, str] = {"udk": "udn"}


def method_names() -> list[str]:
    """The methods' canonical names, in registry order."""
    return list(METHODS)


def describe(name: str) -> str:
    """The one-line source of a method (its docstring's first line)."""
    doc = METHODS[resolve(name)].__doc__ or ""
    return doc.strip().splitlines()[0]


def resolve(name: str) -> str:
    """The canonical name of a method or alias; the error lists every valid name."""
    key = name.strip().lower()
    key = ALIASES.get(key, key)
    if key not in METHODS:
        valid = ", ".join([*METHODS, *ALIASES])
        raise InputError(f"unknown blend method {name!r}; valid methods: {valid}")
    return key


def _check_normals(name: str, n: np.ndarray) -> None:
    if n.ndim != 3 or n.shape[2] != 3:
        raise InputError(f"{name}: expected an HxWx3 normal array, got shape {n.shape}")


def blend(
    b: np.ndarray,
    a: np.ndarray,
    method: str = "compound",
    *,
    weight: float = 1.0,
    mask: np.ndarray | None = None,
) -> np.ndarray:
    """Combine layer ``a`` over ``b`` with ``method``, the layer scaled by ``weight * mask``.

    The weight scales the layer's slopes (docs/conventions.md, "Weights"); where it is 0
    the base is returned
    unchanged, for every method, even those (average, overlay) that alter a flat layer's base.
    Where two steep tilts add up past the horizon the result is raised to it
    (:func:`~facerig.maps.normals.to_hemisphere`), so a composite is always a valid base.
    """
    function = METHODS[resolve(method)]
    b = np.asarray(b, dtype=np.float32)
    a = np.asarray(a, dtype=np.float32)
    _check_normals("base", b)
    _check_normals("layer", a)
    if a.shape != b.shape:
        raise InputError(f"layer is {a.shape[1]}x{a.shape[0]} but base is {b.shape[1]}x{b.shape[0]}")
    if mask is None:
        if weight == 0:
            return b
        return to_hemisphere(function(b, weighted(a, weight)), copy=False)
    mask = np.asarray(mask, dtype=np.float32)
    if mask.shape != b.shape[:2]:
        raise InputError(
            f"mask is {mask.shape[1]}x{mask.shape[0]} but the maps are {b.shape[1]}x{b.shape[0]}"
        )
    w = mask * np.float32(weight)
    return np.where((w != 0)[..., None], to_hemisphere(function(b, weighted(a, w)), copy=False), b)


def blend_stack(
    base: np.ndarray,
    layers: Sequence[np.ndarray],
    method: str = "compound",
    *,
    weights: Sequence[float] | None = None,
    masks: Sequence[np.ndarray | None] | None = None,
) -> np.ndarray:
    """Fold ``layers`` (coarse to fine) over ``base``: each over the composite beneath it."""
    count = len(layers)
    weights = [1.0] * count if weights is None else list(weights)
    masks = [None] * count if masks is None else list(masks)
    if len(weights) != count or len(masks) != count:
        raise InputError(
            f"{count} layer(s) but {len(weights)} weight(s) and {len(masks)} mask(s)"
        )
    out = base
    for layer, weight, mask in zip(layers, weights, masks):
        out = blend(out, layer, method, weight=weight, mask=mask)
    return out

