"""A take's layer weights as engine curves: an Unreal curve-table CSV and JSON.

Unreal imports a CSV whose first row holds the key times (seconds) after a name column
and whose every further row is one curve: its name, then its value at each key. One key
per frame at the engine's rate, frame ``f`` at ``f / fps`` seconds, so the curve an engine
plays back samples the weights the offline frames used.
"""

from __future__ import annotations

import io
import json

from facerig.rig.weights import WeightTable

__all__ = ["curve_table_csv", "curves_json"]


def curve_table_csv(table: WeightTable) -> str:
    """The weight table as Unreal's curve-table CSV text (one row per layer)."""
    out = io.StringIO()
    out.write(",".join(["Name", *(f"{t:.6f}" for t in table.seconds)]) + "\n")
    for name, values in table.weights.items():
        out.write(",".join([name, *(f"{v:.6f}" for v in values)]) + "\n")
    return out.getvalue()


def curves_json(table: WeightTable, fps: float) -> str:
    """The weight table as JSON: the rate, frames, their times and each layer's weights."""
    data = {
        "fps": fps,
        "frames": [int(f) for f in table.frames],
        "seconds": [round(float(t), 6) for t in table.seconds],
        "curves": {name: [round(float(v), 6) for v in values]
                   for name, values in table.weights.items()},
    }
    return json.dumps(data, indent=1) + "\n"
