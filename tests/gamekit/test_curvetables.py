"""A take's weights as engine curves: Unreal's curve-table CSV (the key times in the
first row, one curve a row) and the JSON of the rate, frames, times and curves."""

from __future__ import annotations

import json

import numpy as np

from facerig.gamekit.curvetables import curve_table_csv, curves_json
from facerig.rig.weights import WeightTable

TABLE = WeightTable(frames=np.array([0, 1, 2]), seconds=np.array([0.0, 1 / 30, 2 / 30]),
                    inputs={}, weights={"raise": np.array([0.0, 0.5, 1.0]),
                                        "furrow": np.array([1.0, 2 / 3, 0.0])})


def test_the_curve_table_has_the_key_times_first_then_a_row_a_curve():
    assert curve_table_csv(TABLE) == ("Name,0.000000,0.033333,0.066667\n"
                                      "raise,0.000000,0.500000,1.000000\n"
                                      "furrow,1.000000,0.666667,0.000000\n")


def test_the_json_holds_the_rate_frames_times_and_curves_to_six_decimals():
    text = curves_json(TABLE, 30.0)
    assert text.endswith("}\n")
    assert json.loads(text) == {"fps": 30.0, "frames": [0, 1, 2],
                                "seconds": [0.0, 0.033333, 0.066667],
                                "curves": {"raise": [0.0, 0.5, 1.0],
                                           "furrow": [1.0, 0.666667, 0.0]}}
