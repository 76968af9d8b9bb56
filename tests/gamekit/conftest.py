"""Fixtures the gamekit tests share: the test rig of :mod:`support.gamekit` prepared once
per test with every output a prepare writes."""

from __future__ import annotations

from pathlib import Path

import pytest

from facerig.gamekit import plan_prepare, run_prepare

from support.gamekit import make_config


@pytest.fixture
def prepared(tmp_path: Path):
    """The test rig prepared with the generic preset at full size, 16-bit, no dither."""
    config = make_config(tmp_path, "bits: 16\ndither: false\nposes: [frown]\n"
                                   "take: take.yaml\nfps: 24\nshaders: [glsl, hlsl, gdshader]\n")
    (tmp_path / "take.yaml").write_text(
        "fps: 24\ntangent: linear\nchannels:\n  browDownLeft:\n    keys:\n"
        "      - {frame: 0, value: 0}\n      - {frame: 12, value: 1}\n"
        "      - {frame: 24, value: 0.5}\n")
    plan = plan_prepare(config)
    run_prepare(plan)
    return plan, tmp_path / "out"
