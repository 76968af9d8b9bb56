"""The failures the paper measures, each losing what it is said to lose."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.paper.failures import daisy_chain, encoded_subtractions, layered_texture
from facerig.maps.normals import FLAT, normalize


def test_daisy_chain_keeps_only_the_last_map(maps):
    np.testing.assert_array_equal(daisy_chain(maps.base, maps.cross), maps.cross)


def test_encoded_subtractions_lose_positive_tilts():
    flat = np.broadcast_to(FLAT, (1, 2, 3)).copy()
    layer = normalize(np.array([[[0.4, 0.0, 0.9], [-0.4, 0.0, 0.9]]]))
    out = encoded_subtractions(flat, layer)
    # the +X tilt falls in a dead region: U - A is negative and clamps to 0
    assert out[0, 0, 0] == pytest.approx(0, abs=1e-6)
    # the -X tilt survives: B - (U - A) = A for a flat base
    np.testing.assert_allclose(out[0, 1], layer[0, 1], atol=1e-6)


def test_layered_texture_reads_only_luminance():
    flat = np.broadcast_to(FLAT, (8, 8, 3)).copy()
    # two maps of one colour each: constant luminance, so the bump is flat
    tilted = np.broadcast_to(normalize(np.array([0.3, -0.2, 0.9])), (8, 8, 3)).copy()
    np.testing.assert_allclose(layered_texture(flat, tilted), flat, atol=1e-6)
    # brighter towards +u (column) -> a height rising to the right -> normal leans to -X
    ramp = flat.copy()
    ramp[..., 0] = np.linspace(-0.5, 0.5, 8)[None, :]
    out = layered_texture(flat, normalize(ramp))
    assert (out[:, 2:-2, 0] < 0).all() and np.allclose(out[:, 2:-2, 1], 0, atol=1e-6)
