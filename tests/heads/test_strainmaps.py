"""Strain maps of a head's shapes: the values on the texels, the files and their scale,
the warnings users need (overlapping UVs, turned-over and degenerate triangles), and on
the ICT-FaceKit head each left shape's map the mirror image of its right twin's."""

from __future__ import annotations

import json

import numpy as np
import pytest
from support.grids import grid_head

from facerig.errors import InputError
from facerig.heads.strainmaps import PNG_SCALE, HeadStrainMaps, direction_code, write_strain_maps
from facerig.io.images import read_image

STRETCH_U = {"stretchU": lambda p: p * (1.2, 1, 1), "squeezeV": lambda p: p * (1, 0.75, 1)}


def test_each_shape_strain_is_on_every_covered_texel():
    maps = HeadStrainMaps(grid_head(STRETCH_U), 16)
    assert maps.raster.coverage.all()
    stretched = maps.shape("stretchU")
    np.testing.assert_allclose(stretched.stretch, np.log(1.2), atol=1e-6)
    np.testing.assert_allclose(stretched.compression, 0, atol=1e-6)
    squeezed = maps.shape("squeezeV")
    np.testing.assert_allclose(squeezed.compression, -np.log(0.75), atol=1e-6)
    np.testing.assert_allclose(squeezed.direction, np.broadcast_to((0, 1), (16, 16, 2)), atol=1e-6)
    # v doubled is the angle pi: (cos, sin) = (-1, 0)
    np.testing.assert_allclose(direction_code(squeezed.direction)[..., :2],
                               np.broadcast_to((-1, 0), (16, 16, 2)), atol=1e-6)
    assert [s.name for s in maps] == ["stretchU", "squeezeV"]


def test_direction_code_is_the_same_for_a_direction_and_its_opposite():
    angles = np.linspace(0, np.pi, 7)
    unit = np.stack([np.cos(angles), np.sin(angles)], -1)
    np.testing.assert_allclose(direction_code(unit), direction_code(-unit), atol=1e-12)
    np.testing.assert_allclose(direction_code(unit)[:, :2],
                               np.stack([np.cos(2 * angles), np.sin(2 * angles)], -1), atol=1e-12)


@pytest.mark.parametrize("fmt, step", [("png", PNG_SCALE / 65535), ("exr", 1e-7)])
def test_the_files_hold_the_values_at_their_scale(tmp_path, fmt, step):
    maps = HeadStrainMaps(grid_head(STRETCH_U), 16)
    written = write_strain_maps(maps, tmp_path / "out", fmt=fmt, side=4)
    names = sorted(p.name for p in written.files)
    kinds = ("compression", "stretch", "direction")
    assert names == sorted([f"{s}_{k}.1001.{fmt}" for s in STRETCH_U for k in kinds]
                           + ["strain.1001.json"])
    scale = PNG_SCALE if fmt == "png" else 1.0
    stretch = read_image(tmp_path / "out" / f"stretchU_stretch.1001.{fmt}")[..., 0] * scale
    np.testing.assert_allclose(stretch, np.log(1.2), atol=step)
    direction = read_image(tmp_path / "out" / f"squeezeV_direction.1001.{fmt}")
    signed = direction * 2 - 1 if fmt == "png" else direction
    np.testing.assert_allclose(signed, np.broadcast_to((-1, 0, 0), (16, 16, 3)), atol=2 / 65535)
    sidecar = json.loads((tmp_path / "out" / "strain.1001.json").read_text())
    assert sidecar["png_scale"] == PNG_SCALE and sidecar["size"] == [16, 16]
    peak = sidecar["shapes"]["squeezeV"]["max_compression"]
    assert peak == pytest.approx(-np.log(0.75), abs=1e-6)
    assert written.record == sidecar
    assert written.thumbnails["squeezeV"].shape == (4, 4)
    np.testing.assert_allclose(written.thumbnails["squeezeV"], -np.log(0.75), atol=1e-6)


def test_png_values_past_full_scale_are_clipped_and_counted(tmp_path):
    maps = HeadStrainMaps(grid_head({"crush": lambda p: p * (1, np.exp(-2.5 * PNG_SCALE), 1)}), 8)
    write_strain_maps(maps, tmp_path, report=None)
    assert read_image(tmp_path / "crush_compression.1001.png").max() == 1.0
    sidecar = json.loads((tmp_path / "strain.1001.json").read_text())
    assert sidecar["shapes"]["crush"]["clipped"] == {"compression": 64, "stretch": 0}


def test_overlapping_uvs_are_named_and_the_maps_still_written(tmp_path):
    uv = grid_head({}).uv.copy()
    uv[:, 0] = np.minimum(uv[:, 0], 1 - uv[:, 0])  # the right half mirrored onto the left
    head = grid_head(STRETCH_U, uv=uv)
    lines: list[str] = []
    written = write_strain_maps(HeadStrainMaps(head, 32), tmp_path, report=lines.append).files
    overlap = [line for line in lines if "overlap" in line]
    assert len(overlap) == 1 and overlap[0].startswith("warning: grid.obj: ")
    assert "triangles overlap in UV tile 1001" in overlap[0]
    sidecar = json.loads((tmp_path / "strain.1001.json").read_text())
    assert "32 (e.g. 0, 1, 2, 3, 4, ...) triangles" in overlap[0]  # every one, in pairs
    assert sidecar["overlapping"] == {"count": 32, "examples": [0, 1, 2, 3, 4]}
    assert len(written) == 7


def test_a_material_laid_over_the_main_one_is_left_out_and_one_beside_it_kept():
    """The grid's first row of quads (material 1) drawn over the middle; material 2, the
    top row, has UVs of its own."""
    head = grid_head(STRETCH_U)
    faces = head.faces
    rows = (head.positions[faces][..., 1].mean(axis=1))
    materials = np.where(rows < 1, 1, np.where(rows > 3, 2, 0))
    uv = head.uv.copy()
    bottom = np.unique(faces[rows < 1])
    uv[bottom] = uv[bottom] + (0, 0.5)
    head = grid_head(STRETCH_U, uv=uv, materials=materials)
    maps = HeadStrainMaps(head, 32)
    assert maps.materials == ("m0", "m2") and maps.left_out == ("m1",)
    assert set(head.face_material[maps.triangles]) == {0, 2}
    chosen = HeadStrainMaps(head, 32, materials=["m1"])
    assert chosen.materials == ("m1",) and chosen.left_out == ("m0", "m2")


def test_turned_over_and_degenerate_triangles_are_reported_and_give_no_nan(tmp_path):
    def fold(p):
        q = p.copy()
        q[6] = (2.2, 2.2, 0)  # the vertex at (1, 1) pushed past its quad's far corner
        return q

    def collapse(p):
        q = p.copy()
        q[[1, 2]] = q[0]
        return q

    lines: list[str] = []
    written = write_strain_maps(HeadStrainMaps(grid_head({"fold": fold, "collapse": collapse}), 16),
                                tmp_path, fmt="exr", report=lines.append).files
    assert any(line.startswith("warning: fold: turns over ") for line in lines)
    assert "collapse: 2 degenerate triangles skipped (counted as no strain)" in lines
    for path in written[:-1]:
        assert np.isfinite(read_image(path)).all()
    sidecar = json.loads((tmp_path / "strain.1001.json").read_text())
    assert sidecar["shapes"]["collapse"]["degenerate"] == 2
    fold = sidecar["shapes"]["fold"]
    assert fold["flipped"] == len(fold["flipped_examples"]) > 0


@pytest.mark.parametrize("change, message", [
    (lambda h: {"uv": np.zeros_like(h.uv)},
     "grid.obj: none of the 32 triangles in tile 1001 has an area in both 3D and UV; the head "
     "needs a UV layout"),
    (lambda h: {"uv": h.uv + (3, 0)},
     "grid.obj: no triangle's UVs lie in tile 1001 (they lie in 1004)"),
])
def test_a_head_without_a_uv_layout_here_is_an_input_error(change, message):
    from dataclasses import replace

    head = grid_head(STRETCH_U)
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        HeadStrainMaps(replace(head, **change(head)), 16)


@pytest.mark.parametrize("kwargs, message", [
    ({"fmt": "tif"}, "format 'tif': expected one of png, exr"),
    ({"shapes": ["nosuch"]}, "grid.obj: no shape named 'nosuch'"),
])
def test_bad_requests_are_input_errors(tmp_path, kwargs, message):
    with pytest.raises(InputError, match=message):
        write_strain_maps(HeadStrainMaps(grid_head(STRETCH_U), 8), tmp_path, **kwargs)
    assert not list(tmp_path.iterdir())


# The ICT-FaceKit head: the face's tile 1001 is laid out symmetrically about u = 0.5.

#: The least correlation of a left shape's compression map with its right twin's
#: mirrored across u = 0.5, over the texels covered in both; measured 0.984 (eyeLookIn)
#: to 0.9999 (mouthDimple) at 256 x 256. PupilDilate moves only the eyes (no face strain).
MIRROR_CORRELATION = 0.97


@pytest.fixture(scope="module")
def ict_maps(ict_head) -> HeadStrainMaps:
    return HeadStrainMaps(ict_head, 256)


def test_ict_draws_the_face_and_leaves_the_eyes_out(ict_maps):
    assert ict_maps.materials == ("M_Face",)
    assert set(ict_maps.left_out) == {"M_ScleraLeft", "M_IrisLeft", "M_ScleraRight", "M_IrisRight",
                                      "M_EyeBlend", "M_EyeOcclusion"}
    assert len(ict_maps.overlapping) == 0 and ict_maps.rest_degenerate == 0


def test_each_left_shape_mirrors_its_right_twin(ict_maps):
    names = ict_maps.head.shapes.names
    coverage = ict_maps.raster.coverage
    both = coverage & coverage[:, ::-1]
    correlations, unmirrored = {}, {}
    for left in names:
        if not left.endswith("_L") or left.startswith("PupilDilate"):
            continue
        a = ict_maps.shape(left).compression
        b = ict_maps.shape(left[:-2] + "_R").compression
        correlations[left] = np.corrcoef(a[both], b[:, ::-1][both])[0, 1]
        unmirrored[left] = np.corrcoef(a[both], b[both])[0, 1]
    assert len(correlations) == 21
    assert min(correlations.values()) > MIRROR_CORRELATION, correlations
    # the measure can fail: the twin's map as it stands does not match
    assert np.median(list(unmirrored.values())) < 0.5, unmirrored


def test_the_bundled_head_folds_each_side_where_its_shapes_say():
    """maps/head.glb (metres, the character's left at +x and u > 0.5): every *Left shape
    compresses the skin mostly right of u = 0.5, its *Right twin left of it, and
    browInnerUp (one shape for both brows) about the middle."""
    from facerig.heads import load_head
    from facerig.io.bundled import BUNDLED_HEAD_SHAPES

    maps = HeadStrainMaps(load_head(BUNDLED_HEAD_SHAPES), 64)
    assert maps.materials == ("face",) and len(maps.overlapping) == 0
    u = maps.uv_faces[..., 0].mean(axis=1)

    def centre(name: str) -> float:
        return np.average(u, weights=maps.strain(name).compression * maps.plan.area)

    lefts = [n for n in maps.head.shapes.names if n.endswith("Left")]
    assert len(lefts) == 15
    for left in lefts:
        assert centre(left) > 0.52 and centre(left.replace("Left", "Right")) < 0.48, left
    assert abs(centre("browInnerUp") - 0.5) < 0.01
