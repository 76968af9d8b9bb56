"""``facerig bake`` in one process: files per channel and their tags, the manifest, resume,
curves shorter or longer than the range, farm chunks, and every refusal before the first
frame (missing maps, lossy codecs for data, unwritable or full output folders).

The rig is :mod:`support.bake`'s: small (64x64), a base with normal and albedo maps, a
masked layer with both, an unmasked normal-only layer; keyframes drive both layers.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest

from facerig import __version__
from facerig.batch import DEFAULT_EXR_COMPRESSION, read_manifest
from facerig.errors import InputError
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_normals
from facerig.maps.blend import blend_stack
from facerig.maps.colour import linear_to_srgb, srgb_to_linear
from facerig.rig import load_rig
from facerig.rig.weights import load_curves, rig_weights

from support.bake import SIZE, bake, folder_bytes, run, sha256, write_rig
from support.planes import N
from support.tension import BLINK, SMILE, smile_weight, write_take, write_tension_rig


@pytest.fixture
def rig(tmp_path: Path) -> tuple[Path, Path]:
    return write_rig(tmp_path)


def expected_weights(rig_path: Path, keys: Path, frames: list[int]) -> dict[str, np.ndarray]:
    rig = load_rig(rig_path)
    return rig_weights(rig, load_curves(keys, 24.0), 24.0, frames=np.array(frames)).weights


# --- files and manifest ------------------------------------------------------------------

def test_two_channel_bake_files_tags_and_manifest(rig, tmp_path: Path, capsys) -> None:
    rig_path, keys = rig
    out = tmp_path / "out"
    out.mkdir()
    code, printed, err = run(capsys, "bake", rig_path, keys, "-o", out / "face_{channel}.%04d.exr",
                             "--frames", "1-12x2", "--channels", "normal,albedo", "--workers", 1)
    assert code == 0, err
    frames = [1, 3, 5, 7, 9, 11]
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [f"face_{c}.{f:04d}.exr" for f in frames for c in ("normal", "albedo")]
        + ["face.manifest.json"])
    assert "baked 6 of 6 frame(s) (1,3,5,7,9,11)" in printed and "face_albedo.####.exr" in printed

    image = oiio.ImageInput.open(str(out / "face_normal.0005.exr"))
    spec = image.spec()
    image.close()
    assert str(spec.format) == "half" and spec.nchannels == 3
    assert spec.get_string_attribute("compression") == DEFAULT_EXR_COMPRESSION == "piz"
    assert spec.get_string_attribute("oiio:ColorSpace").lower() in ("raw", "data")
    image = oiio.ImageInput.open(str(out / "face_albedo.0005.exr"))
    assert "srgb" in image.spec().get_string_attribute("oiio:ColorSpace").lower()
    image.close()

    document = json.loads((out / "face.manifest.json").read_text())
    assert document["version"] == __version__ and document["tool"] == "facerig"
    assert document["command"][:2] == ["facerig", "bake"] and "--channels" in document["command"]
    assert document["rig_sha256"] == sha256(rig_path)
    assert document["curves_sha256"] == sha256(keys)
    assert document["inputs"] == {name: sha256(tmp_path / name) for name in (
        "base.png", "base_albedo.png", "masks.png", "raise.png", "raise_albedo.png",
        "squint.png")}
    assert document["settings"] == {"format": ".exr", "bits": "half", "compression": "piz",
                                    "convention": "gl", "repair": False}
    weights = expected_weights(rig_path, keys, frames)
    assert [item["frame"] for item in document["frames"]] == frames
    for i, item in enumerate(document["frames"]):
        assert item["weights"] == {name: float(w[i]) for name, w in weights.items()}
        for channel in ("normal", "albedo"):
            record = item["files"][channel]
            path = out / record["path"]
            assert record["size"] == path.stat().st_size and record["sha256"] == sha256(path)
    assert weights["raise"][2] == pytest.approx(4 / 11)  # frame 5 of a 0..1 ramp over 1..12


def test_frame_equals_the_pose_and_the_albedo_by_hand(rig, tmp_path: Path, capsys) -> None:
    """The keys hold the rig's pose ``raised``: the bake's frame is ``facerig pose``'s map,
    and its albedo is the multiply layer applied in linear light under mask times weight."""
    rig_path, _ = rig
    held = tmp_path / "held.yaml"
    held.write_text("channels:\n  browInnerUp: {keys: [{frame: 1, value: 1.0}]}\n"
                    "  eyeSquint_L: {keys: [{frame: 1, value: 0.4}]}\n")
    code, printed, err = run(capsys, "bake", rig_path, held, "-o",
                             tmp_path / "f_{channel}.#.png", "--frames", "3", "--channels",
                             "normal,albedo", "-q")
    assert (code, printed, err) == (0, "", "")  # --quiet: no progress, no summary
    code, _, err = run(capsys, "pose", rig_path, "raised", "-o", tmp_path / "pose.png")
    assert code == 0, err
    assert (tmp_path / "f_normal.3.png").read_bytes() == (tmp_path / "pose.png").read_bytes()
    # independently: the fold of the two layers at 1.0 (masked) and 0.2 (0.4 x gain 0.5)
    masks = read_image(tmp_path / "masks.png")
    expected = blend_stack(read_normals(tmp_path / "base.png"),
                           [read_normals(tmp_path / "raise.png"),
                            read_normals(tmp_path / "squint.png")],
                           "compound", weights=[1.0, 0.2], masks=[masks[..., 1], None])
    np.testing.assert_allclose(read_normals(tmp_path / "f_normal.3.png"), expected, atol=1e-4)

    base = srgb_to_linear(read_image(tmp_path / "base_albedo.png").astype(np.float64))
    layer = srgb_to_linear(read_image(tmp_path / "raise_albedo.png").astype(np.float64))
    w = masks[..., 1:2].astype(np.float64)
    by_hand = np.round(linear_to_srgb(base * (1 + w * (layer - 1))) * 65535)
    got = np.round(read_image(tmp_path / "f_albedo.3.png") * 65535)
    assert np.abs(got - by_hand).max() <= 1
    unchanged = np.round(linear_to_srgb(base) * 65535)
    inside = masks[..., 1] > 0
    assert np.abs(got - unchanged)[inside].mean() > 1000 and (got == unchanged)[~inside].all()


@pytest.mark.parametrize("suffix, bits, stored", [(".png", None, "uint16"),
                                                  (".tif", None, "uint16"),
                                                  (".exr", "32", "float"),
                                                  (".tif", "8", "uint8")])
def test_depths(rig, tmp_path: Path, disk_format, suffix: str, bits: str | None,
                stored: str) -> None:
    rig_path, keys = rig
    bake(rig_path, keys, tmp_path / f"n.####{suffix}", frames="2", bits=bits, progress=False)
    assert disk_format(tmp_path / f"n.0002{suffix}") == stored


# --- resume ------------------------------------------------------------------------------

def test_resume_keeps_whole_frames_and_rebuilds_the_rest(rig, tmp_path: Path) -> None:
    rig_path, keys = rig
    out = tmp_path / "out"
    out.mkdir()
    template = out / "n.####.exr"
    options = dict(frames="1-16", progress=False, workers=1)
    first = bake(rig_path, keys, template, **options)
    assert (first.baked, first.reused) == (16, 0)
    clean = folder_bytes(out)

    (out / "n.0003.exr").unlink()                                       # missing
    (out / "n.0004.exr").write_bytes(clean["n.0004.exr"][:100])         # truncated
    (out / "n.0005.exr").write_bytes(b"x" * len(clean["n.0005.exr"]))   # other bytes, same size
    shutil.copy(out / "n.0006.exr", tmp_path / "copy.exr")              # the same bytes, copied
    shutil.copy(tmp_path / "copy.exr", out / "n.0006.exr")              # back: a new time
    again = bake(rig_path, keys, template, resume=True, **options)
    assert (again.baked, again.reused) == (3, 13)
    assert folder_bytes(out) == clean

    # a key after frame 12 changes the weights of frames 13..16 only (linear spans)
    keys.write_text(keys.read_text().replace("{frame: 12, value: 1}",
                                             "{frame: 12, value: 1}, {frame: 14, value: 0.5}"))
    changed = bake(rig_path, keys, template, resume=True, **options)
    assert (changed.baked, changed.reused) == (4, 12)
    frames = read_manifest(out / "n.manifest.json").frames
    assert frames[13].weights["raise"] == pytest.approx(0.75)
    assert frames[12].weights["raise"] == 1.0

    # a map that changes, a codec that changes: nothing is trusted
    write_image(tmp_path / "masks.png", np.ones((SIZE, SIZE, 3)), bits=8)
    assert bake(rig_path, keys, template, resume=True, **options).reused == 0
    assert bake(rig_path, keys, template, resume=True, compression="zip", **options).reused == 0
    assert bake(rig_path, keys, template, resume=True, compression="zip", **options).reused == 16
    # without --resume every frame is baked again
    assert bake(rig_path, keys, template, compression="zip", **options).reused == 0


def test_resume_ignores_a_manifest_that_is_not_one(rig, tmp_path: Path) -> None:
    rig_path, keys = rig
    bake(rig_path, keys, tmp_path / "n.####.exr", frames="1-3", progress=False)
    (tmp_path / "n.manifest.json").write_text("{not json")
    assert bake(rig_path, keys, tmp_path / "n.####.exr", frames="1-3", resume=True,
                progress=False).reused == 0
    assert read_manifest(tmp_path / "n.manifest.json") is not None


# --- frames ------------------------------------------------------------------------------

def test_curves_shorter_than_the_range_hold_their_end(rig, tmp_path: Path, capsys) -> None:
    rig_path, keys = rig  # keys span frames 1..12
    code, printed, err = run(capsys, "bake", rig_path, keys, "-o", tmp_path / "n.####.png",
                             "--frames", "10-16")
    assert code == 0, err
    assert "note: frames 13-16 lie after the curves end (frames 1-12 at 24 fps)" in printed
    last = (tmp_path / "n.0012.png").read_bytes()
    for frame in range(13, 17):
        assert (tmp_path / f"n.{frame:04d}.png").read_bytes() == last
    assert (tmp_path / "n.0011.png").read_bytes() != last
    weights = read_manifest(tmp_path / "n.manifest.json").frames
    assert weights[16].weights == weights[12].weights
    assert weights[12].weights == pytest.approx({"raise": 1.0, "squint": 0.1})


def test_curves_longer_than_the_range_bake_the_range_only(rig, tmp_path: Path) -> None:
    rig_path, keys = rig
    summary = bake(rig_path, keys, tmp_path / "n.####.png", frames="4-6", progress=False)
    assert summary.notes == [] and summary.frames == [4, 5, 6]
    assert sorted(p.name for p in tmp_path.glob("n.*.png")) == [
        "n.0004.png", "n.0005.png", "n.0006.png"]
    # without a range: the curves' span
    assert bake(rig_path, keys, tmp_path / "s.####.png", progress=False).frames == list(
        range(1, 13))


def test_chunks_make_the_whole_range(rig, tmp_path: Path, capsys) -> None:
    rig_path, keys = rig
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    whole.mkdir()
    parts.mkdir()
    bake(rig_path, keys, whole / "n.####.exr", frames="1-10", progress=False)
    for index in range(3):
        code, _, err = run(capsys, "bake", rig_path, keys, "-o", parts / "n.####.exr",
                           "--frames", "1-10", "--chunk", 4, "--chunk-index", index)
        assert code == 0, err
        frames = read_manifest(parts / f"n.chunk{index}.manifest.json").frames
        assert list(frames) == list(range(1 + 4 * index, min(11, 5 + 4 * index)))
    assert folder_bytes(parts) == folder_bytes(whole)
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", parts / "n.####.exr",
                       "--frames", "1-10", "--chunk", 4, "--chunk-index", 3)
    assert code == 2 and "--chunk-index 3: the range's 10 frames make 3 chunk(s) of 4, " \
                         "indexed 0 to 2" in err
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", parts / "n.####.exr", "--chunk", 4)
    assert code == 2 and "--chunk and --chunk-index go together" in err


# --- refusals before the first frame -----------------------------------------------------

def test_every_missing_map_is_named_before_any_frame(rig, tmp_path: Path, capsys) -> None:
    rig_path, keys = rig
    (tmp_path / "squint.png").unlink()
    (tmp_path / "masks.png").unlink()
    (tmp_path / "raise_albedo.png").unlink()  # not needed for a normal-only bake
    out = tmp_path / "out"
    out.mkdir()
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", out / "n.####.exr")
    assert code == 2
    assert f"2 problems in {rig_path}" in err
    assert f"{rig_path}:6:11: {tmp_path / 'masks.png'}: does not exist" in err
    assert f"{rig_path}:9:20: {tmp_path / 'squint.png'}: does not exist" in err
    assert list(out.iterdir()) == []
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", out / "{channel}.####.exr",
                       "--channels", "normal,albedo")
    assert code == 2 and "3 problems" in err and "raise_albedo.png: does not exist" in err
    assert list(out.iterdir()) == []


@pytest.mark.parametrize("argv, message", [
    (["--compression", "dwaa"], "--compression dwaa is lossy .* and normal are data; use one"),
    (["--compression", "pxr24", "--bits", "32"], "--compression pxr24 is lossy"),
    (["--compression", "jpeg2"], "not a OpenEXR codec; lossless: none, rle, zips"),
    (["--channels", "normal,albedo"], "names one sequence but 2 channels are baked; put "
                                      "{channel} in it"),
    (["--channels", "roughness"], "the base has no roughness map to bake"),
    (["--channels", "normals"], "normals is not a channel; channels: normal, albedo"),
    (["--frames", "1-3,2"], "frame 2 is in the range twice"),
    (["--workers", "0"], "--workers 0: expected at least 1"),
    (["--bits", "8"], "OpenEXR cannot store 8-bit data"),
])
def test_bad_options(rig, tmp_path: Path, capsys, argv: list[str], message: str) -> None:
    rig_path, keys = rig
    out = tmp_path / "out"
    out.mkdir()
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", out / "n.####.exr", *argv)
    assert code == 2 and err.startswith("facerig ERROR: bake: ")
    assert re.search(message, err), err
    assert list(out.iterdir()) == []


def test_lossy_codec_for_albedo_alone(rig, tmp_path: Path) -> None:
    rig_path, keys = rig
    bake(rig_path, keys, tmp_path / "a.####.exr", frames="1", channels=("albedo",),
         compression="dwaa", progress=False)
    image = oiio.ImageInput.open(str(tmp_path / "a.0001.exr"))
    assert image.spec().get_string_attribute("compression").startswith("dwaa")
    image.close()


def test_output_folder_missing_unless_mkdir(rig, tmp_path: Path) -> None:
    rig_path, keys = rig
    with pytest.raises(InputError, match="output folder does not exist; create it or pass --mkdir"):
        bake(rig_path, keys, tmp_path / "new" / "n.####.exr", frames="1", progress=False)
    bake(rig_path, keys, tmp_path / "new" / "{channel}" / "n.####.exr", frames="1",
         channels=("normal", "albedo"), mkdir=True, progress=False)
    assert (tmp_path / "new" / "albedo" / "n.0001.exr").is_file()
    assert (tmp_path / "new" / "n.manifest.json").is_file()


def _mount_tmpfs(folder: Path, options: str) -> bool:
    """Mount a tmpfs on ``folder`` (root only); False where this machine does not allow it."""
    if os.geteuid() != 0:
        return False
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)],
                          capture_output=True)
    return done.returncode == 0


@pytest.fixture
def mounted(tmp_path: Path):
    """``mount(options)``: a tmpfs at a new folder, unmounted after the test."""
    folders: list[Path] = []

    def mount(options: str) -> Path:
        folder = tmp_path / f"mount{len(folders)}"
        folder.mkdir()
        if not _mount_tmpfs(folder, options):
            pytest.skip("needs root and mount to make a read-only or a full file system")
        folders.append(folder)
        return folder

    yield mount
    for folder in folders:
        subprocess.run(["umount", str(folder)], check=False)


def test_unwritable_output_folder(rig, mounted, capsys) -> None:
    rig_path, keys = rig
    out = mounted("ro,size=1m")
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", out / "n.####.exr")
    assert code == 2
    assert f"facerig ERROR: bake: {out}: cannot write (output folder: Read-only file system)" in err
    assert list(out.iterdir()) == []


def test_full_disk_leaves_whole_frames_only(rig, tmp_path: Path, mounted, capsys) -> None:
    rig_path, keys = rig
    reference = tmp_path / "ref"
    reference.mkdir()
    bake(rig_path, keys, reference / "n.####.tif", frames="1-12", compression="none",
         progress=False, workers=1)
    frame_size = (reference / "n.0001.tif").stat().st_size  # ~24 KB uncompressed
    out = mounted(f"size={int(frame_size * 3.5) // 4096 * 4096 + 4096}")
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", out / "n.####.tif",
                       "--frames", "1-12", "--compression", "none", "--workers", 1,
                       "--manifest", tmp_path / "full.manifest.json")
    # a writer that opened and then failed is the machine's failure (exit 1), not bad input
    assert code == 1 and f"{out}/n.00" in err and "cannot write" in err, err
    written = sorted(p.name for p in out.iterdir())
    frames = [name for name in written if name.startswith("n.0")]
    assert 0 < len(frames) < 12 and not [n for n in written if n.startswith(".")]
    for name in frames:  # every frame on disk is whole: the reference's bytes
        assert (out / name).read_bytes() == (reference / name).read_bytes()


# --- UDIM tiles --------------------------------------------------------------------------

def test_a_udim_bake_is_each_tile_s_own_bake_byte_for_byte(tmp_path: Path, capsys) -> None:
    """Tile 1001 has both layers, tile 1002 only ``squint`` (``raise`` has no tile there):
    each tile's sequence is the bake of the plain rig naming that tile's maps."""
    from support.udim import write_udim_rig

    rig_path, keys = write_udim_rig(tmp_path)
    out = tmp_path / "out"
    code, printed, err = run(capsys, "bake", rig_path, keys, "-o",
                             out / "face_{channel}.<UDIM>.####.exr", "--frames", "1-4",
                             "--channels", "normal,albedo", "--mkdir")
    assert code == 0, err
    assert printed.splitlines()[0].startswith("baked 8 of 8 tile frame(s) (1-4 in tiles 1001, "
                                              "1002) in ")
    assert f"normal    {out / 'face_normal.<UDIM>.####.exr'}" in printed
    names = sorted(p.name for p in out.iterdir())
    assert names == ["face.manifest.json"] + sorted(
        f"face_{c}.{t}.{f:04d}.exr" for c in ("albedo", "normal") for t in (1001, 1002)
        for f in range(1, 5))
    for tile in (1001, 1002):
        plain = tmp_path / f"plain{tile}"
        code, _, err = run(capsys, "bake", tmp_path / f"tile{tile}.yaml", keys, "-o",
                           plain / "face_{channel}.####.exr", "--frames", "1-4",
                           "--channels", "normal,albedo", "--mkdir")
        assert code == 0, err
        for name, data in folder_bytes(plain).items():
            channel, frame = name.split(".")[0], name.split(".")[1]
            assert (out / f"{channel}.{tile}.{frame}.exr").read_bytes() == data, name
    assert (out / "face_normal.1001.0004.exr").read_bytes() != \
        (out / "face_normal.1002.0004.exr").read_bytes()

    document = json.loads((out / "face.manifest.json").read_text())
    assert document["tiles"] == [1001, 1002]
    assert document["sequences"]["albedo"] == str(out / "face_albedo.<UDIM>.####.exr")
    assert [(f["frame"], f["tile"]) for f in document["frames"]] == \
        [(f, t) for t in (1001, 1002) for f in range(1, 5)]
    assert "raise.1001.png" in document["inputs"] and "base.1002.png" in document["inputs"]
    frames = read_manifest(out / "face.manifest.json").frames
    assert frames[2, 1002].files["normal"].path == "face_normal.1002.0002.exr"
    assert frames[2, 1002].weights == frames[2, 1001].weights


def test_a_udim_bake_resumes_tile_frame_by_tile_frame(tmp_path: Path) -> None:
    from support.udim import write_udim_rig

    rig_path, keys = write_udim_rig(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    template = out / "n.<UDIM>.####.exr"
    first = bake(rig_path, keys, template, frames="1-6")
    assert (first.baked, first.reused, first.tiles) == (12, 0, (1001, 1002))
    clean = folder_bytes(out)
    (out / "n.1002.0003.exr").unlink()
    (out / "n.1001.0005.exr").write_bytes(clean["n.1001.0005.exr"][:100])
    again = bake(rig_path, keys, template, frames="1-6", resume=True, workers=2)
    assert (again.baked, again.reused) == (2, 10)
    assert folder_bytes(out) == clean
    # a map of one tile changes: the manifest's inputs are one record for the whole bake,
    # so no tile's frames are trusted, until they are baked from it
    write_image(tmp_path / "squint_mask.1002.png", np.ones((32, 32)), bits=8)
    assert bake(rig_path, keys, template, frames="1-6", resume=True).reused == 0
    assert bake(rig_path, keys, template, frames="1-6", resume=True).reused == 12


@pytest.mark.parametrize("rig_name, template, message", [
    ("rig.yaml", "n.####.exr", r"-o {out}/n.####.exr: {tmp}/rig.yaml's maps are UDIM tiles "
                               r"\(1001, 1002\); put <UDIM> where the tile goes \(e.g. "
                               r"face_\{{channel\}}.<UDIM>.####.exr\)"),
    ("tile1001.yaml", "n.<UDIM>.####.exr", r"-o {out}/n.<UDIM>.####.exr: names a <UDIM> "
                                           r"tile, but no map of {tmp}/tile1001.yaml does; "
                                           r"take <UDIM> out"),
])
def test_udim_in_the_output_exactly_where_the_rig_has_tiles(
        tmp_path: Path, capsys, rig_name: str, template: str, message: str) -> None:
    from support.udim import write_udim_rig

    _, keys = write_udim_rig(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    code, _, err = run(capsys, "bake", tmp_path / rig_name, keys, "-o", out / template)
    assert code == 2
    assert re.search(message.format(out=re.escape(str(out)), tmp=re.escape(str(tmp_path))), err)
    assert list(out.iterdir()) == []


def test_a_udim_frame_equals_the_pose_of_each_tile(tmp_path: Path, capsys) -> None:
    """The keys hold the pose ``raised``: each tile's frame is ``facerig pose``'s map of that
    tile, and tile 1002's is the fold of its base and squint alone (raise is not there)."""
    from support.udim import write_udim_rig

    rig_path, _ = write_udim_rig(tmp_path)
    held = tmp_path / "held.yaml"
    held.write_text("channels:\n  browInnerUp: {keys: [{frame: 1, value: 1.0}]}\n"
                    "  eyeSquint_L: {keys: [{frame: 1, value: 0.4}]}\n")
    code, _, err = run(capsys, "bake", rig_path, held, "-o", tmp_path / "f.<UDIM>.#.png",
                       "--frames", "3", "-q")
    assert code == 0, err
    code, _, err = run(capsys, "pose", rig_path, "raised", "-o", tmp_path / "pose.png")
    assert code == 2 and "put <UDIM> where the tile goes (e.g. joy_normal.<UDIM>.png)" in err
    assert not (tmp_path / "pose.png").exists()
    mask = (tmp_path / "squint_mask.1002.png").read_bytes()
    code, _, err = run(capsys, "pose", rig_path, "raised", "-o",
                       tmp_path / "squint_mask.<UDIM>.png")  # each tile's file is an input
    assert code == 2 and "would write over" in err and "squint_mask.1001.png" in err
    assert (tmp_path / "squint_mask.1002.png").read_bytes() == mask
    code, _, err = run(capsys, "pose", rig_path, "raised", "-o", tmp_path / "pose.<UDIM>.png")
    assert code == 0, err
    for tile in (1001, 1002):
        assert (tmp_path / f"f.{tile}.3.png").read_bytes() == \
            (tmp_path / f"pose.{tile}.png").read_bytes()
    mask = read_image(tmp_path / "squint_mask.1002.png")[..., 0]
    expected = blend_stack(read_normals(tmp_path / "base.1002.png"),
                           [read_normals(tmp_path / "squint.png")], "compound",
                           weights=[0.2], masks=[mask])
    np.testing.assert_allclose(read_normals(tmp_path / "f.1002.3.png"), expected, atol=1e-4)


def test_a_rig_in_tension_mode_bakes_its_measured_weights(tmp_path: Path, capsys,
                                                         random_normals) -> None:
    rig_path = write_tension_rig(tmp_path, random_normals(N, N, min_z=0.5))
    keys = write_take(tmp_path / "keys.yaml")
    out = tmp_path / "out"
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", out / "face.####.png", "--mkdir")
    assert code == 0, err
    frames = json.loads((out / "face.manifest.json").read_text())["frames"]
    np.testing.assert_allclose([item["weights"]["smile"] for item in frames],
                               smile_weight(SMILE), atol=2e-6)
    np.testing.assert_allclose([item["weights"]["blink"] for item in frames], BLINK, atol=1e-9)
