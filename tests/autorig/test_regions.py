"""Regions found where shapes squeeze strips of a flat head by known amounts."""

from __future__ import annotations

import numpy as np
import pytest
from support.planes import plane_head, squeeze

from facerig.autorig.regions import (RegionParams, face_strain, find_regions, side_of,
                                     soft_iou, twin_of)
from facerig.errors import InputError


def _strip(head, start: float, stop: float) -> np.ndarray:
    """Triangles whose centre lies between ``start`` and ``stop`` in u."""
    u = head.uv[head.faces][:, :, 0].mean(axis=1)
    return ((u > start) & (u < stop)).astype(float)


def test_the_region_is_the_squeezed_strip_and_its_sides_split():
    head = plane_head({"squeeze_L": squeeze(0.6, 0.7, 0.8),
                       "squeeze_R": squeeze(0.3, 0.4, 0.8)})
    strain = face_strain(head)
    regions = {r.name: r for r in find_regions(strain)}
    assert set(regions) == {"squeeze_fold_L", "squeeze_fold_R"}
    left, right = regions["squeeze_fold_L"], regions["squeeze_fold_R"]
    assert (left.side, left.shapes) == ("L", ("squeeze_L",))
    assert (right.side, right.shapes) == ("R", ("squeeze_R",))
    np.testing.assert_array_equal(left.mask, _strip(head, 0.6, 0.7))
    np.testing.assert_array_equal(right.mask, _strip(head, 0.3, 0.4))
    mean = strain.mean(strain.compression("squeeze_L"), left.mask)
    assert mean == pytest.approx(-np.log(0.8), rel=1e-5)


def test_shapes_folding_one_strip_are_one_region_strongest_first():
    """Midline shapes take their side from where they act (u above or below 0.5)."""
    head = plane_head({"lift": squeeze(0.2, 0.3, 0.9), "frown": squeeze(0.2, 0.3, 0.7),
                       "far": squeeze(0.7, 0.8, 0.8)})
    regions = find_regions(face_strain(head))
    assert [(r.name, r.side, r.shapes) for r in regions] == [
        ("frown_fold_R", "R", ("frown", "lift")), ("far_fold_L", "L", ("far",))]


def test_twins_that_meet_across_the_midline_are_one_region():
    head = plane_head({"furrow_L": squeeze(0.45, 0.6, 0.8), "furrow_R": squeeze(0.4, 0.55, 0.8)})
    (region,) = find_regions(face_strain(head))
    assert (region.name, region.side) == ("furrow_fold", None)
    assert set(region.shapes) == {"furrow_L", "furrow_R"}
    np.testing.assert_array_equal(region.mask, _strip(head, 0.4, 0.6))


def test_a_shape_too_slight_to_fold_makes_no_region():
    head = plane_head({"slight": squeeze(0.2, 0.3, 0.99)})  # 1 % shorter
    assert find_regions(face_strain(head)) == []


def test_soft_iou():
    a, b = np.array([1.0, 0.5, 0.0]), np.array([0.5, 0.5, 1.0])
    assert soft_iou(a, b) == pytest.approx(1.0 / 2.5)
    assert soft_iou(a, a) == 1.0
    assert soft_iou(np.zeros(3), np.zeros(3)) == 0.0


@pytest.mark.parametrize("name, side, twin", [
    ("mouthSmileLeft", "L", "mouthSmileRight"), ("mouthSmile_R", "R", "mouthSmile_L"),
    ("browInnerUp", None, None), ("mouthLeft", None, None), ("jawRight", None, None)])
def test_sides_and_twins(name, side, twin):
    assert (side_of(name), twin_of(name)) == (side, twin)


def test_a_head_without_shapes_is_refused():
    with pytest.raises(InputError, match="no blendshapes"):
        face_strain(plane_head({}))


def test_a_shape_with_two_patches_pairs_each_with_its_mirror():
    def both(a, b):
        return lambda p: a(p) + b(p) - p

    head = plane_head({"squeeze_L": both(squeeze(0.6, 0.65, 0.8), squeeze(0.85, 0.9, 0.7)),
                       "squeeze_R": both(squeeze(0.35, 0.4, 0.8), squeeze(0.1, 0.15, 0.7))})
    regions = find_regions(face_strain(head))
    names = [r.name for r in regions]
    # the stronger patch (0.7, further out) first; the other named for where it lies
    assert names == ["squeeze_fold_L", "squeeze_fold_R", "squeeze_fold_L_inner",
                     "squeeze_fold_R_inner"]
    assert [r.side for r in regions] == ["L", "R", "L", "R"]  # each left, then its twin
    u = head.uv[head.faces][:, :, 0].mean(axis=1)
    assert (u * regions[0].mask).sum() / regions[0].mask.sum() == pytest.approx(0.875, abs=0.01)
    for left, right in (regions[:2], regions[2:]):
        assert right.name == left.name.replace("_L", "_R")
        centre = (u * left.mask).sum() / left.mask.sum()
        assert (u * right.mask).sum() / right.mask.sum() == pytest.approx(1 - centre)


def test_a_second_region_of_one_shape_is_named_for_where_it_lies():
    """Three bands across the whole face: the first region found keeps the shape's name,
    the others say whether they lie above or below it, numbered where two do."""
    def bands(*moves):
        return lambda p: sum(m(p) - p for m in moves) + p

    head = plane_head({"squeeze": bands(squeeze(0.45, 0.5, 0.7, axis=1),
                                        squeeze(0.8, 0.85, 0.75, axis=1),
                                        squeeze(0.1, 0.15, 0.78, axis=1))})
    regions = find_regions(face_strain(head))
    v = head.uv[head.faces][:, :, 1].mean(axis=1)
    centres = [(v * r.mask).sum() / r.mask.sum() for r in regions]
    assert sorted(centres) == pytest.approx([0.125, 0.475, 0.825], abs=0.01)
    first, *others = regions
    assert first.name == "squeeze_fold"
    words = ["upper" if c > centres[0] else "lower" for c in centres[1:]]
    expected = [f"squeeze_fold_{w}" + ("2" if words[:k].count(w) else "")
                for k, w in enumerate(words)]
    assert [r.name for r in others] == expected



def test_a_region_is_named_for_what_folds_it_not_for_a_mouth_shifted_whole():
    """``mouthRight`` shifts the whole mouth and compresses the strip most; the frown that
    folds it too names the layer, while the driver's strongest stays ``mouthRight``."""
    head = plane_head({"mouthRight": squeeze(0.6, 0.7, 0.75), "frown": squeeze(0.6, 0.7, 0.85)})
    [region] = find_regions(face_strain(head))
    assert region.name == "frown_fold_L"
    assert region.shapes == ("mouthRight", "frown")
    [alone] = find_regions(face_strain(plane_head({"mouthRight": squeeze(0.6, 0.7, 0.75)})))
    assert alone.name == "mouthRight_fold_L"


def test_a_region_of_too_few_triangles_is_left_out():
    """A strip one grid column wide (two triangles a row, 80 in all) is a region, unless
    the least a region may span is raised past it; a wider one stays."""
    head = plane_head({"thin": squeeze(0.6, 0.625, 0.8), "wide": squeeze(0.2, 0.3, 0.8)})
    assert sorted(r.name for r in find_regions(face_strain(head))) == ["thin_fold_L",
                                                                      "wide_fold_R"]
    told: list[str] = []
    kept = find_regions(face_strain(head), RegionParams(min_triangles=100), report=told.append)
    assert [r.name for r in kept] == ["wide_fold_R"]
    [line] = told
    assert line.startswith("left out, spanning under 100 triangles: thin's (")
    with pytest.raises(InputError, match="region min_triangles must be a number >= 0"):
        RegionParams(min_triangles=-1)
