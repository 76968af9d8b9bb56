"""The group's node program, run node by node, composites as the engine does: each
method over masked, weighted layers (weight 0 and the horizon rule included), either
green convention, and colour in every mode."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.blender.material import GroupLayer, GroupPlan, group_program
from facerig.engine import LayerStack, composite
from facerig.maps.blend import METHODS
from facerig.maps.modes import MODES
from facerig.maps.normals import Z_FLOOR, decode, encode

from support.engine import boxed_mask, tilted
from support.nodeprogram import run_program

SHAPE = (29, 31)
MODE_LIST = list(MODES)


def _images(rng: np.random.Generator, convention: str) -> tuple[list[np.ndarray], dict]:
    """Encoded normal maps (steep, so that compound dips below the horizon), RGBA masks, albedo."""
    normals = [encode(tilted(rng, SHAPE, spread), convention=convention)
               for spread in (1.0, 3.0, 3.0, 2.0)]
    masks = np.stack([boxed_mask(rng, SHAPE, 255) for _ in range(4)], axis=-1)
    albedo = [rng.random((*SHAPE, 3), np.float32) for _ in range(4)]
    return [*normals, masks, *albedo], {"normals": normals, "masks": masks, "albedo": albedo}


@pytest.mark.parametrize("method", list(METHODS))
@pytest.mark.parametrize("convention", ["gl", "dx"])
def test_the_group_composites_as_the_engine(method: str, convention: str) -> None:
    rng = np.random.default_rng(len(method))
    images, maps = _images(rng, convention)
    layers = (GroupLayer("a", 1, (4, 3), {"albedo": (6, MODE_LIST[0])}),
              GroupLayer("b", 2, None, {"albedo": (7, MODE_LIST[1])}),
              GroupLayer("c", 3, (4, 1), {"albedo": (8, MODE_LIST[2])}),
              GroupLayer("d", 1, (4, 0), {}))
    plan = GroupPlan(method, convention, {"normal": 0, "albedo": 5}, layers)
    weights = {"a": 0.9, "b": -0.7, "c": 1.0, "d": 0.0}
    values = {f"w{j}": np.full(SHAPE, weights[layer.name], np.float32)
              for j, layer in enumerate(layers)}
    for i, image in enumerate(images):
        values[f"rgb{i}"] = image[..., :3]
        values[f"alpha{i}"] = image[..., 3] if image.shape[-1] == 4 else np.ones(SHAPE, np.float32)
    out = run_program(group_program(plan), values, SHAPE)

    def mask(layer: GroupLayer) -> np.ndarray | None:
        return None if layer.mask is None else maps["masks"][..., layer.mask[1]]

    decoded = [decode(n, convention=convention) for n in maps["normals"]]
    stack = LayerStack.from_maps(
        decoded[0], [decoded[layer.normal] for layer in layers], method=method,
        masks=[mask(layer) for layer in layers], names=[layer.name for layer in layers],
        colour={"albedo": (images[5], [images[layer.colour["albedo"][0]] if layer.colour else None
                                       for layer in layers])},
        modes={"albedo": [layer.colour["albedo"][1] if layer.colour else "multiply"
                          for layer in layers]})
    engine = composite(stack, weights)
    if method == "compound":  # steep enough that the horizon rule lays some texels down
        assert np.isclose(engine["normal"][..., 2], Z_FLOOR).any()
    np.testing.assert_allclose(out["Normal"] * 2 - 1, engine["normal"], atol=1e-5, rtol=0)
    np.testing.assert_allclose(out["Albedo"], engine["albedo"], atol=1e-5, rtol=0)


def test_a_colour_map_of_one_channel_takes_its_first() -> None:
    rng = np.random.default_rng(3)
    flat = np.full((*SHAPE, 3), 0.5, np.float32)
    flat[..., 2] = 1.0
    base, layer = rng.random((*SHAPE, 3), np.float32), rng.random((*SHAPE, 3), np.float32)
    plan = GroupPlan("compound", "gl", {"normal": 0, "roughness": 1},
                     (GroupLayer("a", 0, None, {"roughness": (2, "lerp")}),))
    out = run_program(group_program(plan), {"rgb0": flat, "rgb1": base, "rgb2": layer,
                                            "w0": np.full(SHAPE, 0.25, np.float32)}, SHAPE)
    assert set(out) == {"Normal", "Roughness"}
    np.testing.assert_allclose(out["Roughness"], MODES["lerp"].function(
        base[..., 0], layer[..., 0], np.float32(0.25)), atol=1e-6)


def test_each_layer_is_a_call_of_one_small_group() -> None:
    """Blender's cost per node grows with its tree: the per-layer work is one group,
    defined once, so the rig's own tree grows by a few nodes a layer."""
    layers = tuple(GroupLayer(f"l{j}", 1 + j % 3, (4 + j, j % 4), {"albedo": (50, "overlay")})
                   for j in range(40))
    program = group_program(GroupPlan("rnm", "gl", {"normal": 0, "albedo": 49}, layers))
    assert set(program["groups"]) == {"decode", "layer rnm", "overlay albedo"}
    assert len(program["nodes"]) <= 6 * len(layers) + 10
    calls = [op for kind, op, _ in program["nodes"] if kind == "group"]
    assert calls.count("layer rnm") == calls.count("overlay albedo") == 40
    assert calls.count("decode") == 4  # each normal map once
