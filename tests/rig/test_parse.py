"""The rig schema: input spellings, drivers through the rig, poses, the problems a rig can
have (each at its exact line and column), and the shipped configs. The files a rig names:
engine/test_rigfiles.py."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from facerig.errors import InputError
from facerig.curves.names import ARKIT_BLENDSHAPES
from facerig.rig import RigError, load_rig, parse_rig

from support.paths import ROOT
from support.rig import rig_of


CONFIGS = ROOT / "configs"
WRINKLE_LAYERS = ["forehead_raise", "brow_furrow", "crows_feet_L", "crows_feet_R", "nose_wrinkle",
                  "nasolabial_L", "nasolabial_R", "lip_purse", "chin", "neck"]


def problems_of(text: str, path: str | Path = "rig.yaml") -> list[tuple[int, int, str]]:
    with pytest.raises(RigError) as caught:
        rig_of(text, path)
    return [(p.line, p.column, p.message) for p in caught.value.problems]


MINIMAL = """
base: {normal: base.png}
layers:
  - name: furrow
    maps: {normal: furrow.png}
    weight: {max: [BrowDownLeft, browDown_R], gain: 0.5}
"""


def test_spellings_are_canonical() -> None:
    rig = rig_of(MINIMAL)
    assert rig.inputs == ["browDownLeft", "browDownRight"]
    assert rig.method == "compound" and rig.convention == "gl" and rig.name == "rig"
    weights = rig.evaluate({"EyeBlinkLeft": [1.0, 1.0], "browDownLeft": [0.4, 1.0],
                            "BrowDownRight": [0.8, 0.2]})
    np.testing.assert_allclose(weights["furrow"], [0.4, 0.5])


def test_paths_resolve_against_the_rig_folder(tmp_path: Path) -> None:
    rig = rig_of(MINIMAL, tmp_path / "sub" / "rig.yaml")
    assert rig.base["normal"].path == tmp_path / "sub" / "base.png"
    assert rig.files == [tmp_path / "sub" / "base.png", tmp_path / "sub" / "furrow.png"]


FULL = """
name: demo
method: udk
custom_inputs:
  jawSigned: [-1, 1]
  squash: [0, 1]
base: {normal: base.png, albedo: base_albedo.png}
drivers:
  brow: {sum: [browInnerUp, {input: AU4, gain: -1}]}
  mean_brow: {sum: [brow, squash], gain: 0.5}
layers:
  - name: top
    order: 5
    maps: {normal: top.png}
    weight: {input: furrow, gain: 0.5}
  - name: raise
    maps: {normal: raise.png, roughness: raise_r.png, cavity: raise_c.png}
    mask: masks.png:G
    weight: {input: brow, side: positive, curve: [[0, 0], [0.5, 0.25], [1, 1]]}
  - name: furrow
    maps: {normal: furrow.png, albedo: furrow_albedo.png}
    mask: {file: masks.png, channel: 2}
    weight: {input: brow, side: negative, remap: {from: [0.2, 0.6]}, ease: true}
  - name: jaw
    maps: {normal: jaw.png}
    range: [-1, 1]
    weight: {input: jawSigned, gamma: 2}
poses:
  neutral: {}
  raised: {BrowInnerUp: 1.0}
  cross: {AU04: 0.5, jawSigned: -0.5}
"""


def test_full_rig_by_hand() -> None:
    rig = rig_of(FULL)
    assert rig.method == "udn" and rig.name == "demo"
    assert [layer.name for layer in rig.layers] == ["raise", "furrow", "jaw", "top"]
    assert rig.layers[0].mask.index == 1 and rig.layers[1].mask.index == 2
    assert set(rig.inputs) == {"browInnerUp", "AU4", "squash", "jawSigned"}
    weights = rig.evaluate({"browInnerUp": [0.75, 0.0, 0.2], "AU4": [0.0, 0.5, 0.2],
                            "jawSigned": [-0.5, 0.5, 1.0]})
    # brow = 0.75, -0.5, 0: raise on the curve: 0.25 + (0.75 - 0.5) / 0.5 * 0.75 = 0.625
    np.testing.assert_allclose(weights["raise"], [0.625, 0.0, 0.0])
    # furrow: t = (0.5 - 0.2) / 0.4 = 0.75 -> smoothstep 0.84375
    np.testing.assert_allclose(weights["furrow"], [0.0, 0.84375, 0.0])
    np.testing.assert_allclose(weights["jaw"], [-0.25, 0.25, 1.0])
    np.testing.assert_allclose(weights["top"], [0.0, 0.421875, 0.0])
    assert rig.pose_weights("raised")["raise"] == pytest.approx(1.0)
    cross = rig.pose_weights("cross")
    assert cross["furrow"] == pytest.approx(0.84375) and cross["jaw"] == pytest.approx(-0.25)
    assert all(w == 0 for w in rig.pose_weights("neutral").values())


def test_inputs_and_files_follow_the_stack_order() -> None:
    rig = rig_of("""
        base: {normal: base.png}
        layers:
          - {name: late, order: 1, maps: {normal: late.png}, weight: jawOpen}
          - {name: early, maps: {normal: early.png}, weight: mouthClose}
    """)
    assert rig.inputs == ["mouthClose", "jawOpen"]
    assert [path.name for path in rig.files] == ["base.png", "early.png", "late.png"]


def test_weights_are_clipped_to_the_layer_range() -> None:
    rig = rig_of(MINIMAL)
    np.testing.assert_allclose(rig.evaluate({"browDownLeft": [3.0, -1.0]})["furrow"], [1.0, 0.0])


def test_unknown_pose_lists_the_poses() -> None:
    with pytest.raises(InputError, match=r"unknown pose 'rased' \(poses: neutral, raised, "
                                         r"cross\); did you mean 'raised'\?"):
        rig_of(FULL).pose_weights("rased")


def test_conflicting_spellings_of_one_input() -> None:
    with pytest.raises(InputError, match="browDownLeft"):
        rig_of(MINIMAL).evaluate({"browDownLeft": [0.1], "BrowDownLeft": [0.2]})


# --- problems, each at its line and column -----------------------------------------------

def test_unknown_input_with_did_you_mean() -> None:
    [(line, column, message)] = problems_of("""
        base: {normal: base.png}
        layers:
          - name: a
            maps: {normal: a.png}
            weight: {max: [browInnerUp, browInerUp]}
    """)
    assert (line, column) == (5, 33)
    assert "unknown input 'browInerUp'" in message and "did you mean 'browInnerUp'" in message


def test_unknown_keys_with_did_you_mean() -> None:
    problems = problems_of("""
        base: {normal: base.png}
        layer:
          - name: a
        layers:
          - name: a
            mapps: {normal: a.png}
            weight: {input: jawOpen, gian: 2}
    """)
    assert [(line, column) for line, column, _ in problems] == [(2, 1), (5, 5), (6, 5), (7, 30)]
    messages = [m for _, _, m in problems]
    assert "unknown key 'layer'" in messages[0] and "did you mean 'layers'" in messages[0]
    assert "has no maps" in messages[1]
    assert "unknown key 'mapps'" in messages[2] and "did you mean 'maps'" in messages[2]
    assert "unknown key 'gian'" in messages[3] and "did you mean 'gain'" in messages[3]


def test_layer_without_a_normal_map() -> None:
    [(line, column, message)] = problems_of("""
        base: {normal: base.png}
        layers:
          - name: a
            maps:
              albedo: a.png
            weight: jawOpen
    """)
    assert (line, column) == (5, 7) and "has no normal map" in message


def test_driver_cycle() -> None:
    problems = problems_of("""
        base: {normal: base.png}
        drivers:
          one: {max: [jawOpen, two]}
          two: {input: three, gain: 0.5}
          three: one
        layers:
          - name: a
            maps: {normal: a.png}
            weight: one
    """)
    assert [(line, column) for line, column, _ in problems] == [(5, 10)]
    assert problems[0][2] == "driver cycle: one -> two -> three -> one"


def test_layer_referring_to_itself_is_a_cycle() -> None:
    [(line, column, message)] = problems_of("""
        base: {normal: base.png}
        layers:
          - name: a
            maps: {normal: a.png}
            weight: {sum: [jawOpen, a]}
    """)
    assert (line, column, message) == (5, 29, "driver cycle: a -> a")


def test_weights_outside_their_range() -> None:
    problems = problems_of("""
        base: {normal: base.png}
        layers:
          - name: gained
            maps: {normal: a.png}
            weight: {input: jawOpen, gain: 1.5}
          - name: constant
            maps: {normal: b.png}
            weight: 1.2
          - name: summed
            maps: {normal: c.png}
            range: [0, 0.5]
            weight:
              sum: [mouthSmileLeft, mouthSmileRight]
              gain: 0.5
    """)
    assert [(line, column) for line, column, _ in problems] == [(5, 13), (8, 13), (13, 7)]
    assert "can reach [0, 1.5], outside its range [0, 1]" in problems[0][2]
    assert "can reach [1.2, 1.2]" in problems[1][2]
    assert "outside its range [0, 0.5]" in problems[2][2]


def test_bad_values_and_shapes() -> None:
    problems = problems_of("""
        method: compund
        convention: directx
        base: {normal: base.png}
        layers:
          - name: a
            maps: {normal: a.png}
            range: [1, 0]
            mask: {file: m.png, channel: Q}
            weight:
              input: jawOpen
              remap: {from: [0.5, 0.5]}
              gamma: 0
              curve: [[0, 0], [0.5, 1], [0.4, 1]]
              side: up
              clamp: 3
          - name: a
            maps: {normal: b.png}
            weight: [jawOpen]
    """)
    where = [(line, column) for line, column, _ in problems]
    assert where == [(1, 9), (2, 13), (7, 12), (8, 34), (11, 21), (12, 14), (13, 33),
                     (14, 13), (15, 14), (16, 5), (18, 13)]
    text = "\n".join(m for _, _, m in problems)
    for expected in ("unknown blend method 'compund'", "convention 'directx'", "reversed",
                     "channel must be R, G, B, A", "is empty", "gamma must be above 0",
                     "must increase: 0.4 follows 0.5", "side must be positive or negative",
                     "pair [a, b]", "defined twice", "is a list"):
        assert expected in text


def test_list_as_weight_and_two_sources() -> None:
    problems = problems_of("""
        base: {normal: base.png}
        layers:
          - name: a
            maps: {normal: a.png}
            weight: [jawOpen]
          - name: b
            maps: {normal: b.png}
            weight: {input: jawOpen, max: [jawOpen]}
    """)
    assert [(line, column) for line, column, _ in problems] == [(5, 13), (8, 30)]
    assert "is a list" in problems[0][2] and "two sources" in problems[1][2]


def test_poses_inputs_and_ranges() -> None:
    problems = problems_of("""
        custom_inputs: [squint, browInnerUp]
        base: {normal: base.png}
        layers:
          - name: a
            maps: {normal: a.png}
            weight: squint
        poses:
          joy: {mouthSmileLeft: 1.5, mouthSmile_L: 0.5, mouthSmilLeft: 1}
          odd: {squint: yes}
    """)
    where = [(line, column) for line, column, _ in problems]
    assert where == [(1, 25), (8, 25), (8, 30), (8, 49), (9, 17)]
    assert "standard input 'browInnerUp'" in problems[0][2]
    assert "mouthSmileLeft = 1.5 is outside its range [0, 1]" in problems[1][2]
    assert "sets 'mouthSmileLeft' twice" in problems[2][2]
    assert "did you mean 'mouthSmileLeft'" in problems[3][2]
    assert "must be a finite number" in problems[4][2]


def test_names_that_are_inputs() -> None:
    problems = problems_of("""
        base: {normal: base.png}
        drivers:
          jawOpen: mouthClose
          shared: mouthClose
        layers:
          - name: shared
            maps: {normal: a.png}
            weight: 0
    """)
    assert [(line, column) for line, column, _ in problems] == [(3, 3), (6, 11)]
    assert "also an input name" in problems[0][2] and "already a driver name" in problems[1][2]


def test_yaml_syntax_error_position() -> None:
    [(line, column, message)] = problems_of("""
        base: {normal: base.png}
        layers:
          - name: a
            weight: {max: [jawOpen, mouthClose}
    """)
    assert line == 4 and "not valid YAML" in message


def test_duplicate_keys_and_empty_file() -> None:
    problems = problems_of("""
        base: {normal: base.png}
        base: {normal: other.png}
        layers: []
    """)
    assert [(line, column) for line, column, _ in problems] == [(2, 1), (3, 9)]
    assert problems_of("# nothing\n") == [(1, 1, "the rig file is empty")]


def test_error_message_names_file_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("base: {normal: b.png}\nlayers:\n  - name: a\n    maps: {normal: a.png}\n"
                    "    weight: jawOpn\n")
    with pytest.raises(RigError, match=rf"^{path}:5:13: unknown input 'jawOpn'"):
        load_rig(path)
    with pytest.raises(InputError, match="does not exist"):
        load_rig(tmp_path / "missing.yaml")


# --- the shipped configs ------------------------------------------------------------------

@pytest.mark.parametrize("name", ["arkit52", "facs"])
def test_arkit_and_facs_drive_the_same_layers(name: str) -> None:
    rig = load_rig(CONFIGS / f"{name}.yaml")
    assert [layer.name for layer in rig.layers] == WRINKLE_LAYERS
    assert {"joy", "anger", "surprise", "sadness", "disgust", "fear"} <= set(rig.poses)
    for layer in rig.layers:
        assert layer.maps["normal"].path == CONFIGS.parent / "maps" / "layers" / \
            f"{layer.name}_normal.png"
        assert layer.mask.file.path.name == f"{layer.name}.png"
    surprise = rig.pose_weights("surprise")
    assert surprise["forehead_raise"] == pytest.approx(1.0)
    assert surprise["brow_furrow"] == 0
    joy = rig.pose_weights("joy")
    assert joy["nasolabial_L"] > 0.5 and joy["nasolabial_R"] > 0.5 and joy["brow_furrow"] == 0
    assert rig.pose_weights("anger")["brow_furrow"] == pytest.approx(1.0)
    assert all(w == 0 for w in rig.pose_weights("neutral").values())


def test_arkit_rig_reads_only_arkit_names() -> None:
    assert set(load_rig(CONFIGS / "arkit52.yaml").inputs) <= set(ARKIT_BLENDSHAPES)
    assert all(name.startswith("AU") for name in load_rig(CONFIGS / "facs.yaml").inputs)


def test_metahuman_rig_carries_metahuman_s_zones_masks_and_multipliers() -> None:
    rig = load_rig(CONFIGS / "metahuman.yaml")
    by_name = {layer.name: layer for layer in rig.layers}
    zones = {"wm1": 19, "wm2": 10, "wm3": 12}
    assert {wm: sum(n.startswith(wm + "_") for n in by_name) for wm in zones} == zones
    assert len({layer.mask.file.path for layer in rig.layers}) == 37
    assert "wm2_squintOuter_L" not in by_name and "wm1_jawOpen" in by_name
    for name, layer in by_name.items():
        wm, zone = name.split("_", 1)
        mask = f"wm13_{zone}" if zone.startswith("lips_") else name
        assert layer.maps["normal"].path.name == f"{wm}_normal.png"
        assert layer.mask.file.path.name == f"head_{mask}_msk.png" and layer.mask.channel is None
        assert layer.weight.name == f"head_{wm}_normal_head_{mask}"  # MetaHuman's multiplier
    assert by_name["wm1_lips_UL"].mask == by_name["wm3_lips_UL"].mask
    joy = rig.pose_weights("joy")
    assert joy["wm3_smile_L"] > 0.5 and joy["wm2_browsDown_L"] == 0
    assert rig.pose_weights("kiss")["wm1_purse_UL"] == 1.0


def test_layer_modes_parse_and_default_to_multiply():
    rig = parse_rig(
        "base: {normal: a.png}\n"
        "layers:\n"
        "  - {name: x, maps: {normal: b.png, albedo: c.png}, weight: jawOpen,\n"
        "     modes: {albedo: lerp, cavity: add}}\n"
        "  - {name: y, maps: {normal: b.png}, weight: jawOpen}\n"
    )
    x, y = rig.layers
    assert (x.mode("albedo"), x.mode("cavity"), x.mode("roughness")) == ("lerp", "add", "multiply")
    assert y.mode("albedo") == "multiply"


def test_unknown_layer_mode_is_placed_with_a_suggestion():
    with pytest.raises(RigError) as info:
        parse_rig("base: {normal: a.png}\nlayers:\n"
                  "  - {name: x, maps: {normal: b.png}, weight: jawOpen, modes: {albedo: lerpp}}\n")
    (problem,) = info.value.problems
    assert (problem.line, problem.column) == (3, 71)
    assert "mode 'lerpp' is not one of multiply, lerp, overlay, add; did you mean 'lerp'?" in problem.message


def test_range_proof_is_sound_under_float_overflow():
    """A product of huge constants overflows to inf: validate must refuse it, not pass it."""
    with pytest.raises(RigError) as info:
        parse_rig("base: {normal: a.png}\n"
                  "drivers:\n  huge: {product: [1.0e+200, 1.0e+200, jawOpen]}\n"
                  "layers:\n"
                  "  - {name: x, maps: {normal: b.png}, weight: {input: huge, clamp: [0, 1]}}\n")
    (problem,) = info.value.problems
    assert (problem.line, problem.column) == (3, 19)  # at the product
    assert "driver 'huge' can overflow" in problem.message


def test_non_finite_inputs_are_refused_not_turned_into_nan_weights():
    rig = parse_rig("base: {normal: a.png}\nlayers:\n"
                    "  - {name: x, maps: {normal: b.png}, weight: {input: jawOpen, clamp: true}}\n")
    for bad in (np.nan, np.inf, -np.inf):
        with pytest.raises(InputError, match=r"input 'jawOpen' is (nan|inf|-inf) at frame index 1"):
            rig.evaluate({"jawOpen": [0.0, bad, 0.5]})
    assert np.isfinite(rig.evaluate({"jawOpen": [0.0, 1e308, 0.5]})["x"]).all()


def test_resource_bombs_in_a_rig_are_refused_with_the_limit(tmp_path):
    from facerig.rig.parse import RIG_LIMIT

    huge = tmp_path / "huge.yaml"
    huge.write_bytes(b"# " + b"x" * RIG_LIMIT + b"\n")
    with pytest.raises(InputError, match="larger than the 16 MiB limit for rig file"):
        load_rig(huge)
    lines = ["base: {normal: a.png}", "drivers:", "  d0: &d0 {sum: [jawOpen, jawOpen]}"]
    lines += [f"  d{i}: &d{i} {{sum: [*d{i - 1}, *d{i - 1}]}}" for i in range(1, 40)]
    lines += ["layers:", "  - {name: x, maps: {normal: b.png}, weight: {input: d39, clamp: true}}"]
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text("\n".join(lines) + "\n")
    with pytest.raises(RigError, match=r"bomb.yaml:\d+:\d+: expands to more than 1000000 values"):
        load_rig(bomb)
    deep = tmp_path / "deep.yaml"
    deep.write_text("base: {normal: a.png}\nlayers:\n  - {name: x, maps: {normal: b.png}, weight: "
                    + "{sum: [" * 40 + "jawOpen" + "]}" * 40 + "}\n")
    with pytest.raises(RigError, match="nested deeper than the 64-level limit"):
        load_rig(deep)


def test_a_shapes_section_drives_head_shapes_and_is_checked() -> None:
    rig = rig_of(MINIMAL + "shapes:\n  lipsTogether: {input: mouthClose, gain: 0.5}\n"
                           "  browInnerUp_L: furrow\n")
    assert list(rig.shapes) == ["lipsTogether", "browInnerUp_L"]
    assert "mouthClose" in rig.inputs
    shapes = rig.evaluate_shapes({"MouthClose": [0.0, 1.0], "browDownLeft": [1.0, 0.0]})
    np.testing.assert_allclose(shapes["lipsTogether"], [0.0, 0.5])
    np.testing.assert_allclose(shapes["browInnerUp_L"], [0.5, 0.0])
    problems = problems_of(MINIMAL + "shapes:\n  jawDrop: jawOpn\n  jawDrop: jawOpen\n")
    assert [line for line, _, _ in problems] == [7, 8]
    assert "unknown input 'jawOpn'" in problems[0][2] and "given twice" in problems[1][2]


UDIM_RIG = """
base: {normal: base.<UDIM>.exr}
layers:
  - name: raise
    maps: {normal: raise.<UDIM>.exr}
    mask: mask.<UDIM>.png:G
    weight: browInnerUp
  - name: squint
    maps: {normal: squint.exr}
    weight: eyeSquintLeft
"""


def touch(folder: Path, *names: str) -> None:
    """Empty files: a rig's tiles are found by name; their pixels are the engine's to read."""
    for name in names:
        (folder / name).touch()


def test_udim_paths_take_the_tiles_on_disk(tmp_path: Path) -> None:
    touch(tmp_path, "base.1001.exr", "base.1002.exr", "base.1011.exr", "raise.1002.exr",
          "mask.1002.png", "squint.exr", "base.1001.exr.bak", "notes.txt")
    rig = rig_of(UDIM_RIG, tmp_path / "rig.yaml")
    assert rig.tiles == (1001, 1002, 1011)
    assert rig.layers[0].maps["normal"].tiles == (1002,)
    alone = rig.tile(1001)  # raise has no tile 1001: no maps, no mask there
    assert alone.tiles == () and alone.layers[0].maps == {} and alone.layers[0].mask is None
    assert alone.base["normal"].path == tmp_path / "base.1001.exr"
    assert alone.layers[1].maps["normal"].path == tmp_path / "squint.exr"  # every tile's
    assert rig.tile(1002).layers[0].mask.file.path == tmp_path / "mask.1002.png"
    assert rig.tile(1002).layers[0].mask.index == 1
    assert alone.evaluate({"browInnerUp": 1.0}) == rig.evaluate({"browInnerUp": 1.0})
    assert list(rig.per_tile()) == [1001, 1002, 1011]
    assert rig.files == [tmp_path / name for name in (
        "base.1001.exr", "squint.exr", "base.1002.exr", "raise.1002.exr", "mask.1002.png",
        "base.1011.exr")]
    with pytest.raises(InputError, match=r"no tile 1003; its tiles are 1001, 1002, 1011"):
        rig.tile(1003)
    plain = rig_of(MINIMAL, tmp_path / "plain.yaml")
    assert plain.tiles == () and list(plain.per_tile()) == [None]


def test_a_layer_tile_the_base_lacks_is_refused_naming_file_and_tile(tmp_path: Path) -> None:
    touch(tmp_path, "base.1001.exr", "raise.1001.exr", "raise.1003.exr", "mask.1001.png",
          "mask.1003.png", "squint.exr")
    with pytest.raises(RigError) as caught:
        rig_of(UDIM_RIG, tmp_path / "rig.yaml")
    assert [(p.line, p.column, p.message) for p in caught.value.problems] == [
        (4, 20, f"{tmp_path / 'base.1003.exr'}: does not exist: the base normal map has no "
                f"tile 1003, which layer 'raise' normal map {tmp_path / 'raise.1003.exr'} has")]


def test_each_map_of_a_layer_has_every_tile_where_the_layer_is(tmp_path: Path) -> None:
    touch(tmp_path, "base.1001.exr", "base.1002.exr", "raise.1001.exr", "raise.1002.exr",
          "mask.1001.png", "squint.exr")
    text = UDIM_RIG.replace("{normal: base.<UDIM>.exr}",
                            "{normal: base.<UDIM>.exr, albedo: skin.<UDIM>.png}")
    touch(tmp_path, "skin.1002.png")
    problems = problems_of(text, tmp_path / "rig.yaml")
    assert problems == [
        (1, 41, f"{tmp_path / 'skin.1001.png'}: does not exist: base albedo has no tile 1001, "
                f"which the base normal map has"),
        (5, 11, f"{tmp_path / 'mask.1002.png'}: does not exist: layer 'raise' mask has no "
                f"tile 1002, which the layer's normal map has")]


@pytest.mark.parametrize("files, text, message", [
    ((), UDIM_RIG, "base.<UDIM>.exr: no tile exists (looked for {tmp}/base.1001.exr to "
                   "base.1100.exr)"),
    (("base.1001.exr", "base.1101.exr", "raise.1001.exr", "mask.1001.png", "squint.exr"),
     UDIM_RIG, "base.<UDIM>.exr: base.1101.exr is no UDIM tile; tiles are 1001 to 1100"),
    (("base.exr", "raise.1001.exr", "mask.1001.png", "squint.exr"),
     UDIM_RIG.replace("base.<UDIM>.exr", "base.exr"),
     "layer 'raise' normal {tmp}/raise.<UDIM>.exr is per UDIM tile but the base normal map "
     "{tmp}/base.exr is not; name its tiles with <UDIM> too"),
    (("base.1001.exr",), "base: {normal: base.%(UDIM)d.exr}\nlayers: [{name: a, maps: "
                         "{normal: base.1001.exr}, weight: 0}]",
     "base.%(UDIM)d.exr: write the UDIM tile as <UDIM>"),
    (("base.1001.exr",), "base: {normal: <UDIM>/base.<UDIM>.exr}\nlayers: [{name: a, maps: "
                         "{normal: base.1001.exr}, weight: 0}]",
     "<UDIM>/base.<UDIM>.exr: <UDIM> must be in the file name, once"),
])
def test_udim_paths_that_name_no_tile(tmp_path: Path, files: tuple[str, ...], text: str,
                                      message: str) -> None:
    touch(tmp_path, *files)
    found = [m for _, _, m in problems_of(text, tmp_path / "rig.yaml")]
    assert any(m.endswith(message.replace("{tmp}", str(tmp_path))) for m in found), found


# --- tension mode: head, weights_from and a layer's tension --------------------------------

TENSION = """
    head: ../heads/ict
    weights_from: tension
    base: {normal: base.png}
    layers:
      - name: smile_L
        maps: {normal: smile.png}
        weight: {input: mouthSmileLeft, gain: 0.8, clamp: true}
        tension: {gain: 2.5}
      - name: blink
        maps: {normal: blink.png}
        weight: eyeBlinkLeft
"""


def test_tension_keys_are_read(tmp_path: Path) -> None:
    rig = rig_of(TENSION, tmp_path / "rigs" / "face.yaml")
    assert rig.head.path == tmp_path / "heads" / "ict"
    assert rig.weights_from == "tension"
    assert [layer.name for layer in rig.tension_layers] == ["smile_L"]
    assert rig.tension_layers[0].tension.gain == 2.5
    assert rig.layers[1].tension is None
    # the drivers are kept: poses and game engines read them
    np.testing.assert_allclose(rig.evaluate({"mouthSmileLeft": [0.5]})["smile_L"], [0.4])


def test_drivers_are_the_default_weight_source() -> None:
    rig = rig_of(MINIMAL)
    assert rig.weights_from == "drivers" and rig.head is None and rig.tension_layers == ()


def test_tension_problems_are_placed() -> None:
    problems = problems_of("""
        weights_from: tenson
        base: {normal: base.png}
        layers:
          - name: a
            maps: {normal: a.png}
            weight: jawOpen
            tension: {gain: -1}
          - name: b
            maps: {normal: b.png}
            weight: jawOpen
            tension: {gian: 2}
          - name: c
            maps: {normal: c.png}
            weight: jawOpen
            tension: {gain: lots}
    """)
    assert [(line, column) for line, column, _ in problems] == [(1, 15), (7, 21), (11, 14),
                                                                  (11, 15), (15, 21)]
    messages = [message for _, _, message in problems]
    assert "weights_from 'tenson' is not one of drivers, tension" in messages[0]
    assert "did you mean 'tension'" in messages[0]
    assert "layer 'a' tension gain must be above 0" in messages[1]
    assert "layer 'b' tension has no 'gain'" in messages[2]
    assert "unknown key 'gian'" in messages[3] and "did you mean 'gain'" in messages[3]
    assert "layer 'c' tension gain" in messages[4]


def test_tension_mode_needs_a_head_and_a_tension_layer() -> None:
    problems = problems_of("""
        base: {normal: base.png}
        weights_from: tension
        layers:
          - {name: a, maps: {normal: a.png}, weight: jawOpen}
    """)
    assert [(line, column) for line, column, _ in problems] == [(2, 15), (2, 15)]
    assert "give head: PATH" in problems[0][2]
    assert "no layer has tension: {gain: G}" in problems[1][2]
