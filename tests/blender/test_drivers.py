"""The rig's drivers as Blender expressions: evaluated as Blender's simple expressions
evaluate them, they give the rig's weights (named values, clamps, curves, signed gammas);
each stays within Blender's length and is refused, naming the layer, past it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from facerig.blender.drivers import MAX_EXPRESSION, SCALE, rig_drivers
from facerig.errors import InputError
from facerig.rig.parse import load_rig

from support.paths import ROOT
from support.rig import rig_of


def _smoothstep(a: float, b: float, x: float) -> float:
    """Blender's simple-expression smoothstep."""
    if x <= a:
        return 0.0
    if x >= b:
        return 1.0
    t = (x - a) / (b - a)
    return t * t * (3.0 - 2.0 * t)


#: The functions of Blender's simple expressions that the drivers call.
FUNCTIONS = {"min": min, "max": max, "abs": abs, "pow": math.pow, "smoothstep": _smoothstep,
             "clamp": lambda x, lo=0.0, hi=1.0: min(max(x, lo), hi)}


def evaluate(drivers, inputs: dict[str, float]) -> dict[str, float]:
    """Each driven value, the drivers run in order as Blender runs them."""
    values: dict[str, float] = {}
    for driver in drivers:
        scope = {**FUNCTIONS, **{var: inputs.get(source["input"], 0.0) if "input" in source
                                 else values[source["value"]]
                                 for var, source in driver.variables.items()}}
        values[driver.name] = float(eval(driver.expression, {"__builtins__": {}}, scope)) / SCALE
    return values


@pytest.mark.parametrize("name", ["arkit52", "facs", "metahuman"])
def test_the_bundled_rigs_drivers_give_their_weights(name: str) -> None:
    rig = load_rig(ROOT / "configs" / f"{name}.yaml")
    drivers = rig_drivers(rig)
    assert all(len(d.expression) <= MAX_EXPRESSION for d in drivers)
    rng = np.random.default_rng(0)
    for _ in range(20):
        inputs = {i: float(rng.uniform(*rig.input_range(i))) for i in rig.inputs}
        got = evaluate(drivers, inputs)
        for layer, weight in rig.evaluate(inputs).items():
            assert got[layer] == pytest.approx(float(weight[0]), abs=1e-12)


def test_signed_values_curves_and_ranges() -> None:
    rig = rig_of("""
        name: t
        base: {normal: n.png}
        custom_inputs: {tilt: [-1, 1]}
        drivers:
          bent: {input: tilt, gamma: 2.5}
          eased: {input: tilt, ease: [1, -1], offset: 0.25}
        layers:
          - {name: a, maps: {normal: n.png}, weight: {input: bent, curve: [[-1, -1], [0, 0.5], [1, 1]]}, range: [-1, 1]}
          - {name: b, maps: {normal: n.png}, weight: {product: [eased, a, HeadYaw], remap: {from: [1, -1], to: [0.2, 0.9]}}}
          - {name: c, maps: {normal: n.png}, weight: {min: [{input: tilt, side: negative}, 0.5]}}
        """)
    drivers = rig_drivers(rig)
    assert any("~" in d.name for d in drivers)  # the curve reads its operand as a value
    for tilt in np.linspace(-1, 1, 41):
        for yaw in (-1.0, -0.3, 0.6):
            inputs = {"tilt": float(tilt), "HeadYaw": yaw}
            got = evaluate(drivers, inputs)
            for layer, weight in rig.evaluate(inputs).items():
                assert got[layer] == pytest.approx(float(weight[0]), abs=1e-12)


def test_an_expression_past_blenders_length_is_refused() -> None:
    terms = ", ".join(f"{{input: AU{i}, gain: 0.123456789}}" for i in range(1, 20))
    rig = rig_of(f"""
        name: t
        base: {{normal: n.png}}
        layers:
          - {{name: long, maps: {{normal: n.png}}, weight: {{sum: [{terms}], clamp: true}}}}
        """)
    with pytest.raises(InputError, match=r"the driver of 'long' is \d+ characters .* past "
                                         r"Blender's 255"):
        rig_drivers(rig)
