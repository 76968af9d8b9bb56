"""Image files through real OpenImageIO: round trips at every depth, depth policy, tags,
errors."""

from __future__ import annotations

import os
import struct
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest
from support.depths import CASES, IDS

from facerig.errors import InputError
from facerig.io.images import read_image, resolve_bits, write_image
from facerig.io.mapfiles import read_normals, write_normals


def colorspace(path: Path) -> str:
    image = oiio.ImageInput.open(str(path))
    try:
        return image.spec().get_string_attribute("oiio:ColorSpace")
    finally:
        image.close()


def leftovers(folder: Path) -> list[str]:
    """Temporary files a write may have left (they start with a dot)."""
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


@pytest.fixture
def pixels(rng) -> np.ndarray:
    px = rng.random((9, 13, 3)).astype(np.float32)
    px[0, 0] = [0.0, 1.0, 1.0]  # the ends of the range, exact in every format
    return px


@pytest.mark.parametrize("suffix, bits, on_disk, error", CASES, ids=IDS)
def test_round_trip_within_the_quantisation_step(suffix, bits, on_disk, error, pixels, tmp_path,
                                                 disk_format):
    path = write_image(tmp_path / f"map{suffix}", pixels, bits=bits)
    assert disk_format(path) == on_disk
    back = read_image(path)
    assert back.dtype == np.float32 and back.shape == pixels.shape
    assert np.abs(back - pixels).max() <= error + 1e-7
    np.testing.assert_array_equal(back[0, 0], [0.0, 1.0, 1.0])
    if error:  # the step is really used: the values are not all exact
        assert np.abs(back - pixels).max() > error / 10
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("suffix, bits, on_disk", [
    (".png", None, "uint16"), (".png", 8, "uint8"), (".png", "8", "uint8"),
    (".tif", None, "uint16"), (".tif", 32, "float"),
    (".exr", None, "half"), (".exr", 16, "half"), (".exr", 32, "float"), (".exr", "float", "float"),
    (".tga", None, "uint8"), (".TIFF", None, "uint16"),
])
def test_default_depth_follows_the_format(suffix, bits, on_disk, random_normals, tmp_path,
                                          disk_format):
    assert resolve_bits(f"x{suffix}", bits).oiio_type == on_disk
    path = write_normals(tmp_path / f"n{suffix}", random_normals(4, 4), bits=bits)
    assert disk_format(path) == on_disk


@pytest.mark.parametrize("name, bits, expected", [
    ("x.png", 32, "PNG cannot store 32-bit data; it stores 8, 16"),
    ("x.tga", 16, "Targa cannot store 16-bit data; it stores 8"),
    ("x.exr", 8, "OpenEXR cannot store 8-bit data; it stores half, 32"),
    ("x.jpg", None, "unsupported file type '.jpg'; expected one of .png"),
    ("x", None, "unsupported file type '(none)'"),
])
def test_impossible_depths_and_types_are_refused(name, bits, expected, tmp_path):
    with pytest.raises(InputError, match=f"x.*{expected.replace('(', '.').replace(')', '.')}"):
        write_image(tmp_path / name, np.zeros((2, 2, 3)), bits=bits)
    assert list(tmp_path.iterdir()) == []


def _png_chunks(path: Path) -> list[str]:
    data = path.read_bytes()
    chunks, at = [], 8
    while at < len(data):
        (length,) = struct.unpack(">I", data[at:at + 4])
        chunks.append(data[at + 4:at + 8].decode("ascii"))
        at += 12 + length
    return chunks


def test_data_maps_are_tagged_non_colour(random_normals, tmp_path):
    n = random_normals(4, 4)
    assert colorspace(write_normals(tmp_path / "n.exr", n)).lower() in ("raw", "data")
    # PNG cannot say "data": the map carries no colour chunk, so no reader converts it
    png = write_normals(tmp_path / "n.png", n)
    assert not {"sRGB", "gAMA", "iCCP", "cHRM"} & set(_png_chunks(png))
    colour = write_image(tmp_path / "c.exr", np.full((2, 2, 3), 0.5), colorspace="sRGB")
    assert "srgb" in colorspace(colour).lower()


def test_written_file_mode_follows_the_umask(tmp_path):
    mask = os.umask(0o022)
    try:
        path = write_image(tmp_path / "m.png", np.zeros((2, 2, 3)))
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o644


# --- errors -------------------------------------------------------------------------------

def test_missing_file(tmp_path):
    with pytest.raises(InputError, match=r"nothere.png: does not exist"):
        read_image(tmp_path / "nothere.png")


def test_folder_is_not_an_image(tmp_path):
    (tmp_path / "maps.png").mkdir()
    with pytest.raises(InputError, match=r"maps.png: is a folder"):
        read_image(tmp_path / "maps.png")


@pytest.mark.parametrize("suffix", [".png", ".tif", ".exr", ".tga"])
@pytest.mark.parametrize("damage", ["text", "truncated", "empty"])
def test_unreadable_files_exist_but_cannot_be_read(suffix, damage, pixels, tmp_path):
    path = tmp_path / f"broken{suffix}"
    if damage == "text":
        path.write_text("not an image\n")
    elif damage == "empty":
        path.write_bytes(b"")
    else:
        good = write_image(tmp_path / f"good{suffix}", np.tile(pixels, (8, 8, 1)))
        path.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(InputError, match=rf"broken\{suffix}: exists but"):
        read_image(path)


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads files whatever their mode")
def test_file_without_read_permission(tmp_path):
    path = write_image(tmp_path / "locked.png", np.zeros((2, 2, 3)))
    path.chmod(0)
    with pytest.raises(InputError, match=r"locked.png: exists but cannot be read"):
        read_image(path)


def test_write_into_a_missing_folder(tmp_path):
    with pytest.raises(InputError, match=r"out.png: cannot write, folder .*nope does not exist"):
        write_image(tmp_path / "nope" / "out.png", np.zeros((2, 2, 3)))
    assert list(tmp_path.iterdir()) == []


def test_write_onto_a_folder(tmp_path):
    (tmp_path / "out.png").mkdir()
    with pytest.raises(InputError, match=r"out.png: cannot write"):
        write_image(tmp_path / "out.png", np.zeros((2, 2, 3)))
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]
    assert list((tmp_path / "out.png").iterdir()) == []


def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(pixels, tmp_path):
    path = write_image(tmp_path / "m.png", pixels)
    before = path.read_bytes()
    with pytest.raises(InputError, match=r"m.png: cannot write"):
        write_image(path, np.zeros((2, 2, 0)))  # no channels: the writer refuses it
    assert path.read_bytes() == before
    assert leftovers(tmp_path) == []
    with pytest.raises(InputError, match=r"m.png: expected HxW or HxWxC"):
        write_image(path, np.zeros((2, 2, 2, 2)))
    assert path.read_bytes() == before and leftovers(tmp_path) == []


def test_single_channel_images_read_as_hxwx1(tmp_path):
    path = write_image(tmp_path / "g.png", np.full((3, 2), 1.0), bits=8)
    assert read_image(path).shape == (3, 2, 1)
    with pytest.raises(InputError, match=r"g.png: expected 2 or 3 channels"):
        read_normals(path)


def test_a_write_into_a_read_only_place_is_bad_input(tmp_path):
    """/proc refuses new files whoever runs the test, root included."""
    with pytest.raises(InputError, match="cannot write"):
        write_image("/proc/facerig-test.png", np.zeros((2, 2, 3)))


def _png_header_only(width: int, height: int) -> bytes:
    """A PNG whose header claims ``width`` x ``height`` RGB but holds almost no pixels."""
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(b"\x00" * 16)) + chunk(b"IEND", b""))


def test_a_header_that_claims_a_huge_image_is_refused(tmp_path):
    bomb = tmp_path / "bomb.png"
    bomb.write_bytes(_png_header_only(40000, 40000))  # 4.8 GB claimed in 68 bytes
    with pytest.raises(InputError, match="bomb.png: exists but cannot be read"):
        read_image(bomb)


def test_an_image_past_the_size_limit_is_refused_before_its_pixels_are_read(tmp_path, monkeypatch):
    from facerig.io import images

    write_image(tmp_path / "big.tif", np.zeros((16, 16, 3)))
    monkeypatch.setattr(images, "MAX_VALUES", 16 * 16 * 3 - 1)  # the limit, lowered to this file
    with pytest.raises(InputError, match=r"big.tif: 16x16x3 is past the limit of 767 values"):
        read_image(tmp_path / "big.tif")
