"""The review jobs' checks before any render: the curves' file is named in the errors
about their span, as ``facerig bake`` names it (batch/test_plan.py), and the weights come
from the function given (tension mode's)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from facerig.autorig.tension import weigher
from facerig.errors import InputError
from facerig.review.jobs import run_turntable
from support.bake import write_rig
from support.planes import N
from support.tension import SMILE, smile_weight, write_take, write_tension_rig


#: Keys at frames 1 and 2,000,001: a span of 2,000,001 frames, twice the limit.
LONG_KEYS = """
tangent: linear
channels:
  browInnerUp:
    keys: [{frame: 1, value: 0}, {frame: 2000001, value: 1}]
"""


def test_turntable_names_the_curves_whose_span_is_past_the_limit(tmp_path: Path) -> None:
    rig_path, keys = write_rig(tmp_path, keys=textwrap.dedent(LONG_KEYS).lstrip("\n"))
    with pytest.raises(InputError, match=f"^{keys}: the curves span frames 1 .* 2,000,001 "
                                         f"frames, past the limit"):
        run_turntable(tmp_path / "turn.####.png", rig=rig_path, curves=keys)
    assert not list(tmp_path.glob("turn*"))


def test_a_turntable_takes_its_weights_from_the_function_given(tmp_path: Path,
                                                               random_normals) -> None:
    """``facerig turntable`` passes tension mode's weigher: a rig with weights_from:
    tension is weighed from its head (stopped before any render)."""
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    tables = []

    def weigh(*args, **kwargs):
        tables.append(weigher()(*args, **kwargs))
        raise InputError("weighed")

    with pytest.raises(InputError, match="weighed"):
        run_turntable(tmp_path / "turn.####.png", rig=rig, curves=write_take(tmp_path / "t.yaml"),
                      count=4, weigh=weigh)
    [table] = tables
    np.testing.assert_allclose(table.weights["smile"],
                               smile_weight(np.array(SMILE)[table.frames]), atol=2e-6)
