"""The frame engine's composite: equal to the reference folds (blend_stack, mode_stack) for
every method and mode, the fused kernel equal to the numpy path, texels outside the
regions untouched, colour channels of rigs loaded from real files, frames reused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.engine import Compositor, LayerStack, composite
from facerig.engine.composite import (active_layers, fused_colour, fused_normals,
                                      reference_colour, reference_normals)
from facerig.engine.regions import TILE
from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.io.mapfiles import read_mask
from facerig.maps.blend import METHODS, blend_stack, method_names
from facerig.maps.modes import MODES, mode_stack
from facerig.rig import load_rig

from support.engine import RIG, boxed_mask, colour_stack, tilted


@settings(max_examples=60, deadline=None)
@given(method=st.sampled_from(method_names()), seed=st.integers(0, 2**32 - 1),
       height=st.integers(1, 2 * TILE + 9), width=st.integers(1, 2 * TILE + 9),
       count=st.integers(0, 4), levels=st.sampled_from([255, 65535, 0]))
def test_composite_equals_the_reference_fold(method, seed, height, width, count, levels):
    rng = np.random.default_rng(seed)
    shape = (height, width)
    base = tilted(rng, shape, 1.2)
    layers = [tilted(rng, shape, 1.5) for _ in range(count)]
    masks = []
    for _ in range(count):
        kind = rng.integers(3)
        if kind == 0:
            masks.append(None)
        elif levels:
            masks.append(boxed_mask(rng, shape, levels))
        else:  # any float32 value: held as float32
            masks.append(boxed_mask(rng, shape, 255) * rng.random(shape).astype(np.float32))
    weights = [float(w) for w in rng.choice([0.0, 1.0, 0.3, -0.7, 1.4], count)]
    stack = LayerStack.from_maps(base, layers, method=method, masks=masks)
    got = composite(stack, {layer.name: w for layer, w in zip(stack.layers, weights)})
    expected = blend_stack(base, layers, method, weights=weights, masks=masks)
    assert got["normal"].dtype == np.float32 and got["normal"].shape == (*shape, 3)
    np.testing.assert_allclose(got["normal"], expected, atol=1e-5, rtol=0)
    # texels no layer reaches are the base's, bit for bit
    reached = np.zeros(shape, dtype=bool)
    for mask, weight in zip(masks, weights):
        if weight != 0:
            reached |= True if mask is None else mask > 0
    np.testing.assert_array_equal(got["normal"][~reached], base[~reached])


@settings(max_examples=30, deadline=None)
@given(method=st.sampled_from(METHODS.having("kernel")), seed=st.integers(0, 2**32 - 1))
def test_fused_kernel_equals_the_numpy_path(method, seed):
    rng = np.random.default_rng(seed)
    shape = (int(rng.integers(1, 3 * TILE)), int(rng.integers(1, 3 * TILE)))
    layers = [tilted(rng, shape, 2.0) for _ in range(3)]
    masks = [boxed_mask(rng, shape, 255), None, boxed_mask(rng, shape, 65535)]
    stack = LayerStack.from_maps(tilted(rng, shape, 2.0), layers, method=method, masks=masks)
    active = active_layers(stack, {"1": 0.8, "2": float(rng.uniform(-1, 1)), "3": 1.0})
    np.testing.assert_allclose(fused_normals(stack, active), reference_normals(stack, active),
                               atol=1e-5, rtol=0)


def test_steep_tilts_are_laid_on_the_horizon_by_both_paths():
    # two tilts of 80 degrees the same way: compound's z goes below 0 and is floored
    tilt = np.array([np.sin(1.4), 0.0, np.cos(1.4)], dtype=np.float32)
    base = np.broadcast_to(tilt, (3, 70, 3)).copy()
    stack = LayerStack.from_maps(base, [base], method="compound")
    fused = composite(stack, {"1": 1.0})["normal"]
    expected = blend_stack(base, [base], "compound")
    np.testing.assert_allclose(fused, expected, atol=1e-6)
    assert np.allclose(fused[..., 2], 1e-3) and np.allclose(np.linalg.norm(fused, axis=-1), 1)


def test_hand_computed_compound_and_untouched_outside():
    base = np.zeros((4, 5, 3), dtype=np.float32)
    base[..., 2] = 1.0
    layer = np.broadcast_to(np.array([0.6, 0.0, 0.8], np.float32), (4, 5, 3))
    mask = np.zeros((4, 5), dtype=np.float32)
    mask[1, 2] = 1.0
    stack = LayerStack.from_maps(base, [layer], method="compound", masks=[mask])
    out = composite(stack, {"1": 1.0})["normal"]
    # compound over U is the layer itself: U + a - U = a
    np.testing.assert_allclose(out[1, 2], [0.6, 0.0, 0.8], atol=1e-6)
    outside = np.ones((4, 5), bool)
    outside[1, 2] = False
    np.testing.assert_array_equal(out[outside], base[outside])
    assert stack.layers[0].region.shape == (1, 1)  # the layer holds one texel
    # weight 0 is the base exactly, and no layer is active
    np.testing.assert_array_equal(composite(stack, {"1": 0.0})["normal"], base)
    assert active_layers(stack, {}) == []


def test_bad_weights_are_refused():
    base = np.zeros((2, 2, 3), np.float32)
    base[..., 2] = 1
    stack = LayerStack.from_maps(base, [base], method="rnm", names=["furrow"])
    with pytest.raises(InputError, match="'furow', which is no layer.*layers: furrow"):
        composite(stack, {"furow": 1.0})
    with pytest.raises(InputError, match="layer 'furrow' weight is nan"):
        composite(stack, {"furrow": float("nan")})
    with pytest.raises(InputError, match="the base has no albedo map"):
        composite(stack, {}, channels=["albedo"])


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), height=st.integers(1, 2 * TILE + 9),
       width=st.integers(1, 2 * TILE + 9), count=st.integers(0, 4),
       kind=st.sampled_from(["albedo", "cavity"]), levels=st.sampled_from([255, 65535, 0]),
       modes=st.lists(st.sampled_from(list(MODES)), min_size=4, max_size=4))
def test_fused_colour_equals_the_mode_fold(seed, height, width, count, kind, levels, modes):
    rng = np.random.default_rng(seed)
    shape = (height, width, 3) if kind == "albedo" else (height, width)
    base = rng.uniform(0, 1, shape).astype(np.float32)
    maps = [rng.uniform(0, 1.5, shape).astype(np.float32) if rng.random() < 0.85 else None
            for _ in range(count)]
    masks = []
    for _ in range(count):
        if rng.random() < 0.3:
            masks.append(None)
        elif levels:  # held as uint8 or uint16 codes
            masks.append(boxed_mask(rng, (height, width), levels))
        else:  # any float32 value: held as float32
            masks.append(boxed_mask(rng, (height, width), 255)
                         * rng.random((height, width), dtype=np.float32))
    weights = [float(w) for w in rng.choice([0.0, 1.0, 0.3, -0.7, 1.4], count)]
    modes = modes[:count]
    stack = colour_stack(base, kind, maps, modes, masks)
    frame = {layer.name: w for layer, w in zip(stack.layers, weights)}
    got = composite(stack, frame, channels=[kind])[kind]
    assert got.dtype == np.float32 and got.shape == shape
    used = [i for i in range(count) if maps[i] is not None]  # a layer without one: no change
    expected = mode_stack(base, [maps[i] for i in used], [modes[i] for i in used],
                          weights=[weights[i] for i in used], masks=[masks[i] for i in used])
    np.testing.assert_allclose(got, expected, atol=1e-6, rtol=0)
    active = active_layers(stack, frame)
    np.testing.assert_array_equal(fused_colour(stack, kind, active),
                                  reference_colour(stack, kind, active))
    # texels no layer reaches are the base's, bit for bit
    reached = np.zeros((height, width), dtype=bool)
    for i in used:
        if weights[i] != 0:
            reached |= True if masks[i] is None else masks[i] > 0
    np.testing.assert_array_equal(got[~reached], base[~reached])


@pytest.mark.parametrize("mode", list(MODES))
def test_colour_equals_the_mode_fold(rig_folder: Path, mode: str):
    (rig_folder / "rig.yaml").write_text(RIG.format(method="overlay", mode=mode))
    rig = load_rig(rig_folder / "rig.yaml")
    frame = composite(LayerStack.from_rig(rig, channels=["cavity"]), {"raise": 1.0,
                                                                       "furrow": 0.4})
    assert list(frame) == ["normal", "cavity"]
    expected = mode_stack(read_image(rig_folder / "cavity.png")[..., 0],
                          [read_image(rig_folder / "furrow_cavity.png")[..., 0]], [mode],
                          weights=[0.4], masks=[read_mask(rig_folder / "masks.png", "B")])
    assert frame["cavity"].dtype == np.float32 and frame["cavity"].shape == (70, 90)
    np.testing.assert_allclose(frame["cavity"], expected, atol=1e-6)


def test_compositor_reuses_a_frame_with_equal_weights(rig_folder: Path):
    (rig_folder / "rig.yaml").write_text(RIG.format(method="compound", mode="add"))
    frames = Compositor(LayerStack.from_rig(load_rig(rig_folder / "rig.yaml")))
    first = frames({"raise": 0.5})
    again = frames({"raise": 0.5, "furrow": 0.0})
    assert all(again[kind] is first[kind] for kind in first)
    assert not first["normal"].flags.writeable
    other = frames({"raise": 0.6})
    assert not np.array_equal(other["normal"], first["normal"])
