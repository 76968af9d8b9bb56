"""Weight tables as CSV files: a header of frame, seconds and each layer, one row a frame,
six decimals, written atomically."""

from __future__ import annotations

import numpy as np

from facerig.rig.tables import write_weights_csv
from facerig.rig.weights import WeightTable


def test_a_weight_table_is_one_row_a_frame_with_a_column_a_layer(tmp_path):
    table = WeightTable(frames=np.array([1, 2, 3]), seconds=np.array([0.0, 1 / 24, 2 / 24]),
                        inputs={"browInnerUp": np.array([0.0, 0.5, 1.0])},
                        weights={"raise": np.array([0.0, 0.5, 1.0]),
                                 "furrow": np.array([0.25, 1 / 3, 0.0])})
    path = write_weights_csv(tmp_path / "w.csv", table)
    assert path == tmp_path / "w.csv"
    assert path.read_text() == ("frame,seconds,raise,furrow\n"
                                "1,0.000000,0.000000,0.250000\n"
                                "2,0.041667,0.500000,0.333333\n"
                                "3,0.083333,1.000000,0.000000\n")
    assert [p.name for p in tmp_path.iterdir()] == ["w.csv"]  # no temporary left beside it
