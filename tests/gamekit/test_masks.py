"""Masks packed four to an RGBA texture and the manifest: unpacking a prepared texture
with its manifest entry gives each layer's mask exactly, and any codes survive a pack."""

from __future__ import annotations

import json

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from facerig.gamekit.masks import unpack_mask
from facerig.gamekit.texture import quantise
from facerig.io.images import read_image
from facerig.io.mapfiles import read_mask
from facerig.rig import load_rig


def test_unpacking_the_masks_with_the_manifest_gives_each_mask_exactly(prepared):
    plan, out = prepared
    data = json.loads((out / "tiny_masks.json").read_text())
    rig = load_rig(plan.config.rig)
    for layer in rig.layers:
        entry = data["layers"][layer.name]
        unpacked = unpack_mask(read_image(out / entry["file"]), entry)
        original = read_mask(layer.mask.file.path, layer.mask.channel)
        assert np.array_equal(np.rint(unpacked * 255), np.rint(original * 255)), layer.name
    assert data["layers"]["brow_R"]["group"] == "brow"
    assert data["textures"]["masks1"]["channels"] == {"R": "brow_L", "G": "brow_R",
                                                      "B": "cheek_L", "A": "cheek_R"}


@given(st.lists(hnp.arrays(np.uint8, (8, 8)), min_size=1, max_size=4))
def test_packed_masks_unpack_to_their_codes(codes):
    from facerig.gamekit.masks import manifest, pack_masks

    names = [f"layer{i}" for i in range(len(codes))]
    packed = quantise(pack_masks([c / np.float32(255) for c in codes]), 8)
    entries = manifest({"t": names}, {"t": "t.png"}, {"g": names}, size=8, bits=8)["layers"]
    for name, code in zip(names, codes):
        assert np.array_equal(np.rint(unpack_mask(packed, entries[name]) * 255), code)
