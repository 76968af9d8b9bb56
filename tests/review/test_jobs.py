"""The review jobs' checks before any render: the curves' file is named in the errors
about their span, as ``facerig bake`` names it (batch/test_plan.py)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from facerig.errors import InputError
from facerig.review.jobs import run_turntable
from support.bake import write_rig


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
