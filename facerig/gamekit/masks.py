"""Region masks packed four to an RGBA texture, and the manifest that says where each is.

Channels are data, alpha is unassociated: a texel's R, G and B hold their masks whatever
its A holds. A texture with fewer than four masks leaves its spare channels at 0. The
manifest (JSON) lists, per texture, its file and which channel holds which layer's mask,
and per layer (those that share another's mask too) its texture, channel and group:
enough to unpack every mask exactly.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from facerig.errors import InputError
from facerig.maps.channels import CHANNEL_NAMES

__all__ = ["pack_masks", "unpack_mask", "manifest"]


def pack_masks(masks: Sequence[np.ndarray]) -> np.ndarray:
    """Up to four HxW masks (0..1) as one float32 HxWx4 texture, in R, G, B, A order."""
    if not 1 <= len(masks) <= len(CHANNEL_NAMES):
        raise InputError(f"an RGBA texture packs 1 to 4 masks, not {len(masks)}")
    shape = masks[0].shape
    for mask in masks:
        if mask.shape != shape:
            raise InputError(f"masks to pack differ in size: {mask.shape} and {shape}")
    out = np.zeros((*shape, len(CHANNEL_NAMES)), dtype=np.float32)
    for channel, mask in enumerate(masks):
        out[..., channel] = mask
    return out


def unpack_mask(texture: np.ndarray, entry: Mapping[str, object]) -> np.ndarray:
    """The mask a manifest ``layers`` entry names, from its packed texture's pixels."""
    channel = str(entry["channel"])
    if channel not in CHANNEL_NAMES:
        raise InputError(f"manifest channel {channel!r} is not one of {', '.join(CHANNEL_NAMES)}")
    return texture[..., CHANNEL_NAMES.index(channel)]


def manifest(textures: Mapping[str, Sequence[str]], files: Mapping[str, str],
             groups: Mapping[str, Sequence[str]], *, size: int, bits: int,
             shared: Mapping[str, str] | None = None) -> dict:
    """The manifest of packed ``textures`` (name -> layers) written as ``files`` (name ->
    file name), with each layer's group; a layer of ``shared`` (layer -> the packed layer
    whose mask it reads) is listed at that layer's texture and channel."""
    group_of = {layer: group for group, layers in groups.items() for layer in layers}
    place = {layer: (name, CHANNEL_NAMES[i])
             for name, layers in textures.items() for i, layer in enumerate(layers)}
    place |= {layer: place[holder] for layer, holder in (shared or {}).items()}
    return {
        "format": "facerig packed masks 1",
        "size": size,
        "bits": bits,
        "alpha": "unassociated",
        "textures": {
            name: {"file": files[name],
                   "channels": {CHANNEL_NAMES[i]: layer for i, layer in enumerate(layers)}}
            for name, layers in textures.items()
        },
        "layers": {
            layer: {"texture": name, "file": files[name], "channel": channel,
                    "group": group_of.get(layer)}
            for layer, (name, channel) in place.items()
        },
    }
