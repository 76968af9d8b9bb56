"""The layer stack: built from arrays or from a rig's files (each read once, only the
channels asked for), every map checked against the base and its region, and the
problems of a rig's files placed at the rig's lines."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from facerig.engine import LayerStack, StackLayer, composite
from facerig.engine.regions import region_of
from facerig.errors import InputError
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, read_normals
from facerig.maps.blend import blend_stack
from facerig.maps.colour import srgb_to_linear
from facerig.maps.modes import mode_stack
from facerig.rig import RigError, load_rig

from support.engine import RIG


def test_a_colour_map_of_another_size_is_refused():
    base = np.zeros((8, 8, 3), np.float32)
    flat = np.zeros((8, 8, 3), np.float32)
    flat[..., 2] = 1
    layer = StackLayer("crease", region_of(None, (8, 8)),
                       {"normal": flat, "albedo": np.ones((4, 8, 3), np.float32)})
    with pytest.raises(InputError, match=r"layer 'crease' albedo map is \(4, 8\) but its "
                                         r"region's box is \(8, 8\)"):
        LayerStack({"normal": flat, "albedo": base}, [layer], method="compound")
    grey = StackLayer("crease", region_of(None, (8, 8)),
                      {"normal": flat, "albedo": np.ones((8, 8), np.float32)})
    stack = LayerStack({"normal": flat, "albedo": base}, [grey], method="compound")
    with pytest.raises(InputError, match="layer 'crease' albedo map has shape"):
        composite(stack, {"crease": 1.0})


def test_stack_from_a_rig_matches_the_files(rig_folder: Path):
    (rig_folder / "rig.yaml").write_text(RIG.format(method="surface", mode="lerp"))
    rig = load_rig(rig_folder / "rig.yaml")
    stack = LayerStack.from_rig(rig)
    assert stack.shape == (70, 90) and stack.channels == ("normal", "albedo", "cavity")
    names = ["base.png", "skin.png", "cavity.png", "masks.png", "raise.png",
             "raise_albedo.png", "furrow.png", "furrow_cavity.png"]
    assert stack.files() == [rig_folder / name for name in names]  # each once
    raised, furrow = stack.layers
    assert raised.region.codes.dtype == np.uint8
    assert (raised.region.rows, raised.region.cols) == (slice(5, 30), slice(10, 40))
    assert furrow.mode("cavity") == "lerp" and raised.mode("albedo") == "multiply"
    frame = composite(stack, rig.pose_weights("both"))
    green, blue = read_mask(rig_folder / "masks.png", "G"), read_mask(rig_folder / "masks.png", "B")
    expected = blend_stack(read_normals(rig_folder / "base.png"),
                           [read_normals(rig_folder / "raise.png"),
                            read_normals(rig_folder / "furrow.png")],
                           "surface", weights=[0.5, 0.75], masks=[green, blue])
    np.testing.assert_allclose(frame["normal"], expected, atol=1e-5)
    skin = srgb_to_linear(read_image(rig_folder / "skin.png"))
    crease = srgb_to_linear(read_image(rig_folder / "raise_albedo.png")[..., :3])
    np.testing.assert_allclose(frame["albedo"], mode_stack(skin, [crease], ["multiply"],
                               weights=[0.5], masks=[green]), atol=1e-6)
    cavity = mode_stack(read_image(rig_folder / "cavity.png")[..., 0],
                        [read_image(rig_folder / "furrow_cavity.png")[..., 0]], ["lerp"],
                        weights=[0.75], masks=[blue])
    np.testing.assert_allclose(frame["cavity"], cavity, atol=1e-6)
    # only what is asked for is read
    normal_only = LayerStack.from_rig(rig, channels=["normal"])
    assert normal_only.channels == ("normal",) and len(normal_only.files()) == 4
    with pytest.raises(InputError, match="the base has no roughness map"):
        LayerStack.from_rig(rig, channels=["roughness"])


def test_stack_problems_name_the_rig_line(rig_folder: Path):
    write_image(rig_folder / "raise_albedo.png", np.ones((70, 90)), bits=8)
    (rig_folder / "furrow.png").unlink()
    (rig_folder / "rig.yaml").write_text(RIG.format(method="rnm", mode="lerp"))
    rig = load_rig(rig_folder / "rig.yaml")
    with pytest.raises(RigError) as caught:
        LayerStack.from_rig(rig)
    found = [(p.line, p.message) for p in caught.value.problems]
    assert found[0][0] == 6 and "raise_albedo.png has 1 channel(s) (R); an albedo map needs" \
        in found[0][1]
    assert found[1][0] == 10 and "furrow.png: does not exist" in found[1][1]


@pytest.mark.parametrize("colour, modes, message", [
    ({"gloss": (np.zeros((4, 4)), [None])}, {}, "'gloss' is not a colour channel"),
    ({"cavity": (np.zeros((4, 4)), [])}, {}, r"1 layer\(s\) but 0 cavity map\(s\) and 1 mode"),
    ({"cavity": (np.zeros((4, 4)), [None])}, {"cavity": ["screen"]},
     "cavity mode 'screen' is not one of multiply, lerp, overlay, add"),
    ({}, {"albedo": ["lerp"]}, "modes for albedo but no albedo maps"),
    ({"cavity": (np.zeros((4, 4)), [np.zeros((4, 5))])}, {},
     r"layer '1' cavity is not the base cavity's shape \(4, 4\)"),
    ({"cavity": (np.zeros((5, 4)), [None])}, {}, "base cavity is not the base's size 4x4"),
])
def test_from_maps_checks_its_colour_maps(colour, modes, message):
    flat = np.zeros((4, 4, 3), np.float32)
    flat[..., 2] = 1
    with pytest.raises(InputError, match=message):
        LayerStack.from_maps(flat, [flat], method="compound", colour=colour, modes=modes)


def test_each_udim_tile_is_the_stack_of_its_own_maps(tmp_path: Path):
    from support.udim import write_udim_rig

    rig = load_rig(write_udim_rig(tmp_path)[0])
    weights = {"raise": 0.8, "squint": 0.6}
    for tile in rig.tiles:
        stack = LayerStack.from_rig(rig.tile(tile), channels=["normal", "albedo"])
        plain = LayerStack.from_rig(load_rig(tmp_path / f"tile{tile}.yaml"),
                                    channels=["normal", "albedo"])
        assert [layer.name for layer in stack.layers] == ["raise", "squint"]  # every weight
        frame = composite(stack, weights)
        expected = composite(plain, {layer.name: weights[layer.name] for layer in plain.layers})
        for kind in ("normal", "albedo"):
            np.testing.assert_array_equal(frame[kind], expected[kind])
    absent = LayerStack.from_rig(rig.tile(1002)).layers[0]  # raise: no maps in tile 1002
    assert absent.region.empty and absent.maps == {}
    with pytest.raises(InputError, match=r"rig.yaml: its maps are UDIM tiles \(1001, 1002\)"):
        LayerStack.from_rig(rig)


def test_udim_problems_name_the_tile_s_file_once(tmp_path: Path):
    from support.udim import write_udim_rig

    rig_path, _ = write_udim_rig(tmp_path)
    write_image(tmp_path / "base_albedo.1002.png", np.zeros((16, 16, 3)), bits=8)
    (tmp_path / "squint.png").write_bytes(b"not an image")  # read in both tiles: told once
    problems = LayerStack.check(load_rig(rig_path))
    assert [(p.line, p.message.split(":")[0]) for p in problems] == [
        (2, f"base albedo {tmp_path / 'base_albedo.1002.png'} is 16x16 but the base normal "
            f"map {tmp_path / 'base.1002.png'} is 32x32"),
        (9, str(tmp_path / "squint.png"))]
