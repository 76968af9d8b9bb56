"""Normal-map blend methods: one registry, one dispatcher, and the stack fold.

Every method takes ``b`` (the composite beneath) and ``a`` (the layer), both decoded unit
OpenGL normals of shape HxWx3, and returns the combined unit normals. The first line of
each docstring names the method's source; ``facerig methods`` prints it. :data:`METHODS`
holds one :class:`BlendMethod` per method: the numpy function beside the fused kernel's
code and the shader body, the one list every stage reads.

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
from dataclasses import KW_ONLY, dataclass

import numpy as np

from facerig.errors import InputError
from facerig.maps.normals import dot, encode, normalize, slopes, to_hemisphere, weighted
from facerig.maps.registry import Registry, form

__all__ = ["BlendMethod", "METHODS", "ALIASES", "method_names", "describe", "resolve", "blend",
           "blend_stack"]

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
    """The layer's height displaced along the base surface's normal (docs/conventions.md).

    As its "Blend methods" writes it: with T_u = (1, 0, h_u), T_v = (0, 1, h_v) from b's
    slopes and a_u, a_v from a's: normalize((T_u + a_u b) x (T_v + a_v b)); exact up to
    the base's curvature term.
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


@dataclass(frozen=True)
class BlendMethod:
    """One blend method in every form the stages read (a form it lacks is None).

    ``function`` is the numpy reference, the first line of its docstring the method's
    source; ``kernel`` the code :func:`facerig.engine.kernels.fused_normals` runs it by
    (None: the engine runs the reference); ``shader`` its body as a GLSL function of
    ``(vec3 b, vec3 a)``, in the subset HLSL shares once ``vec`` is spelt ``float``
    (:mod:`facerig.gamekit.shader`).
    """

    name: str
    function: BlendFunction = form()
    _: KW_ONLY
    aliases: tuple[str, ...] = ()
    kernel: int | None = form(default=None)
    shader: str | None = form(default=None)

    @property
    def source(self) -> str:
        """Who uses the method, or where it comes from: its docstring's first line."""
        return (self.function.__doc__ or "").strip().splitlines()[0]


#: Every blend method by its name, in the order the paper and docs/conventions.md list them.
METHODS: Registry[BlendMethod] = Registry("blend method", "methods", [
    BlendMethod("average", average, kernel=0, shader="return normalize(b + a);"),
    BlendMethod("overlay", overlay, shader=(
        "vec3 eb = b * 0.5 + 0.5; vec3 ea = a * 0.5 + 0.5;\n"
        "    vec3 lo = 2.0 * eb * ea; vec3 hi = 1.0 - 2.0 * (1.0 - eb) * (1.0 - ea);\n"
        "    return normalize((lo + step(0.5, eb) * (hi - lo)) * 2.0 - 1.0);")),
    BlendMethod("photoshop", photoshop, shader=(
        "vec3 b8 = floor(b * 127.5 + 128.0); vec3 a8 = floor(a * 127.5 + 128.0);\n"
        "    vec3 m = clamp(b8 + a8 - vec3(128.0, 128.0, 255.0), 0.0, 255.0);\n"
        "    return normalize(m / 127.5 - 1.0);")),
    BlendMethod("udn", udn, aliases=("udk",), kernel=1,
                shader="return normalize(vec3(b.xy + a.xy, b.z));"),
    BlendMethod("compound", compound, kernel=2,
                shader="return normalize(b + a - vec3(0.0, 0.0, 1.0));"),
    BlendMethod("whiteout", whiteout, kernel=3,
                shader="return normalize(vec3(b.xy + a.xy, b.z * a.z));"),
    BlendMethod("derivative", derivative, kernel=4,
                shader="return normalize(vec3(b.xy / b.z + a.xy / a.z, 1.0));"),
    BlendMethod("rnm", rnm, kernel=5, shader=(
        "vec3 t = b + vec3(0.0, 0.0, 1.0); vec3 u = a * vec3(-1.0, -1.0, 1.0);\n"
        "    return normalize(t * (dot(t, u) / t.z) - u);")),
    BlendMethod("surface", surface, kernel=6, shader=(
        "vec2 hb = -b.xy / b.z; vec2 ha = -a.xy / a.z;\n"
        "    vec3 pu = vec3(1.0 + ha.x * b.x, ha.x * b.y, hb.x + ha.x * b.z);\n"
        "    vec3 pv = vec3(ha.y * b.x, 1.0 + ha.y * b.y, hb.y + ha.y * b.z);\n"
        "    return normalize(cross(pu, pv));")),
])

#: Other names a method is known by, each to its canonical name.
ALIASES: dict[str, str] = METHODS.aliases


def method_names() -> list[str]:
    """The methods' canonical names, in registry order."""
    return list(METHODS)


def describe(name: str) -> str:
    """The one-line source of a method (its docstring's first line)."""
    return METHODS.lookup(name).source


def resolve(name: str) -> str:
    """The canonical name of a method or alias; the error lists every valid name."""
    return METHODS.resolve(name)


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
    function = METHODS.lookup(method).function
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
    if not w.any():  # 0 everywhere: the base, as the np.where below would give it
        return b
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

