"""The review jobs' checks before any render: the curves' file is named in the errors
about their span, as ``facerig bake`` names it (batch/test_plan.py), and the weights come
from the function given (tension mode's); a rig that names its head is drawn on it, and in
tension mode weighed from the head drawn."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from facerig.autorig.tension import weigher
from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.review.jobs import HeadSpec, run_turntable
from facerig.rig import load_rig
from facerig.rig.weights import load_curves, rig_weights
from support.bake import run, write_rig
from support.planes import N, squeeze, write_plane
from support.tension import (GAIN, MASK_SHARE, SMILE, START, STOP, smile_weight, write_take,
                             write_tension_rig)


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


def test_a_head_given_is_drawn_and_else_the_rig_s_own(tmp_path: Path, random_normals) -> None:
    rig = load_rig(write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5)))
    assert HeadSpec().of_rig(rig).path == tmp_path / "head"
    assert HeadSpec("other.glb", static=True).of_rig(rig) == HeadSpec("other.glb", static=True)
    (tmp_path / "plain").mkdir()
    rig_path, _ = write_rig(tmp_path / "plain")
    assert HeadSpec().of_rig(load_rig(rig_path)).path is None  # the bundled head


def test_the_review_verbs_measure_tension_on_the_head_they_draw(tmp_path: Path,
                                                                random_normals) -> None:
    """A head given to turntable or review is where tension is measured: here one whose
    smile squeezes the strip to 0.9 of its width, not the rig's 0.8; a rig weighed by
    drivers keeps them whatever head is drawn."""
    rig_path = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    other = write_plane(tmp_path / "other", {"mouthSmile_L": squeeze(START, STOP, 0.9)})
    curves = load_curves(write_take(tmp_path / "t.yaml"), 24)
    weigh = weigher(other, as_the_rig_asks=True)
    table = weigh(load_rig(rig_path), curves, 24)
    by_hand = np.minimum(1.0, GAIN * MASK_SHARE * -np.log(1 - np.array(SMILE) * 0.1))
    np.testing.assert_allclose(table.weights["smile"], by_hand, atol=2e-6)
    drivers = tmp_path / "drivers.yaml"
    drivers.write_text(rig_path.read_text().replace("weights_from: tension\n", ""))
    rig = load_rig(drivers)
    np.testing.assert_array_equal(weigh(rig, curves, 24).weights["smile"],
                                  rig_weights(rig, curves, 24).weights["smile"])


def test_a_turntable_of_a_rig_that_names_its_head_draws_that_head(tmp_path: Path, capsys,
                                                                  random_normals) -> None:
    """No HEAD: the rig's own flat head, the same pixels as naming it; another head (the
    same flat grid, its smile squeezing less) draws and weighs differently."""
    rig = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    take = write_take(tmp_path / "t.yaml")
    other = write_plane(tmp_path / "other", {"mouthSmile_L": squeeze(START, STOP, 0.9)})

    def frames(name: str, *head: Path) -> list[np.ndarray]:
        out = tmp_path / name
        code, _, err = run(capsys, "turntable", *head, "--rig", rig, "--curves", take,
                           "-o", out / "t.####.png", "--frames", "3", "--count", "1",
                           "--size", "48", "--quiet")
        assert code == 0, err
        return [read_image(path) for path in sorted(out.glob("t.[0-9]*.png"))]

    default, own, another = frames("default"), frames("own", tmp_path / "head"), \
        frames("other", other)
    assert len(default) == 1
    np.testing.assert_array_equal(default[0], own[0])
    assert np.abs(default[0] - another[0]).max() > 0.01
