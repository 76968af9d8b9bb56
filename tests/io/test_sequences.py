"""Frame-sequence templates: every padding token of the field, {channel}, <UDIM> tiles, the
file beside the sequence, and the errors for templates with no frame token, two, or a
stray field; the tiles of a <UDIM> map path found on disk."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from facerig.errors import InputError
from facerig.io.sequences import (check_tile_output, find_tiles, frames_on_disk, is_sequence,
                                   parse_sequence)


@pytest.mark.parametrize("template, frame, expected", [
    ("out/face_normal.####.exr", 1001, "out/face_normal.1001.exr"),
    ("out/face_normal.####.exr", 7, "out/face_normal.0007.exr"),
    ("out/face_normal.##.exr", 1001, "out/face_normal.1001.exr"),  # wider than the padding
    ("out/face.%04d.exr", 7, "out/face.0007.exr"),
    ("out/face.%d.exr", 7, "out/face.7.exr"),
    ("out/face.$F4.exr", 7, "out/face.0007.exr"),
    ("out/face.$F.exr", 7, "out/face.7.exr"),
    ("out/face.@@@@.tif", 7, "out/face.0007.tif"),
    ("out/face.####.exr", -5, "out/face.-005.exr"),  # as printf pads it
    ("#.png", 3, "3.png"),
])
def test_tokens(template: str, frame: int, expected: str) -> None:
    assert parse_sequence(template).path(frame) == Path(expected)


def test_channel_names_each_sequence() -> None:
    sequence = parse_sequence("out/{channel}/face_{channel}.$F4.exr")
    assert sequence.has_channel and sequence.padding == 4 and sequence.suffix == ".exr"
    assert sequence.path(12, "albedo") == Path("out/albedo/face_albedo.0012.exr")
    assert sequence.pattern("normal") == "out/normal/face_normal.####.exr"
    with pytest.raises(InputError, match="names a {channel}; say which"):
        sequence.path(12)
    assert not parse_sequence("a.####.exr").has_channel
    assert parse_sequence("a.####.exr").path(1, "normal") == Path("a.0001.exr")


@pytest.mark.parametrize("template, manifest", [
    ("out/face_normal.####.exr", "out/face_normal.manifest.json"),
    ("out/face_{channel}.%04d.exr", "out/face.manifest.json"),
    ("out/{channel}/face.$F4.exr", "out/face.manifest.json"),
    ("out/####.exr", "out/sequence.manifest.json"),
    ("shot_010-{channel}-v2.@@@@.png", "shot_010-v2.manifest.json"),
    ("out/face_{channel}.<UDIM>.####.exr", "out/face.manifest.json"),
])
def test_file_beside_the_sequence(template: str, manifest: str) -> None:
    assert parse_sequence(template).beside(".manifest.json") == Path(manifest)


@pytest.mark.parametrize("template, message", [
    ("out/face.exr", r"no frame number in the file name; put one of ####, %04d, \$F4, @@@@"),
    ("out/face.####.%04d.exr", r"2 frame tokens \('####' at character 10, '%04d' at "
                               r"character 15\); a sequence template holds exactly one"),
    ("out/shot.$F4/face.@@@@.exr", "2 frame tokens"),
    ("out/f.####/face.exr", "the frame token '####' is in a folder name; it must be in the "
                             "file name"),
    ("out/face.####", "no file type after the frame token"),
    ("out/face_{chanel}.####.exr", "unknown field '{chanel}'.*did you mean 'channel'"),
])
def test_bad_templates(template: str, message: str) -> None:
    with pytest.raises(InputError, match=rf"^{template.replace('$', '[$]')}: {message}"):
        parse_sequence(template)


@given(st.integers(-10**6, 10**7), st.integers(1, 8), st.sampled_from(["#", "@", "%0{}d", "$F{}"]))
def test_every_token_writes_the_frame_it_reads(frame: int, width: int, style: str) -> None:
    token = style * width if len(style) == 1 else style.format(width)
    name = parse_sequence(f"shot.{token}.exr").path(frame).name
    digits = name[len("shot."):-len(".exr")]
    assert int(digits) == frame
    assert digits == f"{frame:0{width}d}"  # printf's zero padding, sign included


def test_udim_names_each_tile_s_sequence() -> None:
    sequence = parse_sequence("out/<UDIM>/face_{channel}.<UDIM>.####.exr")
    assert sequence.has_tile and sequence.has_channel
    assert sequence.path(7, "normal", 1002) == Path("out/1002/face_normal.1002.0007.exr")
    assert sequence.pattern("albedo") == "out/<UDIM>/face_albedo.<UDIM>.####.exr"
    with pytest.raises(InputError, match="names a <UDIM> tile; say which"):
        sequence.path(7, "normal")
    assert not parse_sequence("face.####.exr").has_tile


def test_tiles_on_disk(tmp_path: Path) -> None:
    for name in ("n.1001.exr", "n.1012.exr", "n.1100.exr", "n.1101.exr", "n.0999.exr",
                 "n.101.exr", "n.1002.exr.tmp", "m.1003.exr"):
        (tmp_path / name).touch()
    assert find_tiles(tmp_path / "n.<UDIM>.exr") == ((1001, 1012, 1100),
                                                     ["n.0999.exr", "n.1101.exr"])
    assert find_tiles(tmp_path / "gone" / "n.<UDIM>.exr") == ((), [])
    for bad in ("<UDIM>/n.<UDIM>.exr", "n.<UDIM>.<UDIM>.exr"):
        with pytest.raises(InputError, match="<UDIM> must be in the file name, once"):
            find_tiles(tmp_path / bad)


def test_an_output_names_tiles_exactly_where_the_maps_have_them() -> None:
    check_tile_output("-o", "out/n.<UDIM>.png", (1001, 1002), "rig.yaml", "n.<UDIM>.png")
    check_tile_output("-o", "out/n.png", (), "rig.yaml", "n.<UDIM>.png")
    with pytest.raises(InputError, match=r"^-o out/n.png: rig.yaml's maps are UDIM tiles "
                                         r"\(1001, 1002\); put <UDIM> where the tile goes "
                                         r"\(e.g. n.<UDIM>.png\)$"):
        check_tile_output("-o", "out/n.png", (1001, 1002), "rig.yaml", "n.<UDIM>.png")
    with pytest.raises(InputError, match=r"^-o out/n.<UDIM>.png: names a <UDIM> tile, but no "
                                         r"map of rig.yaml does; take <UDIM> out$"):
        check_tile_output("-o", "out/n.<UDIM>.png", (), "rig.yaml", "n.<UDIM>.png")


@pytest.mark.parametrize("text, expected", [
    ("out/head.####.obj", True), ("out/head.%04d.obj", True), ("head.$F4.ply", True),
    ("take.csv", False), ("shots/sh#010/take.csv", False)])
def test_a_sequence_has_its_frame_token_in_the_file_name(text, expected):
    assert is_sequence(text) is expected


def test_frames_on_disk_are_those_written_as_the_template_writes_them(tmp_path):
    for name in ("head.0003.obj", "head.0001.obj", "head.-002.obj", "head.12345.obj",
                 "head.7.obj", "head.0004.obj.tmp", "body.0005.obj"):
        (tmp_path / name).write_text("")
    (tmp_path / "head.0006.obj").mkdir()
    sequence = parse_sequence(tmp_path / "head.####.obj")
    # head.7.obj is not how #### writes 7; a folder, another stem, a temporary are not frames
    assert frames_on_disk(sequence) == [-2, 1, 3, 12345]
    assert frames_on_disk(parse_sequence(tmp_path / "none.####.obj")) == []
    with pytest.raises(InputError, match="names a {channel}"):
        frames_on_disk(parse_sequence(tmp_path / "face_{channel}.####.exr"))
