"""How a layer's colour, roughness or cavity map applies over what lies beneath it.

Each mode is ``mode(base, layer, w) -> result``: arrays of one shape (HxW or HxWxC, linear
values), ``w`` the layer's weight times its mask (broadcast against them). Weight 0
returns the base exactly and weight 1 the full effect, for every mode (docs/conventions.md,
"Colour modes and linear light"). A multiply map is white where it changes nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import KW_ONLY, dataclass

import numpy as np

from facerig.errors import InputError
from facerig.maps.registry import Registry, form

__all__ = ["ColourMode", "MODES", "DEFAULT_MODE", "apply_mode", "mode_stack"]

ModeFunction = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def multiply(base: np.ndarray, layer: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Darken by the layer: ``base * (1 + w (layer - 1))``; white changes nothing."""
    return base * (1.0 + w * (layer - 1.0))


def lerp(base: np.ndarray, layer: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Replace by the layer: ``base + w (layer - base)``."""
    return base + w * (layer - base)


def add(base: np.ndarray, layer: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Add the layer: ``base + w layer``; black changes nothing."""
    return base + w * layer


def overlay(base: np.ndarray, layer: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Photoshop overlay of the layer, faded by ``w``; mid grey (0.5) changes nothing."""
    mixed = np.where(base < 0.5, 2.0 * base * layer, 1.0 - 2.0 * (1.0 - base) * (1.0 - layer))
    return base + w * (mixed - base)


@dataclass(frozen=True)
class ColourMode:
    """One colour mode in every form the stages read (each mode has every form).

    ``function`` is the numpy reference; ``kernel`` the code
    :func:`facerig.engine.colour_kernel.fused_colour` runs it by (it runs every mode);
    ``shader`` the new value as a GLSL (and HLSL) expression of ``c`` (beneath), ``w``
    (weight times mask) and ``{l}`` (the layer's value, filled in by
    :mod:`facerig.gamekit.shader`).
    """

    name: str
    function: ModeFunction = form()
    _: KW_ONLY
    aliases: tuple[str, ...] = ()
    kernel: int = form()
    shader: str = form()


#: Every mode by name; a layer that names none multiplies.
MODES: Registry[ColourMode] = Registry("layer mode", "modes", [
    ColourMode("multiply", multiply, kernel=0, shader="c * (1.0 + w * ({l} - 1.0))"),
    ColourMode("lerp", lerp, kernel=1, shader="c + w * ({l} - c)"),
    ColourMode("overlay", overlay, kernel=2, shader=(
        "c + w * (2.0 * c * {l} + step(0.5, c) * (1.0 - 2.0 * (1.0 - c) * (1.0 - {l})"
        " - 2.0 * c * {l}) - c)")),
    ColourMode("add", add, kernel=3, shader="c + w * {l}"),
])
DEFAULT_MODE = "multiply"


def apply_mode(mode: str, base: np.ndarray, layer: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``base`` with ``layer`` applied by ``mode`` at weight ``w`` (float32 out)."""
    return MODES.lookup(mode).function(base, layer, w).astype(np.float32, copy=False)


def mode_stack(
    base: np.ndarray,
    layers: Sequence[np.ndarray],
    modes: Sequence[str],
    *,
    weights: Sequence[float],
    masks: Sequence[np.ndarray | None],
) -> np.ndarray:
    """Fold colour ``layers`` over ``base`` in order, each by its mode at its weight times
    its mask (HxW or None), over the whole map: the reference the engine is held to."""
    if not len(layers) == len(modes) == len(weights) == len(masks):
        raise InputError(f"{len(layers)} layer(s) but {len(modes)} mode(s), {len(weights)} "
                         f"weight(s) and {len(masks)} mask(s)")
    out = np.asarray(base, dtype=np.float32)
    for layer, mode, weight, mask in zip(layers, modes, weights, masks):
        w = np.float32(weight) if mask is None else np.asarray(mask, np.float32) * np.float32(weight)
        if out.ndim == 3 and np.ndim(w) == 2:
            w = w[..., None]
        out = apply_mode(mode, out, layer, w)
    return out
