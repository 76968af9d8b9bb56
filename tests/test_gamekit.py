"""facerig prepare: presets, layout, packed masks, resizing, mips, DDS, curves, errors.

Every test prepares a small rig written here (64x64 maps through OpenImageIO): a brow
group of two layers sharing one wrinkle map with masks in R and G of one file, and a
cheek group of two layers with their own maps and masks in files of their own.
"""

from __future__ import annotations

import json
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import texture2ddecoder
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from facerig.engine import LayerStack, composite
from facerig.errors import InputError
from facerig.gamekit import dds, plan_prepare, preset_names, run_prepare, settings
from facerig.gamekit.masks import unpack_mask
from facerig.gamekit.config import load_config
from facerig.gamekit.presets import NAME_TEMPLATES
from facerig.gamekit.texture import quantise, resize_normals, toksvig_roughness
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, write_normals
from facerig.maps.colour import linear_to_srgb
from facerig.maps.normals import decode, from_heights, reconstruct_z
from facerig.rig import load_rig

SIZE = 64
STEP = 1 / 255

RIG = """\
name: tiny
method: {method}
base: {{normal: base_normal.png, albedo: base_albedo.png}}
layers:
  - name: brow_L
    maps: &brow {{normal: brow_normal.png, albedo: brow_albedo.png}}
    mask: {{file: masks_brow.png, channel: R}}
    weight: browDownLeft
  - name: brow_R
    maps: *brow
    mask: {{file: masks_brow.png, channel: G}}
    weight: browDownRight
  - name: cheek_L
    maps: {{normal: cheek_L_normal.png, albedo: cheek_L_albedo.png}}
    mask: cheek_L_mask.png
    weight: cheekSquintLeft
  - name: cheek_R
    maps: {{normal: cheek_R_normal.png}}
    mask: cheek_R_mask.png
    weight: cheekSquintRight
poses:
  frown: {{browDownLeft: 1, browDownRight: 0.6}}
  squint: {{cheekSquintLeft: 0.7, cheekSquintRight: 1, browDownLeft: 0.3}}
"""

CONFIG = """\
rig: tiny.yaml
output: out
groups: {{brow: [brow_L, brow_R], cheek: [cheek_L, cheek_R]}}
{extra}"""


def _blob(cx: float, cy: float, r: float) -> np.ndarray:
    y, x = (np.mgrid[0:SIZE, 0:SIZE] + 0.5) / SIZE
    return np.clip(1 - ((x - cx) ** 2 + (y - cy) ** 2) / r**2, 0, 1) ** 2


def make_rig(folder: Path, method: str = "compound") -> Path:
    """Write the test rig's maps and YAML into ``folder``; return the rig's path."""
    y, x = (np.mgrid[0:SIZE, 0:SIZE] + 0.5) / SIZE
    write_normals(folder / "base_normal.png",
                  from_heights(0.03 * np.sin(9 * x) * np.cos(7 * y)), bits=16)
    write_normals(folder / "brow_normal.png", from_heights(0.012 * np.sin(60 * y)), bits=16)
    write_normals(folder / "cheek_L_normal.png", from_heights(0.012 * np.cos(50 * x)), bits=16)
    write_normals(folder / "cheek_R_normal.png",
                  from_heights(0.01 * np.sin(40 * (x + y))), bits=16)
    base_colour = np.stack([0.6 + 0.2 * x, 0.45 + 0.1 * y, 0.4 + 0 * x], -1)
    write_image(folder / "base_albedo.png", base_colour, bits=8, colorspace="sRGB")
    write_image(folder / "brow_albedo.png", np.stack([0.8 + 0.1 * np.sin(60 * y)] * 3, -1),
                bits=8, colorspace="sRGB")
    write_image(folder / "cheek_L_albedo.png", np.stack([0.7 + 0 * x, 0.75 + 0 * x,
                                                         0.9 + 0 * x], -1), bits=8,
                colorspace="sRGB")
    brow = np.stack([_blob(0.3, 0.25, 0.2), _blob(0.7, 0.25, 0.2), 0 * x, 0 * x], -1)
    write_image(folder / "masks_brow.png", np.rint(brow * 255) / 255, bits=8)
    write_image(folder / "cheek_L_mask.png", _blob(0.3, 0.7, 0.18), bits=8)
    write_image(folder / "cheek_R_mask.png", _blob(0.7, 0.7, 0.18), bits=8)
    rig = folder / "tiny.yaml"
    rig.write_text(RIG.format(method=method))
    return rig


def make_config(folder: Path, extra: str = "", method: str = "compound") -> Path:
    make_rig(folder, method)
    path = folder / "prepare.yaml"
    path.write_text(CONFIG.format(extra=extra))
    return path


def test_every_preset_loads_and_unreal_is_directx_grouped_per_wrinkle_map():
    assert set(preset_names()) >= {"unreal", "unity", "godot", "generic"}
    unreal = settings("unreal")
    assert unreal.convention == "dx" and unreal.power_of_two
    assert (unreal.groups, unreal.masks) == ("by_map", "by_group")
    assert settings("unity").convention == settings("godot").convention == "gl"


def test_a_config_field_overrides_the_preset_and_names_merge_key_by_key(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("rig: r.yaml\npreset: unreal\nconvention: gl\nnames: {shader: 'X_{rig}'}\n")
    loaded, problems = load_config(config)
    s = loaded.settings
    assert problems == [] and s.convention == "gl" and s.format == "tga"
    assert s.names["shader"] == "X_{rig}"
    assert s.names["base_normal"] == settings("unreal").names["base_normal"] == "T_{rig}_N"
    assert settings("generic").names["mip"] == NAME_TEMPLATES["mip"][0]


def test_the_metahuman_config_checks_clean_with_metahuman_s_groups_and_packing():
    plan = plan_prepare(Path(__file__).parents[1] / "configs/prepare/metahuman_unreal.yaml")
    groups, textures = plan.layout.groups, plan.layout.textures
    assert {g: len(layers) for g, layers in groups.items()} == {"wm1": 19, "wm2": 10, "wm3": 12}
    # 37 masks, four to a texture per wrinkle map; the lips wm1 and wm3 share on their own
    assert {t: len(layers) for t, layers in textures.items()} == {
        "wm1_1": 4, "wm1_2": 4, "wm1_3": 4, "wm1_4": 3, "wm1_wm3_1": 4,
        "wm2_1": 4, "wm2_2": 4, "wm2_3": 2, "wm3_1": 4, "wm3_2": 4}
    assert textures["wm1_wm3_1"] == ("wm1_lips_UL", "wm1_lips_UR", "wm1_lips_DL", "wm1_lips_DR")
    assert plan.layout.channel_of("wm3_lips_DL") == plan.layout.channel_of("wm1_lips_DL") == (
        "wm1_wm3_1", 2)
    assert "T_metahuman_wm1_N.dds" in plan.files and "CT_metahuman_demo.csv" in plan.files
    assert "T_metahuman_Masks_wm1_wm3_1_M.tga" in plan.files


def test_layers_sharing_a_mask_share_its_channel_under_every_packing(tmp_path):
    """cheek_R reads brow_R's mask (masks_brow.png G): packed once, listed for both."""
    rig = make_rig(tmp_path)
    rig.write_text(rig.read_text().replace("mask: cheek_R_mask.png",
                                           "mask: {file: masks_brow.png, channel: G}"))
    for masks, texture in (("auto", "masks1"), ("by_group", "brow_cheek_1")):
        config = tmp_path / f"{masks}.yaml"
        config.write_text(CONFIG.format(extra=f"masks: {masks}\n").replace("output: out",
                                                                          f"output: {masks}"))
        plan = plan_prepare(config)
        channel = plan.layout.channel_of("brow_R")
        assert plan.layout.channel_of("cheek_R") == channel and channel[0] == texture
        assert sum(len(t) for t in plan.layout.textures.values()) == 3  # three distinct masks
        run_prepare(plan)
        data = json.loads((tmp_path / masks / "tiny_masks.json").read_text())
        assert data["layers"]["cheek_R"] | {"group": 0} == data["layers"]["brow_R"] | {"group": 0}
        packed = read_image(tmp_path / masks / data["layers"]["cheek_R"]["file"])
        assert np.array_equal(unpack_mask(packed, data["layers"]["cheek_R"]),
                              read_mask(tmp_path / "masks_brow.png", "G"))
    assert plan_prepare(config).layout.textures == {"brow_1": ("brow_L",),
                                                    "brow_cheek_1": ("brow_R",),
                                                    "cheek_1": ("cheek_L",)}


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


def test_prepare_writes_exactly_the_planned_files(prepared):
    plan, out = prepared
    assert sorted(p.name for p in out.iterdir()) == sorted(plan.files)  # no temporaries left


def test_unpacking_the_masks_with_the_manifest_gives_each_mask_exactly(prepared):
    plan, out = prepared
    data = json.loads((out / "tiny_masks.json").read_text())
    rig = load_rig(plan.config.rig)
    for layer in rig.layers:
        entry = data["layers"][layer.name]
        unpacked = unpack_mask(read_image(out / entry["file"]), entry)
        original = read_mask(layer.mask.file.path, layer.mask.channel)
        assert np.array_equal(np.rint(unpacked * 255), np.rint(original * 255)), layer.name
    assert data["layers"]["brow_R"]["group"] == "brow"
    assert data["textures"]["masks1"]["channels"] == {"R": "brow_L", "G": "brow_R",
                                                      "B": "cheek_L", "A": "cheek_R"}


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


def test_shader_snippets_name_every_weight_and_texture(prepared):
    _, out = prepared
    for suffix in (".glsl", ".hlsl", ".gdshader"):
        text = (out / f"tiny_wrinkles{suffix}").read_text()
        for layer in ("brow_L", "brow_R", "cheek_L", "cheek_R"):
            assert f"facerig_w_{layer}" in text
        assert "facerig_masks_masks1" in text
    hlsl = (out / "tiny_wrinkles.hlsl").read_text()
    assert "float3" in hlsl and "vec" not in hlsl and "texture(" not in hlsl
    assert "NORMAL_MAP" in (out / "tiny_wrinkles.gdshader").read_text()


def test_bc5_dds_decodes_within_the_block_budget(tmp_path):
    config = make_config(tmp_path, "dds: [normal, mask]\nmips: true\n")
    run_prepare(plan_prepare(config))
    raw = (tmp_path / "out" / "tiny_base_normal.dds").read_bytes()
    assert raw[:4] == b"DDS " and raw[84:88] == b"ATI2"
    assert int.from_bytes(raw[28:32], "little") == 7  # 64, 32, ..., 1
    decoded = np.frombuffer(texture2ddecoder.decode_bc5(raw[128:128 + SIZE * SIZE], SIZE, SIZE),
                            np.uint8).reshape(SIZE, SIZE, 4)
    png = np.rint(read_image(tmp_path / "out" / "tiny_base_normal.png") * 255)
    for decoded_channel, channel in ((2, 0), (1, 1)):  # BGRA out: R and G
        source = png[..., channel].reshape(16, 4, 16, 4)
        spread = source.max(axis=(1, 3)) - source.min(axis=(1, 3))
        error = np.abs(decoded[..., decoded_channel] - png[..., channel]).reshape(16, 4, 16, 4)
        # a block holds 8 levels between two 8-bit endpoints: with the block's min and max
        # as endpoints the nearest is half a step (spread / 14) away, which the encoder
        # never does worse than, plus the decoder's rounding (under a level)
        assert np.all(error.max(axis=(1, 3)) < spread / 14 + 1.0)
    xy = decoded[..., [2, 1]] / 255 * 2 - 1
    assert np.degrees(np.arccos(np.clip(np.einsum(
        "...i,...i", reconstruct_z(xy), decode(png / 255)), -1, 1))).max() < 3.0


def test_every_dds_reads_back_through_openimageio_with_its_mips(tmp_path):
    import OpenImageIO as oiio

    run_prepare(plan_prepare(make_config(tmp_path, "dds: [normal, colour, mask]\nmips: true\n")))
    out = tmp_path / "out"
    for name, compression, channels in (("tiny_base_normal", "BC5", 2),
                                        ("tiny_base_albedo", "DXT1", 4),
                                        ("tiny_masks1", "BC7", 4)):
        image = oiio.ImageInput.open(str(out / f"{name}.dds"))
        assert image is not None, oiio.geterror()
        spec = image.spec()
        assert (spec.get_string_attribute("compression"), spec.nchannels) == (compression,
                                                                             channels)
        pixels = image.read_image(format="float")
        levels = 1
        while image.seek_subimage(0, levels):
            levels += 1
        image.close()
        assert levels == 7
        png = read_image(out / f"{name}.png")
        assert np.abs(pixels[..., :2] - png[..., :2]).mean() < 4 * STEP


def test_bc7_mask_dds_has_the_dx10_header_and_every_mip_through_openimageio(tmp_path):
    import OpenImageIO as oiio

    run_prepare(plan_prepare(make_config(tmp_path, "dds: [mask]\nmips: true\n")))
    path = tmp_path / "out" / "tiny_masks1.dds"
    raw = path.read_bytes()
    assert raw[84:88] == b"DX10"
    # DDS_HEADER_DXT10: BC7_UNORM, TEXTURE2D, no misc flags, one texture, alpha mode unknown
    assert struct.unpack("<5I", raw[128:148]) == (98, 3, 0, 1, 0)
    sizes = [SIZE >> level for level in range(7)]  # 64, 32, ..., 1
    assert len(raw) == 148 + sum(16 * ((size + 3) // 4) ** 2 for size in sizes)
    image = oiio.ImageInput.open(str(path))
    assert image is not None, oiio.geterror()
    assert image.spec().get_string_attribute("compression") == "BC7"
    png = read_image(tmp_path / "out" / "tiny_masks1.png")
    for level, size in enumerate(sizes):
        assert image.seek_subimage(0, level)
        spec = image.spec()
        assert (spec.width, spec.height, spec.nchannels) == (size, size, 4)
        if level == 0:
            pixels = image.read_image(format="float")
            assert np.abs(pixels - png).max() <= 6 * STEP  # measured 4 levels
    assert not image.seek_subimage(0, 7)
    image.close()


def test_bc7_keeps_four_packed_channels_apart_where_bc3_bleeds(tmp_path):
    import OpenImageIO as oiio

    # four overlapping blobs, one per channel: every block holds unrelated R, G, B and A
    mask = np.stack([_blob(0.3, 0.3, 0.35), _blob(0.7, 0.3, 0.35), _blob(0.3, 0.7, 0.35),
                     _blob(0.6, 0.6, 0.4)], axis=-1)
    codes = np.rint(mask * 255)
    errors = {}
    for block_format in ("bc3", "bc7"):
        path = dds.write_dds(tmp_path / f"{block_format}.dds", [codes / 255], block_format)
        image = oiio.ImageInput.open(str(path))
        assert image is not None, oiio.geterror()
        errors[block_format] = np.abs(image.read_image(format="float") * 255 - codes)
        image.close()
    bc3_max, bc7_max = (errors[f].max(axis=(0, 1)) for f in ("bc3", "bc7"))
    bc3_mean, bc7_mean = (errors[f].mean(axis=(0, 1)) for f in ("bc3", "bc7"))
    # measured (levels of 255), max R G B A: BC3 35 35 38 6, BC7 19 25 20 17; mean: BC3
    # 2.9 2.2 2.4 0.8, BC7 0.9 0.9 0.9 1.1. BC3 draws R, G and B from one line per block;
    # BC7 splits a block into up to three subsets with lines of their own, so the colour
    # channels bleed far less, while its alpha is no longer a block of its own
    assert np.all(bc3_max[:3] >= 32) and np.all(bc7_max[:3] <= 28)
    assert np.all(bc3_mean[:3] >= 2.0) and np.all(bc7_mean[:3] <= 1.2)
    assert bc7_max.max() < bc3_max.max() and bc7_mean.mean() < bc3_mean.mean() / 1.5


def test_normal_aware_resize_averages_then_renormalises_and_toksvig_widens():
    t = np.radians(30)
    n = np.zeros((4, 4, 3), np.float32)
    n[...] = [np.sin(t), 0, np.cos(t)]
    n[:, 1::2] = [-np.sin(t), 0, np.cos(t)]  # neighbours tilt opposite ways
    small, length = resize_normals(n, 2)
    assert np.allclose(small, [0, 0, 1], atol=1e-6)
    assert np.allclose(length, np.cos(t), atol=1e-6)
    rough = toksvig_roughness(0.4, length)
    expected = (0.4**4 + (1 - np.cos(t)) / np.cos(t)) ** 0.25
    assert np.allclose(rough, expected, atol=1e-6)
    assert np.allclose(toksvig_roughness(0.4, np.ones(3)), 0.4, atol=1e-7)


def test_dithered_quantisation_keeps_the_mean_and_stays_within_a_step():
    value = np.full((64, 64), 100.25 / 255, np.float32)
    rounded = quantise(value, 8)
    dithered = quantise(value, 8, dither=True)
    assert np.all(rounded == np.float32(100 / 255))
    assert np.abs(dithered - value).max() <= STEP
    assert abs(dithered.mean() - value.mean()) < STEP / 32


def test_two_channel_normals_leave_blue_at_zero_and_rebuild(tmp_path):
    config = make_config(tmp_path, "normal_channels: 2\nbits: 16\n")
    run_prepare(plan_prepare(config))
    pixels = read_image(tmp_path / "out" / "tiny_base_normal.png")
    assert np.all(pixels[..., 2] == 0)
    full = decode(read_image(tmp_path / "base_normal.png"))
    assert np.abs(decode(pixels[..., :2]) - full).max() < 1e-3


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


def test_check_writes_nothing_and_a_bad_config_lists_every_problem(tmp_path):
    config = make_config(tmp_path, "size: 100\nformat: exr\n")
    run = [sys.executable, "-m", "facerig", "prepare", "--check", str(config)]
    result = subprocess.run(run, capture_output=True, text=True)
    assert result.returncode == 2
    assert "prepare.yaml:5:9: format must be png or tga" in result.stderr
    assert "size 100 must divide" in result.stderr
    config.write_text(CONFIG.format(extra=""))
    result = subprocess.run(run, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "tiny_brow_normal.png" in result.stdout
    assert not (tmp_path / "out").exists()


def test_mips_and_toksvig_roughness_are_written_for_each_level(tmp_path):
    config = make_config(tmp_path, "size: 32\nmips: true\ntoksvig: true\nroughness: 0.3\n")
    plan = plan_prepare(config)
    run_prepare(plan)
    out = tmp_path / "out"
    sizes = [read_image(out / f"tiny_base_roughness{suffix}.png").shape[0]
             for suffix in ["", *(f"_mip{k}" for k in range(1, 6))]]
    assert sizes == [32, 16, 8, 4, 2, 1]
    levels = [read_image(out / f"tiny_base_roughness{s}.png")[..., 0] for s in ("", "_mip3")]
    assert np.all(levels[0] >= 0.3 - STEP)
    # the 4x4 level averages 16x16 texel blocks of a bumpy map: wider than the top level
    assert levels[1].mean() > levels[0].mean() + 2 * STEP
    mip = decode(read_image(out / "tiny_base_normal_mip1.png"))
    full = decode(read_image(tmp_path / "base_normal.png"))
    assert np.abs(mip - resize_normals(full, 16)[0]).max() < 2 * STEP


@given(st.lists(hnp.arrays(np.uint8, (8, 8)), min_size=1, max_size=4))
def test_packed_masks_unpack_to_their_codes(codes):
    from facerig.gamekit.masks import manifest, pack_masks

    names = [f"layer{i}" for i in range(len(codes))]
    packed = quantise(pack_masks([c / np.float32(255) for c in codes]), 8)
    entries = manifest({"t": names}, {"t": "t.png"}, {"g": names}, size=8, bits=8)["layers"]
    for name, code in zip(names, codes):
        assert np.array_equal(np.rint(unpack_mask(packed, entries[name]) * 255), code)


@given(hnp.arrays(np.float32, (9, 11, 2), elements=st.floats(0, 1, width=32)))
def test_dithered_codes_are_within_a_step(values):
    for bits in (8, 16):
        step = 1 / ((1 << bits) - 1)
        assert np.abs(quantise(values, bits, dither=True) - values).max() <= step * (1 + 1e-5)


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


@pytest.mark.parametrize("dds_setting, fourcc", [("[mask]", b"DX10"), ("{mask: bc7}", b"DX10"),
                                                 ("{mask: bc3}", b"DXT5")])
def test_the_config_picks_each_kind_s_block_format(tmp_path, dds_setting, fourcc):
    run_prepare(plan_prepare(make_config(tmp_path, f"dds: {dds_setting}\nmips: true\n")))
    import OpenImageIO as oiio

    raw = (tmp_path / "out" / "tiny_masks1.dds").read_bytes()
    assert raw[84:88] == fourcc
    image = oiio.ImageInput.open(str(tmp_path / "out" / "tiny_masks1.dds"))
    pixels = image.read_image(format="float")
    image.close()
    png = read_image(tmp_path / "out" / "tiny_masks1.png")
    assert pixels.shape[:2] == png.shape[:2]
    assert np.abs(pixels[..., :3] - png[..., :3]).mean() < 4 / 255  # the same mask, encoded
