"""The paper's failed ways of combining normal maps, reproduced so they can be measured.

These are not blend methods (they are Maya node networks and a Photoshop-style pitfall);
the comparison report shows them beside the methods, each as what it is.
"Combining normal maps" (``reference/combining-normal-maps.txt``): section 2 (the
layeredTexture network), section 3 (daisy-chained bump2d nodes) and section 7 (the two
subtractions on encoded values, whose clamped intermediate leaves "dead" regions).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from facerig.maps.blend import overlay
from facerig.maps.normals import FLAT, encode, from_heights, normalize

__all__ = ["FAILURES", "layered_texture", "daisy_chain", "encoded_subtractions"]

# Rec. 709 luma weights: what a colour read as a bump height collapses to.
_LUMA = np.array([0.2126, 0.7152, 0.0722], dtype=np.float32)


def layered_texture(b: np.ndarray, a: np.ndarray, *, bump_depth: float = 0.05) -> np.ndarray:
    """Section 2, Telford's layeredTexture network: only the luminance reaches the bump node.

    The overlay composite of the two encoded maps is read as a height (its luma times
    ``bump_depth`` UV units) and turned into a normal by its gradient, as bump2d does.
    """
    composite = encode(overlay(b, a))
    return from_heights((composite @ _LUMA).astype(np.float64) * bump_depth)


def daisy_chain(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Section 3, bump2d nodes chained through normalCamera: only the last normal map survives."""
    return np.array(a, dtype=np.float32, copy=True)


def encoded_subtractions(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Section 7, compounding as B - (U - A) on encoded 0..1 values with each step clamped.

    The intermediate U - A is negative wherever the layer tilts towards +X or +Y, and the
    clamp to 0..1 drops those tilts: the "dead" regions.
    """
    intermediate = np.clip(encode(FLAT) - encode(a), 0.0, 1.0)
    result = np.clip(encode(b) - intermediate, 0.0, 1.0)
    return normalize(result * 2.0 - 1.0)


#: Each failure by the name the report gives it.
FAILURES: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "layeredTexture (luminance as bump)": layered_texture,
    "daisy chain (last map only)": daisy_chain,
    "encoded subtractions (clamped)": encoded_subtractions,
}
