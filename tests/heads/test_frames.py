"""Shape weights come from the same curves, at the same times, as the layer weights, and a
rig's shapes section gives the shapes it names."""

from __future__ import annotations

import numpy as np
import pytest
from support.rig import rig_of

from facerig.curves.curve import Curve
from facerig.errors import InputError
from facerig.heads.frames import shape_weights
from facerig.rig.weights import rig_weights

RIG = """
base: {normal: base.png}
drivers:
  squint: {max: [eyeSquintLeft, eyeSquintRight]}
layers:
  - name: raise
    maps: {normal: raise.png}
    weight: browInnerUp
shapes:
  lidsDown: {input: squint, gain: 0.5}
  cheekRaiser_L: {max: [raise, cheekSquintLeft]}
"""


def curves() -> dict[str, Curve]:
    keys = np.array([0.0, 0.5, 1.25])
    return {
        "BrowInnerUp": Curve(keys, [0.0, 1.0, 0.2], name="BrowInnerUp"),
        "EyeSquintLeft": Curve(keys, [0.2, 0.8, 0.0], name="EyeSquintLeft"),
        "CheekSquintLeft": Curve(keys, [0.9, 0.0, 0.0], name="CheekSquintLeft"),
        "JawOpen": Curve(keys, [0.0, 0.3, 1.0], name="JawOpen"),
    }


def test_shapes_are_sampled_on_the_layers_clock():
    rig = rig_of(RIG)
    frames = np.arange(-3, 40, 7)
    layers = rig_weights(rig, curves(), 23.976, frames=frames)
    shapes = shape_weights(("browInnerUp_L", "browInnerUp_R", "jawOpen", "mouthClose"),
                           curves(), 23.976, frames)
    assert np.array_equal(shapes.seconds, layers.seconds)
    assert shapes.weights.dtype == np.float32 and shapes.weights.shape == (len(frames), 4)
    np.testing.assert_array_equal(shapes.weights[:, 0], layers.inputs["browInnerUp"]
                                  .astype(np.float32))
    np.testing.assert_array_equal(shapes.weights[:, 0], shapes.weights[:, 1])
    assert np.all(shapes.weights[:, 3] == 0) and shapes.match.unmatched_shapes == ("mouthClose",)


def test_a_rig_gives_the_shapes_it_names():
    rig = rig_of(RIG)
    frames = np.arange(0, 31)
    table = shape_weights(("lidsDown", "cheekRaiser_L", "jawOpen"), curves(), 24, frames,
                          rig=rig)
    seconds = frames / 24
    squint = curves()["EyeSquintLeft"].evaluate(seconds)
    np.testing.assert_allclose(table.weights[:, 0], 0.5 * squint, rtol=1e-6)
    raise_ = rig_weights(rig, curves(), 24, frames=frames).weights["raise"]
    cheek = np.maximum(raise_, curves()["CheekSquintLeft"].evaluate(seconds))
    np.testing.assert_allclose(table.weights[:, 1], cheek, rtol=1e-6)
    assert table.match.by_rig == ("lidsDown", "cheekRaiser_L")
    assert "eyeSquintLeft" in rig.inputs and "cheekSquintLeft" in rig.inputs


def test_a_rig_shape_the_head_lacks_is_refused():
    with pytest.raises(InputError, match="names 'lidsDown', which the head does not have"):
        shape_weights(("jawOpen",), curves(), 24, np.arange(3), rig=rig_of(RIG))


def test_two_curves_of_one_input_are_refused():
    doubled = {**curves(), "jawOpen": curves()["JawOpen"]}
    with pytest.raises(InputError, match="two curves are the input"):
        shape_weights(("jawOpen",), doubled, 24, np.arange(3))
