"""Weight tables as files: one CSV row per frame, ``frame,seconds,<layer>...``."""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np

from facerig.io.files import write_text
from facerig.rig.weights import WeightTable

__all__ = ["write_weights_csv"]


def write_weights_csv(path: str | os.PathLike, table: WeightTable) -> Path:
    """Write ``frame,seconds,<layer>...``, one row per frame, atomically."""
    values = np.column_stack([table.seconds, *table.weights.values()])
    out = io.StringIO()
    out.write(",".join(["frame", "seconds", *table.weights]) + "\n")
    for frame, row in zip(table.frames, values):
        out.write(f"{frame}," + ",".join(f"{v:.6f}" for v in row) + "\n")
    return write_text(path, out.getvalue())
