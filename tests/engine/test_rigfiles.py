"""A rig's files: every file it names checked (each problem at the rig's line and column,
with the YAML's problems in one error), poses composited from them equal to blend_stack,
and the shipped configs' files where the demo maps exist."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.maps.blend import blend_stack, method_names
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_normals, write_normals
from facerig.rig import RigError, load_rig
from facerig.engine.rigfiles import check_files, pose_normals, poses_normals, validate_rig

from support.paths import ROOT
from support.rig import rig_of


CONFIGS = ROOT / "configs"


# --- the files a rig names ---------------------------------------------------------------

def tilted(size: int, x: float) -> np.ndarray:
    n = np.zeros((size, size, 3), dtype=np.float32)
    n[..., 0], n[..., 2] = x, np.sqrt(1 - x * x)
    return n


def write_stack(folder: Path, size: int, base_tilt: float, masks: np.ndarray) -> None:
    """The maps STACK names: a base, the layers raise and furrow, a 3-channel mask."""
    write_normals(folder / "base.png", tilted(size, base_tilt))
    write_normals(folder / "raise.png", tilted(size, -0.5))
    write_normals(folder / "furrow.png", tilted(size, 0.6))
    write_image(folder / "masks.png", masks, bits=8)


@pytest.fixture
def maps(tmp_path: Path) -> Path:
    """Small maps: a base, two layers, a 3-channel mask, one of another size."""
    rng = np.random.default_rng(3)
    write_stack(tmp_path, 8, 0.2, rng.random((8, 8, 3)))
    write_image(tmp_path / "small.png", rng.random((4, 4)), bits=8)
    return tmp_path


STACK = """
method: {method}
base: {{normal: base.png}}
layers:
  - name: raise
    maps: {{normal: raise.png}}
    mask: masks.png:G
    weight: browInnerUp
  - name: furrow
    maps: {{normal: furrow.png}}
    mask: {{file: masks.png, channel: B}}
    weight: {{max: [browDownLeft, browDownRight]}}
poses:
  neutral: {{}}
  both: {{browInnerUp: 0.5, browDownLeft: 0.75}}
"""


def test_files_all_good(maps: Path) -> None:
    path = maps / "rig.yaml"
    path.write_text(STACK.format(method="compound"))
    rig = validate_rig(path)
    assert check_files(rig) == []


def test_file_problems_at_their_positions(maps: Path) -> None:
    text = """
        base: {normal: base.png, albedo: nowhere.png}
        layers:
          - name: a
            maps: {normal: raise.png, cavity: small.png}
            mask: {file: masks.png, channel: A}
            weight: browInnerUp
          - name: b
            maps: {normal: furrow.png}
            mask: masks.png:3
            weight: browInnerUp
    """
    rig = rig_of(text, maps / "rig.yaml")
    found = [(p.line, p.column, p.message) for p in check_files(rig)]
    where = [(line, column) for line, column, _ in found]
    assert where == [(1, 34), (4, 39), (5, 38), (9, 21)]
    assert "nowhere.png: does not exist" in found[0][2]
    assert "small.png is 4x4 but the base normal map" in found[1][2]
    assert "channel 'A' does not exist" in found[2][2] and "has 3 (R, G, B)" in found[2][2]
    assert "channel 3 does not exist" in found[3][2]
    # the whole file at once: YAML problems and file problems in one error
    (maps / "rig.yaml").write_text(textwrap.dedent(text).lstrip("\n") + "    gain: 2\n")
    with pytest.raises(RigError) as caught:
        validate_rig(maps / "rig.yaml")
    assert len(caught.value.problems) == 5


def test_pose_matches_blend_stack(maps: Path) -> None:
    path = maps / "rig.yaml"
    path.write_text(STACK.format(method="whiteout"))
    rig = load_rig(path)
    got = pose_normals(rig, "both")
    masks = read_image(maps / "masks.png")
    expected = blend_stack(
        read_normals(maps / "base.png"),
        [read_normals(maps / "raise.png"), read_normals(maps / "furrow.png")],
        "whiteout", weights=[0.5, 0.75], masks=[masks[..., 1], masks[..., 2]],
    )
    np.testing.assert_allclose(got, expected, atol=1e-6)
    assert not np.allclose(got, read_normals(maps / "base.png"), atol=1e-3)
    # all poses at once, each map read once, give each pose's own map
    together = poses_normals(rig, list(rig.poses))
    assert list(together) == list(rig.poses)
    for pose, normals in together.items():
        np.testing.assert_array_equal(normals, pose_normals(rig, pose))


@settings(max_examples=9, deadline=None)
@given(st.sampled_from(method_names()))
def test_all_zero_pose_leaves_the_base(method: str) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        write_stack(folder, 4, 0.3, np.ones((4, 4, 3)))
        (folder / "rig.yaml").write_text(STACK.format(method=method))
        rig = load_rig(folder / "rig.yaml")
        np.testing.assert_array_equal(pose_normals(rig, "neutral"), read_normals(folder / "base.png"))


@pytest.mark.parametrize("name", ["arkit52", "facs", "metahuman"])
def test_configs_files_when_the_demo_maps_exist(name: str) -> None:
    if not (CONFIGS.parent / "maps" / "base_normal.png").exists():
        pytest.skip("demo maps not generated")
    assert check_files(load_rig(CONFIGS / f"{name}.yaml")) == []


def test_a_pose_in_each_udim_tile_is_the_pose_of_that_tile_s_maps(tmp_path: Path) -> None:
    from facerig.engine.rigfiles import pose_tiles
    from support.udim import write_udim_rig

    rig = load_rig(write_udim_rig(tmp_path)[0])
    tiles = pose_tiles(rig, "raised")
    assert list(tiles) == [1001, 1002]
    for tile, normals in tiles.items():
        plain = load_rig(tmp_path / f"tile{tile}.yaml")
        np.testing.assert_array_equal(normals, pose_normals(plain, "raised"))
    assert not np.array_equal(tiles[1001], tiles[1002])
    plain = load_rig(tmp_path / "tile1001.yaml")
    np.testing.assert_array_equal(pose_tiles(plain, "raised")[None],
                                  pose_normals(plain, "raised"))


def test_validate_lists_a_udim_rig_s_tiles(tmp_path: Path, capsys) -> None:
    from facerig.cli import main
    from support.udim import write_udim_rig

    rig_path, _ = write_udim_rig(tmp_path)
    assert main(["validate", str(rig_path)]) == 0
    printed = capsys.readouterr().out
    assert "  UDIM tiles (2) 1001, 1002\n    layer raise only in 1001\n" in printed
    assert "files (10) all present, readable and each tile's base normal map's size" in printed
    (tmp_path / "masks.1001.png").unlink()
    assert main(["validate", str(rig_path)]) == 2
    assert f"{tmp_path / 'masks.<UDIM>.png'}: no tile exists" in capsys.readouterr().err
