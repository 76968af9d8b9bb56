"""The frame engine: composites equal to the reference folds (blend_stack, mode_stack) for
every method and mode, the fused kernel equal to the numpy path, regions that leave
texels outside untouched, rigs loaded from real files once, frames reused, and base
detail that survives the methods that should keep it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.engine import Compositor, LayerStack, StackLayer, composite
from facerig.engine.composite import (active_layers, fused_colour, fused_normals,
                                      reference_colour, reference_normals)
from facerig.engine.detail import contrast_kept, detail_kept
from facerig.engine.regions import TILE, region_of
from facerig.errors import InputError
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, read_normals, write_normals
from facerig.maps.blend import METHODS, blend_stack, method_names
from facerig.maps.colour import linear_to_srgb, srgb_to_linear
from facerig.maps.modes import MODES, mode_stack
from facerig.maps.normals import from_heights, normalize
from facerig.rig import RigError, load_rig


def tilted(rng: np.random.Generator, shape: tuple[int, int], spread: float) -> np.ndarray:
    """Random unit normals, z well above the horizon."""
    v = np.empty((*shape, 3), dtype=np.float32)
    v[..., :2] = rng.uniform(-spread, spread, (*shape, 2))
    v[..., 2] = 1.0
    return normalize(v)


def boxed_mask(rng: np.random.Generator, shape: tuple[int, int], levels: int) -> np.ndarray:
    """A mask on the grid of ``levels`` codes (as an 8- or 16-bit file holds), non-zero in a
    random box, with zeros sprinkled inside."""
    mask = np.zeros(shape, dtype=np.float32)
    r0, c0 = rng.integers(0, shape[0]), rng.integers(0, shape[1])
    r1, c1 = rng.integers(r0, shape[0]) + 1, rng.integers(c0, shape[1]) + 1
    values = rng.integers(0, levels + 1, (r1 - r0, c1 - c0)) / np.float32(levels)
    mask[r0:r1, c0:c1] = values.astype(np.float32)
    return mask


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


def test_regions_hold_masks_exactly_and_compactly():
    rng = np.random.default_rng(4)
    shape = (150, 70)
    eight = boxed_mask(rng, shape, 255)
    sixteen = boxed_mask(rng, shape, 65535)
    floats = boxed_mask(rng, shape, 255) * rng.random(shape, dtype=np.float32)
    for mask, dtype in ((eight, np.uint8), (sixteen, np.uint16), (floats, np.float32)):
        region = region_of(mask, shape)
        assert region.codes.dtype == dtype
        rows, cols = np.nonzero(mask)
        assert (region.rows, region.cols) == (slice(rows.min(), rows.max() + 1),
                                              slice(cols.min(), cols.max() + 1))
        np.testing.assert_array_equal(region.mask(), mask[region.rows, region.cols])
        # a tile is occupied exactly when some texel of it is non-zero
        for (ty, tx), occupied in np.ndenumerate(region.tiles):
            block = mask[ty * TILE:(ty + 1) * TILE, tx * TILE:(tx + 1) * TILE]
            assert occupied == bool(np.any(block > 0))
    empty = region_of(np.zeros(shape, np.float32), shape)
    assert empty.empty and not empty.tiles.any()


def colour_stack(base: np.ndarray, kind: str, maps: list[np.ndarray | None], modes: list[str],
                 masks: list[np.ndarray | None]) -> LayerStack:
    """A compound stack with flat normals whose layers carry ``kind`` maps (None: none)."""
    flat = np.zeros((*base.shape[:2], 3), np.float32)
    flat[..., 2] = 1
    return LayerStack.from_maps(flat, [flat] * len(maps), method="compound", masks=masks,
                                colour={kind: (base, maps)}, modes={kind: modes})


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


def test_a_colour_map_of_another_size_is_refused():
    base = np.zeros((8, 8, 3), np.float32)
    flat = np.zeros((8, 8, 3), np.float32)
    flat[..., 2] = 1
    layer = StackLayer("crease", region_of(None, (8, 8)),
                       {"normal": flat, "albedo": np.ones((4, 8, 3), np.float32)})
    with pytest.raises(InputError, match=r"layer 'crease' albedo map is \(4, 8\) but its "
                                         r"region's box is \(8, 8\)"):
        LayerStack({"normal": flat, "albedo": base}, [layer], method="compound")
    grey = StackLayer("crease", region_of(None, (8, 8)),
                      {"normal": flat, "albedo": np.ones((8, 8), np.float32)})
    stack = LayerStack({"normal": flat, "albedo": base}, [grey], method="compound")
    with pytest.raises(InputError, match="layer 'crease' albedo map has shape"):
        composite(stack, {"crease": 1.0})


def test_multiply_by_hand():
    # 0.5 under a 0.2 multiply map at weight 0.5: 0.5 * (1 + 0.5 * (0.2 - 1)) = 0.3
    out = mode_stack(np.full((1, 1, 3), 0.5, np.float32), [np.full((1, 1, 3), 0.2, np.float32)],
                     ["multiply"], weights=[0.5], masks=[None])
    np.testing.assert_allclose(out, 0.3, atol=1e-7)


# --- rigs from files ----------------------------------------------------------------------

RIG = """
method: {method}
base: {{normal: base.png, albedo: skin.png, cavity: cavity.png}}
layers:
  - name: raise
    maps: {{normal: raise.png, albedo: raise_albedo.png}}
    mask: masks.png:G
    weight: browInnerUp
  - name: furrow
    maps: {{normal: furrow.png, cavity: furrow_cavity.png}}
    mask: {{file: masks.png, channel: B}}
    modes: {{cavity: {mode}}}
    weight: browDownLeft
poses:
  both: {{browInnerUp: 0.5, browDownLeft: 0.75}}
"""


@pytest.fixture
def rig_folder(tmp_path: Path) -> Path:
    rng = np.random.default_rng(11)
    shape = (70, 90)
    write_normals(tmp_path / "base.png", tilted(rng, shape, 0.4))
    write_normals(tmp_path / "raise.png", tilted(rng, shape, 0.6))
    write_normals(tmp_path / "furrow.png", tilted(rng, shape, 0.6))
    write_image(tmp_path / "skin.png", rng.random((*shape, 3)), bits=8, colorspace="sRGB")
    write_image(tmp_path / "raise_albedo.png", rng.random((*shape, 4)), bits=8,
                colorspace="sRGB")
    write_image(tmp_path / "cavity.png", rng.random(shape), bits=16)
    write_image(tmp_path / "furrow_cavity.png", rng.random(shape), bits=16)
    masks = np.zeros((*shape, 3))
    masks[5:30, 10:40, 1] = rng.random((25, 30))
    masks[40:66, 20:85, 2] = rng.random((26, 65))
    write_image(tmp_path / "masks.png", masks, bits=8)
    return tmp_path


def test_stack_from_a_rig_matches_the_files(rig_folder: Path):
    (rig_folder / "rig.yaml").write_text(RIG.format(method="surface", mode="lerp"))
    rig = load_rig(rig_folder / "rig.yaml")
    stack = LayerStack.from_rig(rig)
    assert stack.shape == (70, 90) and stack.channels == ("normal", "albedo", "cavity")
    names = ["base.png", "skin.png", "cavity.png", "masks.png", "raise.png",
             "raise_albedo.png", "furrow.png", "furrow_cavity.png"]
    assert stack.files() == [rig_folder / name for name in names]  # each once
    raised, furrow = stack.layers
    assert raised.region.codes.dtype == np.uint8
    assert (raised.region.rows, raised.region.cols) == (slice(5, 30), slice(10, 40))
    assert furrow.mode("cavity") == "lerp" and raised.mode("albedo") == "multiply"
    frame = composite(stack, rig.pose_weights("both"))
    green, blue = read_mask(rig_folder / "masks.png", "G"), read_mask(rig_folder / "masks.png", "B")
    expected = blend_stack(read_normals(rig_folder / "base.png"),
                           [read_normals(rig_folder / "raise.png"),
                            read_normals(rig_folder / "furrow.png")],
                           "surface", weights=[0.5, 0.75], masks=[green, blue])
    np.testing.assert_allclose(frame["normal"], expected, atol=1e-5)
    skin = srgb_to_linear(read_image(rig_folder / "skin.png"))
    crease = srgb_to_linear(read_image(rig_folder / "raise_albedo.png")[..., :3])
    np.testing.assert_allclose(frame["albedo"], mode_stack(skin, [crease], ["multiply"],
                               weights=[0.5], masks=[green]), atol=1e-6)
    cavity = mode_stack(read_image(rig_folder / "cavity.png")[..., 0],
                        [read_image(rig_folder / "furrow_cavity.png")[..., 0]], ["lerp"],
                        weights=[0.75], masks=[blue])
    np.testing.assert_allclose(frame["cavity"], cavity, atol=1e-6)
    # only what is asked for is read
    normal_only = LayerStack.from_rig(rig, channels=["normal"])
    assert normal_only.channels == ("normal",) and len(normal_only.files()) == 4
    with pytest.raises(InputError, match="the base has no roughness map"):
        LayerStack.from_rig(rig, channels=["roughness"])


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


def test_stack_problems_name_the_rig_line(rig_folder: Path):
    write_image(rig_folder / "raise_albedo.png", np.ones((70, 90)), bits=8)
    (rig_folder / "furrow.png").unlink()
    (rig_folder / "rig.yaml").write_text(RIG.format(method="rnm", mode="lerp"))
    rig = load_rig(rig_folder / "rig.yaml")
    with pytest.raises(RigError) as caught:
        LayerStack.from_rig(rig)
    found = [(p.line, p.message) for p in caught.value.problems]
    assert found[0][0] == 6 and "raise_albedo.png has 1 channel(s) (R); an albedo map needs" \
        in found[0][1]
    assert found[1][0] == 10 and "furrow.png: does not exist" in found[1][1]


def test_compositor_reuses_a_frame_with_equal_weights(rig_folder: Path):
    (rig_folder / "rig.yaml").write_text(RIG.format(method="compound", mode="add"))
    frames = Compositor(LayerStack.from_rig(load_rig(rig_folder / "rig.yaml")))
    first = frames({"raise": 0.5})
    again = frames({"raise": 0.5, "furrow": 0.0})
    assert all(again[kind] is first[kind] for kind in first)
    assert not first["normal"].flags.writeable
    other = frames({"raise": 0.6})
    assert not np.array_equal(other["normal"], first["normal"])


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


@pytest.mark.parametrize("colour, modes, message", [
    ({"gloss": (np.zeros((4, 4)), [None])}, {}, "'gloss' is not a colour channel"),
    ({"cavity": (np.zeros((4, 4)), [])}, {}, r"1 layer\(s\) but 0 cavity map\(s\) and 1 mode"),
    ({"cavity": (np.zeros((4, 4)), [None])}, {"cavity": ["screen"]},
     "cavity mode 'screen' is not one of multiply, lerp, overlay, add"),
    ({}, {"albedo": ["lerp"]}, "modes for albedo but no albedo maps"),
    ({"cavity": (np.zeros((4, 4)), [np.zeros((4, 5))])}, {},
     r"layer '1' cavity is not the base cavity's shape \(4, 4\)"),
    ({"cavity": (np.zeros((5, 4)), [None])}, {}, "base cavity is not the base's size 4x4"),
])
def test_from_maps_checks_its_colour_maps(colour, modes, message):
    flat = np.zeros((4, 4, 3), np.float32)
    flat[..., 2] = 1
    with pytest.raises(InputError, match=message):
        LayerStack.from_maps(flat, [flat], method="compound", colour=colour, modes=modes)
