"""Base detail that survives the methods that should keep it: pores under a broad
wrinkle, freckles under a multiply crease."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.engine import LayerStack, composite
from facerig.engine.detail import contrast_kept, detail_kept
from facerig.maps.colour import linear_to_srgb
from facerig.maps.modes import mode_stack
from facerig.maps.normals import from_heights


# --- base detail ----------------------------------------------------------------------------

def detail_scene(size: int = 192):
    """A base of pores, a broad wrinkle layer, a mask that is 1 over the middle."""
    rng = np.random.default_rng(5)
    pores = rng.normal(0, 1, (size, size))
    from scipy.ndimage import gaussian_filter
    pores = gaussian_filter(pores, 0.8) * 0.004
    v, u = np.mgrid[0:size, 0:size] / size
    wrinkle = 0.02 * np.sin(2 * np.pi * 3 * v) * np.exp(-((u - 0.5) ** 2) / 0.08)
    mask = np.zeros((size, size), np.float32)
    mask[32:-32, 32:-32] = 1.0
    region = np.zeros((size, size), bool)
    region[40:-40, 40:-40] = True
    return from_heights(pores), from_heights(wrinkle), mask, region, rng


@pytest.mark.parametrize("method", ["compound", "rnm", "surface"])
def test_base_detail_survives(method):
    base, layer, mask, region, _ = detail_scene()
    stack = LayerStack.from_maps(base, [layer], method=method, masks=[mask])
    out = composite(stack, {"1": 1.0})["normal"]
    assert not np.allclose(out[region], base[region], atol=1e-3)  # the wrinkle is there
    assert detail_kept(out[..., :2], base[..., :2], region) >= 0.95


def test_freckles_keep_their_contrast_under_a_multiply_crease():
    base, _, mask, region, rng = detail_scene()
    skin = np.clip(0.6 + 0.15 * (rng.random((*mask.shape, 1)) > 0.97), 0, 1) * [1.0, 0.8, 0.7]
    v = np.mgrid[0:mask.shape[0], 0:mask.shape[1]][0] / mask.shape[0]
    crease = np.repeat((1.0 - 0.3 * np.sin(np.pi * v) ** 2)[..., None], 3, -1).astype(np.float32)
    out = mode_stack(skin.astype(np.float32), [crease], ["multiply"], weights=[1.0],
                     masks=[mask])
    assert detail_kept(out, skin, region) >= 0.99
    assert contrast_kept(out, skin, region) == pytest.approx(1.0, abs=1e-3)
    assert linear_to_srgb(out).max() <= 1.0
