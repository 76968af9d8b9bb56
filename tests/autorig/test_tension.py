"""Tension mode: layer weights measured from the deformed head, held to compressions
worked out by hand on a flat head with a squeezed strip, and on the ICT-FaceKit head to
gain-fitted drivers where a frame is one shape (and not where shapes combine)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from support.heads import LIVELINK
from support.planes import N, plane_head, squeeze
from support.tension import RATIO, START, STOP, smile_weight, write_tension_rig

from facerig.autorig.tension import TensionPlan, centroid_mask, fit_gains, tension_table
from facerig.curves.curve import Curve
from facerig.curves.readers import read_curves
from facerig.errors import InputError
from facerig.heads import deform, load_head
from facerig.heads.frames import shape_weights
from facerig.heads.strain import head_plan, shape_strain
from facerig.rig import parse_rig
from facerig.rig.weights import curve_frames


def centre_u(head) -> np.ndarray:
    return head.uv[head.faces][:, :, 0].mean(axis=1)


def strip_masks(head) -> dict[str, np.ndarray]:
    """``smile``: 1 on the strip and 0.5 on the quarter left of it; ``elsewhere``: the
    left half, which nothing compresses."""
    u = centre_u(head)
    strip = ((u > START) & (u < STOP)).astype(float)
    beside = ((u > START - 0.25) & (u < START)) * 0.5
    return {"smile": strip + beside, "elsewhere": (u < 0.5).astype(float)}


def expected(weight: float, ratio: float = RATIO) -> float:
    """The smile mask's mean compression by hand: the strip's -ln(1 - w (1 - ratio)),
    over the strip's area (a quarter of the head, mask 1) and the quarter beside it at
    mask 0.5, which stays uncompressed."""
    return -math.log(1 - weight * (1 - ratio)) * 0.25 / (0.25 + 0.5 * 0.25)


@pytest.fixture(scope="module")
def plane():
    return plane_head({"mouthSmile_L": squeeze(START, STOP, RATIO)})


@settings(max_examples=20)
@given(weight=st.floats(0, 1.5), ratio=st.floats(0.5, 0.95), gain=st.floats(0.1, 20))
def test_tension_is_the_clamped_gain_times_the_masked_mean_compression(weight, ratio, gain):
    head = plane_head({"mouthSmile_L": squeeze(START, STOP, ratio)})
    plan = TensionPlan(head, strip_masks(head), {"smile": gain, "elsewhere": 3.0})
    measured = plan.weights(np.array([[weight]]))
    assert measured["smile"][0] == pytest.approx(min(1.0, gain * expected(weight, ratio)),
                                                 abs=1e-5)
    assert measured["elsewhere"][0] == pytest.approx(0.0, abs=1e-6)


def test_gains_are_fitted_to_full_strength(plane):
    gains = fit_gains(plane, {"smile": strip_masks(plane)["smile"]}, {"smile": ["mouthSmile_L"]})
    assert gains["smile"] == pytest.approx(1 / expected(1.0), rel=1e-5)
    plan = TensionPlan(plane, {"smile": strip_masks(plane)["smile"]}, gains)
    assert plan.weights(np.array([[1.0]]))["smile"][0] == pytest.approx(1.0, abs=1e-6)
    with pytest.raises(InputError, match="compresses the skin under layer 'elsewhere'"):
        fit_gains(plane, {"elsewhere": strip_masks(plane)["elsewhere"]},
                  {"elsewhere": ["mouthSmile_L"]})


def test_a_mask_is_read_at_each_triangle_centroid(plane):
    height, width = 5, 8
    columns = np.tile(np.arange(width, dtype=float) / (width - 1), (height, 1))
    rows = np.tile(np.arange(height, dtype=float)[:, None] / (height - 1), (1, width))
    centre = plane.uv[plane.faces].astype(np.float64).mean(axis=1)
    # texel centres at (c + 0.5) / W, v up: bilinear between them, held at the edges
    along_u = np.clip(centre[:, 0] * width - 0.5, 0, width - 1) / (width - 1)
    along_v = np.clip((1 - centre[:, 1]) * height - 0.5, 0, height - 1) / (height - 1)
    np.testing.assert_allclose(centroid_mask(plane, columns), along_u, atol=1e-6)
    np.testing.assert_allclose(centroid_mask(plane, rows), along_v, atol=1e-6)
    np.testing.assert_array_equal(centroid_mask(plane, None), 1.0)
    np.testing.assert_array_equal(centroid_mask(plane, columns, tile=1002), 0.0)


def test_an_empty_mask_is_refused(plane):
    with pytest.raises(InputError, match="the mask of layer 'none' covers none"):
        TensionPlan(plane, {"none": np.zeros(len(plane.faces))}, {"none": 1.0})


def test_a_rig_in_tension_mode_weighs_its_tension_layers(tmp_path, random_normals):
    path = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    rig = parse_rig(path.read_text(), path)
    head = load_head(rig.head.path)
    frames = np.arange(4)
    smile, blink = [0.0, 0.3, 0.7, 1.0], [0.2, 0.4, 0.6, 0.8]
    curves = {name: Curve(frames / 24, values, name=name)
              for name, values in (("MouthSmileLeft", smile), ("EyeBlinkLeft", blink))}
    table = tension_table(rig, head, curves, 24, frames=frames)
    np.testing.assert_allclose(table.weights["smile"], smile_weight(smile), atol=1e-5)
    np.testing.assert_allclose(table.weights["blink"], blink, atol=1e-9)


@pytest.fixture(scope="module")
def ict_rig(ict_head):
    """Three layers of the ICT head, each masked where one shape compresses the skin
    (``clip((c - 0.2 max) / (0.3 max), 0, 1)``), gains fitted to the shape at full."""
    plan = head_plan(ict_head)
    shapes = {"forehead_L": "browInnerUp_L", "nasolabial_L": "mouthSmile_L",
              "crows_feet_L": "cheekSquint_L", "lower_lid_L": "eyeSquint_L"}
    masks = {}
    for layer, shape in shapes.items():
        c = shape_strain(ict_head, shape, plan=plan).compression
        masks[layer] = np.clip((c - 0.2 * c.max()) / (0.3 * c.max()), 0, 1)
    gains = fit_gains(ict_head, masks, {layer: [shape] for layer, shape in shapes.items()})
    return TensionPlan(ict_head, masks, gains), shapes, gains


def test_ict_tension_agrees_with_fitted_drivers_for_one_shape(ict_head, ict_rig):
    take = LIVELINK / "alexdjulin__LiveLinkFace-CSV-Retarget-For-Motionbuilder__anim__alex_rom_4.csv"
    if not take.is_file():
        pytest.skip(f"the Live Link take is not here ({take} is absent)")
    plan, shapes, _ = ict_rig
    curves = read_curves(str(take), fps=24)
    every = curve_frames(curves, 24)
    frames = every[np.linspace(0, len(every) - 1, 20).astype(int)]
    weights = shape_weights(ict_head.shapes.names, curves, 24, frames).weights
    for layer, shape in shapes.items():
        k = ict_head.shape_index(shape)
        alone = np.zeros_like(weights)
        alone[:, k] = weights[:, k]
        driver = np.clip(weights[:, k], 0, 1)  # the shape's input, gain-consistent
        # strain is convex in the weight (-ln(1 - w x) <= w (-ln(1 - x))): tension lags
        # the driver a little between 0 and 1; measured at most 0.07 on these frames
        np.testing.assert_allclose(plan.weights(alone)[layer], driver, atol=0.1)


def test_ict_tension_and_drivers_part_where_shapes_combine(ict_head, ict_rig):
    plan, _, gains = ict_rig
    scale = np.array([gains[name] for name in plan.names])

    def measured(**on: float) -> dict[str, float]:
        frame = np.zeros(len(ict_head.shapes), np.float32)
        for name, weight in on.items():
            frame[ict_head.shape_index(name)] = weight
        return dict(zip(plan.names, plan.compression(deform(ict_head, frame)) * scale))

    # both squints fold the crow's feet and the lower lid: together more than the sum
    # of each alone (compressions of one skin add inside the logarithm)
    cheek, eye = measured(cheekSquint_L=0.5), measured(eyeSquint_L=0.5)
    both = measured(cheekSquint_L=0.5, eyeSquint_L=0.5)
    for layer in ("crows_feet_L", "lower_lid_L"):
        assert both[layer] > cheek[layer] + eye[layer] + 0.05
    # mouthClose undoes what it does alone once the jaw is open, as a corrective does
    jaw, close = measured(jawOpen=0.5), measured(mouthClose=0.5)
    assert measured(jawOpen=0.5, mouthClose=0.5)["nasolabial_L"] \
        < jaw["nasolabial_L"] + close["nasolabial_L"] - 0.1
