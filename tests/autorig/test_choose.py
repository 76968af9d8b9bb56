"""Each layer gets the wrinkle map with most detail under its mask, unless a choices file
names another."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from facerig.autorig.choose import choose_maps, detail, read_choices
from facerig.errors import InputError
from facerig.maps.normals import from_slopes


def _bumps(size: int, rows: slice) -> np.ndarray:
    """A flat map with a sine ridge pattern (slope amplitude 0.3) in ``rows``."""
    h_u = np.zeros((size, size))
    h_u[rows] = 0.3 * np.sin(np.arange(size) * 0.7)[None, :]
    return from_slopes(h_u, np.zeros_like(h_u))


def test_detail_is_the_mean_slope_under_the_mask():
    tilted = from_slopes(np.full((4, 4), 0.3), np.full((4, 4), 0.4))
    assert detail(tilted, np.ones((4, 4))) == pytest.approx(0.5)
    flat = from_slopes(np.zeros((4, 4)), np.zeros((4, 4)))
    assert detail(flat, np.ones((4, 4))) == 0.0
    assert detail(tilted, np.zeros((4, 4))) == 0.0


def test_each_layer_gets_the_map_with_detail_in_its_region():
    top, bottom = np.zeros((32, 32)), np.zeros((32, 32))
    top[:10], bottom[20:] = 1.0, 1.0
    maps = {Path("wm1.png"): _bumps(32, slice(0, 12)), Path("wm2.png"): _bumps(32, slice(18, 32))}
    chosen = choose_maps(maps, {"brow": top, "chin": bottom})
    assert chosen == {"brow": Path("wm1.png"), "chin": Path("wm2.png")}
    assert choose_maps(maps, {"brow": top}, {"brow": Path("wm2.png")}) == {"brow": Path("wm2.png")}


def test_a_choices_file_names_maps_by_file_name_or_relative_path(tmp_path):
    maps = (tmp_path / "maps" / "wm1.png", tmp_path / "maps" / "wm2.png")
    choices = tmp_path / "choices.yaml"
    choices.write_text("brow: wm2.png\nchin: maps/wm1.png\n")
    assert read_choices(choices, ("brow", "chin"), maps) == {"brow": maps[1], "chin": maps[0]}


@pytest.mark.parametrize("text, message", [
    ("nose: wm1.png\n", "choices.yaml:1: no layer 'nose'; the rig's layers are brow"),
    ("brow: wm9.png\n", "choices.yaml:1: 'wm9.png' is none of the wrinkle maps given"),
    ("- brow\n", "expected a mapping of layer names to wrinkle maps"),
])
def test_a_bad_choices_file_says_what_is_wrong(tmp_path, text, message):
    choices = tmp_path / "choices.yaml"
    choices.write_text(text)
    with pytest.raises(InputError, match=message):
        read_choices(choices, ("brow",), (tmp_path / "wm1.png",))
