"""The demo's wrinkle regions: soft ellipses worked by hand, mirrored left to right, every
one inside the face region, and MetaHuman's masks cut from them in parts that sum back."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.demo.layout import METAHUMAN_MASKS
from facerig.demo.regions import REGIONS, Region, face_region, metahuman_masks, region_mask
from facerig.errors import InputError
from facerig.paper.testmaps import uv_grid


@pytest.fixture(scope="module")
def uv() -> tuple[np.ndarray, np.ndarray]:
    return uv_grid(256)


def test_a_region_is_one_inside_its_edge_and_zero_past_its_radius():
    region = Region((0.5, 0.5), (0.2, 0.1), edge=0.5)
    u = np.array([0.5, 0.55, 0.6, 0.65, 0.7, 0.75])  # normalised radius 0 .. 1.25 along u
    # inside 1 - edge (radius 0.5) it is 1; at 0.75, halfway down the edge, 0.5; past 1, 0
    np.testing.assert_allclose(region.mask(u, np.full(6, 0.5)), [1, 1, 1, 0.5, 0, 0],
                               atol=1e-12)
    turned = Region((0.5, 0.5), (0.2, 0.1), angle=90.0, edge=0.5)  # the long axis along v
    assert turned.mask(np.array([0.5]), np.array([0.65]))[0] == pytest.approx(0.5)
    holed = Region((0.5, 0.5), (0.2, 0.2), edge=0.5, hole=(0.05, 0.05))
    assert holed.mask(np.array([0.5]), np.array([0.5]))[0] == 0.0  # the hole's centre


def test_right_regions_mirror_the_left_ones_and_all_lie_in_the_face(uv):
    u, v = uv
    face = face_region(u, v)
    assert set(np.unique(face)) == {0.0, 1.0}
    for name in REGIONS:
        mask = region_mask(name, u, v)
        assert mask.max() > 0.99 and mask.min() >= 0.0, name
        assert mask[face == 0].max() < 1e-6, name
        if name.endswith("_L"):
            np.testing.assert_allclose(region_mask(name[:-1] + "R", u, v), mask[:, ::-1],
                                       atol=1e-9, err_msg=name)


def test_an_unknown_region_lists_every_name():
    with pytest.raises(InputError, match=r"unknown wrinkle region 'brow'; expected one of "
                                         r"crows_feet_L, crows_feet_R, .*, lips_stretch$"):
        region_mask("brow", np.zeros(1), np.zeros(1))


def test_metahuman_masks_are_its_names_and_split_regions_sum_back(uv):
    u, v = uv
    masks = metahuman_masks(u, v)
    assert list(masks) == list(METAHUMAN_MASKS)
    forehead = region_mask("forehead_raise", u, v)
    parts = sum(masks[f"wm1_browsRaise{part}_{side}"] for part in ("Inner", "Outer")
                for side in "LR")
    np.testing.assert_allclose(parts, forehead, atol=1e-12)
    purse = sum(masks[f"wm1_purse_{q}"] for q in ("UL", "UR", "DL", "DR"))
    np.testing.assert_allclose(purse, region_mask("lip_purse", u, v), atol=1e-12)
