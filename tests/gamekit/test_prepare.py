"""``prepare`` planned and run on the test rig: exactly the planned files, baked wrinkle
and pose maps equal to the engine's frames, the take as a curve table at the engine rate;
every problem refused before anything is written and a failed write leaving the old
outputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from facerig.engine import LayerStack, composite
from facerig.errors import InputError
from facerig.gamekit import plan_prepare, run_prepare
from facerig.io.images import read_image, write_image
from facerig.maps.colour import linear_to_srgb
from facerig.maps.normals import decode

from support.gamekit import CONFIG, SIZE, make_config


def test_prepare_writes_exactly_the_planned_files(prepared):
    plan, out = prepared
    assert sorted(p.name for p in out.iterdir()) == sorted(plan.files)  # no temporaries left


def test_baked_wrinkle_maps_are_the_group_at_full_weight(prepared):
    plan, out = prepared
    stack = LayerStack.from_rig(plan.rig)
    frame = composite(stack, {"cheek_L": 1.0, "cheek_R": 1.0})
    baked = decode(read_image(out / "tiny_cheek_normal.png"))
    assert np.abs(baked - frame["normal"]).max() < 2 / 65535 * 2
    # the brow group's layer map is the shared wrinkle map under its masks, flat elsewhere
    layer = decode(read_image(out / "tiny_brow_layer.png"))
    source = decode(read_image(plan.config.rig.parent / "brow_normal.png"))
    inside = read_image(plan.config.rig.parent / "masks_brow.png")[..., :2].max(axis=-1) > 0
    assert np.abs(layer - source)[inside].max() < 4 / 65535
    assert np.abs(layer[~inside] - [0, 0, 1]).max() < 4 / 65535


def test_pose_maps_are_the_engine_frame(prepared):
    plan, out = prepared
    frame = composite(LayerStack.from_rig(plan.rig), plan.rig.pose_weights("frown"))
    written = decode(read_image(out / "tiny_pose_frown_normal.png"))
    assert np.abs(written - frame["normal"]).max() < 4 / 65535
    albedo = read_image(out / "tiny_pose_frown_albedo.png")
    assert np.abs(albedo - linear_to_srgb(frame["albedo"])).max() < 2 / 65535


def test_take_weights_are_a_curve_table_at_the_engine_rate(prepared):
    _, out = prepared
    lines = (out / "tiny_take_curves.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header[0] == "Name" and float(header[13]) == pytest.approx(12 / 24)
    rows = {line.split(",")[0]: [float(v) for v in line.split(",")[1:]] for line in lines[1:]}
    assert rows["brow_L"][12] == pytest.approx(1.0) and rows["brow_L"][6] == pytest.approx(0.5)
    assert rows["cheek_L"] == [0.0] * 25
    data = json.loads((out / "tiny_take_curves.json").read_text())
    assert data["fps"] == 24 and data["frames"] == list(range(25))
    assert data["curves"]["brow_L"] == pytest.approx(rows["brow_L"])


@pytest.mark.parametrize("extra, expected", [
    ("preset: unreel\n", "unknown preset 'unreel'"),
    ("masks: {five: [brow_L, brow_R, cheek_L, cheek_R, brow_L]}\n", "holds 5 masks"),
    ("groups: {brow: [brow_L, brow_R], cheek: [cheek_L]}\n", "'cheek_R' is in no group"),
    ("power_of_two: true\nsize: 48\n", "size 48 is not a power of two"),
    ("size: 128\n", "no upscaling"),
    ("convention: up\nmips: 3\n", "convention must be gl or dx"),
    ("groups: {a: [brow_L, brow_R, cheek_L, cheek_R], b: [cheek_R]}\n",
     "'cheek_R' is in group 'a' and 'b'"),
    ("masks: {m: [brow_L, brow_R, cheek_L]}\n", "'cheek_R' has a mask but no mask texture"),
    ("masks: {m: [brow_L, brow_R, cheek_L, cheek_R], n: [nose]}\n", "names 'nose', which is no"),
    ("poses: [frown, grin]\n", "unknown pose 'grin'"),
    ("take: nowhere.anim\n", "nowhere.anim"),
    ("sizee: 32\n", "unknown setting 'sizee'; did you mean 'size'"),
    ("dds: {mask: bc5}\n", r"prepare.yaml:4:13: dds.mask must be bc7 or bc3, not 'bc5'"),
    ("dds: {gloss: bc5}\n", r"prepare.yaml:4:7: dds: unknown key 'gloss' .*normal, colour, mask"),
    ("masks: {m: [brow_L, 3]}\n", r"prepare.yaml:4:12: masks.m must be a list of layer names"),
    ("dds: [normal, gloss]\n", r"prepare.yaml:4:15: dds\[1\] must be normal or colour or mask, "
                               r"not 'gloss'"),
    ("dds: bc5\n", r"prepare.yaml:4:6: dds must be a list of normal, colour, mask, or a mapping"),
])
def test_bad_config_is_refused_and_old_outputs_survive(tmp_path, extra, expected):
    config = make_config(tmp_path, extra)
    if extra.startswith("groups"):  # the second groups key replaces the first
        config.write_text(config.read_text().replace(
            "groups: {brow: [brow_L, brow_R], cheek: [cheek_L, cheek_R]}\n", ""))
    old = tmp_path / "out" / "tiny_base_normal.png"
    old.parent.mkdir()
    old.write_bytes(b"old")
    with pytest.raises(InputError, match=expected):
        run_prepare(plan_prepare(config))
    assert old.read_bytes() == b"old" and sorted(p.name for p in old.parent.iterdir()) == [
        old.name]


def test_a_write_failing_midway_leaves_every_old_output(tmp_path):
    config = make_config(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "tiny_base_normal.png").write_bytes(b"old")
    (out / "tiny_masks.json").mkdir()  # written after the maps, and it cannot be
    with pytest.raises(InputError, match="tiny_masks.json"):
        run_prepare(plan_prepare(config))
    assert (out / "tiny_base_normal.png").read_bytes() == b"old"
    assert sorted(p.name for p in out.iterdir()) == ["tiny_base_normal.png", "tiny_masks.json"]


def test_a_missing_map_is_placed_in_the_rig(tmp_path):
    config = make_config(tmp_path)
    (tmp_path / "cheek_R_normal.png").unlink()
    with pytest.raises(InputError, match=r"tiny\.yaml:\d+:\d+: .*cheek_R_normal\.png"):
        plan_prepare(config)


def test_a_group_whose_different_maps_overlap_is_refused(tmp_path):
    config = make_config(tmp_path)
    config.write_text(CONFIG.format(extra="").replace(
        "{brow: [brow_L, brow_R], cheek: [cheek_L, cheek_R]}",
        "{mixed: [brow_L, cheek_L], rest: [brow_R, cheek_R]}"))
    plan_prepare(config)  # the masks are apart: one layer map holds both
    write_image(tmp_path / "cheek_L_mask.png", np.ones((SIZE, SIZE)), bits=8)
    with pytest.raises(InputError, match="layers 'brow_L' and 'cheek_L' have different "
                                         "normal maps where their masks overlap"):
        plan_prepare(config)


def test_a_udim_rig_is_refused_naming_its_tiles(tmp_path):
    config = make_config(tmp_path)
    (tmp_path / "base_normal.png").rename(tmp_path / "base_normal.1001.png")
    rig = tmp_path / "tiny.yaml"
    rig.write_text(rig.read_text().replace("base_normal.png", "base_normal.<UDIM>.png"))
    with pytest.raises(InputError, match=r"tiny.yaml: its maps are UDIM tiles \(1001\); prepare "
                                         r"packs one map per channel for a game engine"):
        plan_prepare(config)
    assert not (tmp_path / "out").exists()
