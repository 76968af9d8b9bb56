"""Drivers fitted on a flat head whose shapes squeeze one strip by known ratios: gains are
ratios of ``-ln(ratio)``, the combination follows how the strains add, gamma the response
at half strength."""

from __future__ import annotations

import math

import pytest
from support.planes import plane_head, squeeze

from facerig.autorig.gains import Driver, Term, fit_driver, shape_inputs
from facerig.autorig.regions import face_strain, find_regions


def _fit(shapes):
    strain = face_strain(plane_head(shapes))
    (region,) = find_regions(strain)
    return fit_driver(strain, region, shape_inputs(tuple(shapes)))


def _gamma(ratio: float) -> float:
    """The fitted gamma of one squeeze: at half strength the strip is 1 - (1 - r) / 2."""
    half = math.log(1 - (1 - ratio) / 2) / math.log(ratio)
    gamma = math.log(half) / math.log(0.5)
    return 1.0 if abs(gamma - 1) <= 0.05 else round(gamma, 2)


def test_one_shape_reaches_1_at_full_strength_and_its_tension_gain_is_1_over_its_compression():
    driver = _fit({"cheekSquintLeft": squeeze(0.6, 0.7, 0.8)})
    assert [(t.input, t.gain) for t in driver.terms] == [("cheekSquintLeft", 1.0)]
    assert driver.compression == pytest.approx(-math.log(0.8), rel=1e-5)
    assert driver.tension_gain == pytest.approx(1 / -math.log(0.8), rel=1e-5)
    assert driver.gamma == _gamma(0.8)


def test_squeezes_along_one_axis_add_up_so_they_are_summed():
    driver = _fit({"browDownLeft": squeeze(0.6, 0.7, 0.8), "noseSneerLeft": squeeze(0.6, 0.7, 0.9)})
    assert [t.input for t in driver.terms] == ["browDownLeft", "noseSneerLeft"]
    assert driver.terms[1].gain == round(math.log(0.9) / math.log(0.8), 3)
    assert driver.combine == "sum"
    assert driver.expression() == {"sum": ["browDownLeft", {"input": "noseSneerLeft",
                                                            "gain": driver.terms[1].gain}],
                                   "clamp": [0, 1], "gamma": driver.gamma}


def test_squeezes_across_each_other_do_not_add_so_the_larger_wins():
    driver = _fit({"eyeSquintLeft": squeeze(0.0, 1.0, 0.8),
                   "cheekSquintLeft": squeeze(0.0, 1.0, 0.9, axis=1)})
    assert driver.terms[1].gain == round(math.log(0.9) / math.log(0.8), 3)
    assert driver.combine == "max"
    assert "clamp" not in driver.expression()


def test_a_split_shape_drives_its_layer_by_the_one_input():
    inputs = shape_inputs(("browInnerUp_L", "browInnerUp_R", "cheekRaiser_L", "jawOpen"))
    assert inputs == {"browInnerUp_L": "browInnerUp", "browInnerUp_R": "browInnerUp",
                      "cheekRaiser_L": "cheekRaiser_L", "jawOpen": "jawOpen"}


def test_expressions_are_as_short_as_they_can_be():
    term = Term("jawOpen", ("jawOpen",), 1.0, 0.2)
    assert Driver((term,), "sum", 1.0).expression() == "jawOpen"
    assert Driver((term,), "sum", 1.5).expression() == {"input": "jawOpen", "gamma": 1.5}
