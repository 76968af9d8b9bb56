"""One frame's maps from a :class:`~facerig.engine.stack.LayerStack` and the layers' weights.

Normals: the rig's method over the stack, each layer over the composite beneath it, scaled
by its weight times its mask (:func:`facerig.maps.blend.blend_stack` is the reference).
Colour (albedo in linear light, roughness, cavity): each layer's map applied by its mode
under the same mask and weight. A layer whose weight is 0 is skipped, and no layer touches
a texel outside its region. A method whose record in :data:`facerig.maps.blend.METHODS`
holds a kernel code runs in one fused, tiled, parallel kernel (:mod:`facerig.engine.kernels`);
the others (those that round encoded values) run the reference maths on each layer's box.
Every colour mode runs in the fused colour kernel (:mod:`facerig.engine.colour_kernel`);
:func:`reference_colour` is the same maths in numpy on each layer's box.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from facerig.errors import InputError
from facerig.maps.blend import METHODS, blend
from facerig.maps.modes import MODES, apply_mode
from facerig.engine.layers import StackLayer
from facerig.engine.stack import LayerStack

__all__ = ["composite", "Compositor", "active_layers"]

Active = list[tuple[StackLayer, float]]


def active_layers(stack: LayerStack, weights: Mapping[str, float]) -> Active:
    """The layers a frame changes anything with: ``(layer, weight)`` in stack order, those
    with weight 0 or an empty mask left out. Names that are no layer of the rig are refused."""
    names = {layer.name for layer in stack.layers}
    unknown = [name for name in weights if name not in names]
    if unknown:
        raise InputError(f"weight for {unknown[0]!r}, which is no layer of {stack.source}; "
                         f"layers: {', '.join(layer.name for layer in stack.layers) or '(none)'}")
    active = []
    for layer in stack.layers:
        weight = float(weights.get(layer.name, 0.0))
        if not math.isfinite(weight):
            raise InputError(f"layer {layer.name!r} weight is {weight}; expected a finite number")
        if weight != 0 and not layer.region.empty:
            active.append((layer, weight))
    return active


def fused_normals(stack: LayerStack, active: Active) -> np.ndarray:
    """The normals by the fused kernel (the stack's method must have a kernel code)."""
    from facerig.engine.kernels import fused_normals as kernel

    packed = stack.packed
    base = np.ascontiguousarray(stack.base["normal"])
    out = np.empty_like(base)  # the kernel writes every texel: the base's, or the composite
    kernel(out, base, METHODS[stack.method].kernel, *packed.schedule(active), packed.planes,
           packed.offsets, *packed.masks)
    return out


def reference_normals(stack: LayerStack, active: Active) -> np.ndarray:
    """The fold on each layer's box alone: :func:`~facerig.maps.blend.blend` there."""
    out = np.array(stack.base["normal"], copy=True)
    for layer, weight in active:
        box = layer.region.rows, layer.region.cols
        out[box] = blend(out[box], layer.maps["normal"], stack.method, weight=weight,
                         mask=layer.region.mask())
    return out


def fused_colour(stack: LayerStack, kind: str, active: Active) -> np.ndarray:
    """The ``kind`` channel by the fused colour kernel (see :func:`reference_colour`)."""
    from facerig.engine.colour_kernel import fused_colour as kernel

    packed = stack.packed
    base = np.ascontiguousarray(stack.base[kind], dtype=np.float32)
    for layer, _ in active:
        if kind in layer.maps and layer.maps[kind].shape[2:] != base.shape[2:]:
            raise InputError(f"layer {layer.name!r} {kind} map has shape "
                             f"{layer.maps[kind].shape} but the base's is {base.shape}")
    modes = np.array([MODES.lookup(layer.mode(kind)).kernel if kind in layer.maps
                      else -1 for layer in stack.layers], dtype=np.int64)
    values, offsets = packed.colour_maps(kind)
    out = np.empty_like(base)  # the kernel writes every texel: the base's, or the composite
    schedule = packed.schedule([(layer, weight) for layer, weight in active
                                if kind in layer.maps])
    height, width = stack.shape
    kernel(out.reshape(-1), base.reshape(-1), height, width, math.prod(base.shape[2:]),
           *schedule, modes, values, offsets, *packed.masks)
    return out


def reference_colour(stack: LayerStack, kind: str, active: Active) -> np.ndarray:
    """The ``kind`` channel (albedo, roughness, cavity): each layer's map by its mode, at
    its weight times its mask, on its box; layers without a ``kind`` map change nothing."""
    out = np.array(stack.base[kind], copy=True)
    for layer, weight in active:
        if kind not in layer.maps:
            continue
        region = layer.region
        mask = region.mask()
        w = np.float32(weight) if mask is None else mask * np.float32(weight)
        if out.ndim == 3 and mask is not None:
            w = w[..., None]
        box = region.rows, region.cols
        out[box] = apply_mode(layer.mode(kind), out[box], layer.maps[kind], w)
    return out


def composite(stack: LayerStack, weights: Mapping[str, float], *,
              channels: Sequence[str] | None = None) -> dict[str, np.ndarray]:
    """One frame's maps: ``{channel: array}`` for ``channels`` (default: all the stack holds).

    ``weights`` maps layer names to weights (a layer not named weighs 0). ``normal`` is
    float32 HxWx3 unit OpenGL normals, ``albedo`` float32 HxWx3 linear light,
    ``roughness`` and ``cavity`` float32 HxW data.
    """
    kinds = stack.check_channels(channels)
    active = active_layers(stack, weights)
    out = {}
    for kind in kinds:
        if kind != "normal":
            out[kind] = fused_colour(stack, kind, active)
        elif METHODS[stack.method].kernel is not None:
            out[kind] = fused_normals(stack, active)
        else:
            out[kind] = reference_normals(stack, active)
    return out


class Compositor:
    """Frames of one stack in turn: a frame whose weights equal the previous frame's is the
    previous frame itself. Its arrays are read-only, as they may be handed out again."""

    def __init__(self, stack: LayerStack, *, channels: Sequence[str] | None = None):
        self.stack = stack
        self.channels = stack.check_channels(channels)
        self._last: tuple[dict[str, float], dict[str, np.ndarray]] | None = None

    def __call__(self, weights: Mapping[str, float]) -> dict[str, np.ndarray]:
        """The frame for ``weights`` (see :func:`composite`)."""
        key = {layer.name: float(weights.get(layer.name, 0.0)) for layer in self.stack.layers}
        if self._last is not None and self._last[0] == key and set(weights) <= set(key):
            return dict(self._last[1])
        frame = composite(self.stack, weights, channels=self.channels)
        for array in frame.values():
            array.flags.writeable = False
        self._last = (key, frame)
        return dict(frame)
