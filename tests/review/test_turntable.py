"""Turntables through real EGL renders, real PNG/GIF/MP4 files and the real CLI."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from PIL import Image

from facerig.cli import main
from facerig.errors import InputError
from facerig.io.bundled import BUNDLED_RIG, BUNDLED_TAKE
from facerig.io.images import read_image
from facerig.maps.colour import srgb_to_linear
from facerig.review.frames import FixedSource, Shot, pick_frames
from facerig.heads import load_mesh
from facerig.heads.surface import tangent_mesh
from facerig.review.turntable import render_turntable

SIZE = 64
# the colour each side of the box shows: +x red, -x green, +z blue, -z white (sRGB)
SIDES = {(1, 0, 0): (1, 0, 0), (-1, 0, 0): (0, 1, 0), (0, 0, 1): (0, 0, 1), (0, 0, -1): (1, 1, 1)}


def coloured_box():
    """A cube whose four upright sides each map to their own colour's quarter of a texture."""
    box = trimesh.creation.box()
    box.unmerge_vertices()  # every face its own vertices, so its own UVs
    texture = np.full((2, 4, 3), 0.5, np.float32)
    uv = np.full((len(box.vertices), 2), 0.25)  # top and bottom: grey, row 0
    normals = box.face_normals
    for slot, (side, colour) in enumerate(SIDES.items()):
        texture[1, slot] = colour
        faces = np.flatnonzero(np.all(np.isclose(normals, side), axis=1))
        corners = box.faces[faces].ravel()
        # a small patch inside the texel, so the UVs have area and the tangents exist
        local = box.vertices[corners][:, [0, 1]] + box.vertices[corners][:, [2]]
        uv[corners] = np.column_stack([(slot + 0.5 + 0.2 * local[:, 0]) / 4,
                                       0.25 + 0.1 * local[:, 1]])
    return tangent_mesh(box.vertices, box.faces, uv), texture


def centre_colour(image: np.ndarray) -> np.ndarray:
    middle = image.shape[0] // 2
    return image[middle - 3: middle + 3, middle - 3: middle + 3].reshape(-1, 3).mean(axis=0)


def test_four_frames_turn_the_box_right_handed_about_up(tmp_path):
    mesh, texture = coloured_box()
    flat = np.broadcast_to(np.array([0, 0, 1], np.float32), (4, 4, 3)).copy()
    result = render_turntable(tmp_path / "box.####.png",
                              FixedSource(flat, srgb_to_linear(texture), count=4), mesh=mesh,
                              shot=Shot(size=SIZE, frame="head"))
    frames = [read_image(path)[..., :3] for path in result.frames]
    assert [p.name for p in result.frames] == [f"box.000{i}.png" for i in range(1, 5)]
    assert result.yaws == (0, 90, 180, 270)
    # turning +90 about +y carries +z to +x and -x to +z: the camera sees, in turn,
    # the +z side, the -x side, the -z side, the +x side
    for image, side in zip(frames, [(0, 0, 1), (-1, 0, 0), (0, 0, -1), (1, 0, 0)]):
        hue = centre_colour(image)
        want = np.array(SIDES[side], dtype=float)
        if np.ptp(want) == 0:  # white: every channel alike (lights and highlight are near white)
            assert np.ptp(hue) < 0.15 and hue.min() > 0.5, (side, hue)
        else:  # its colour's channel well above the others (ambient and highlight lift them)
            assert hue[np.argmax(want)] > 1.8 * np.delete(hue, np.argmax(want)).max(), (side, hue)
    assert len({frame.tobytes() for frame in frames}) == 4


def test_the_movie_gif_and_sheet_hold_the_sequence(tmp_path):
    import imageio_ffmpeg

    mesh, texture = coloured_box()
    flat = np.broadcast_to(np.array([0, 0, 1], np.float32), (4, 4, 3)).copy()
    result = render_turntable(tmp_path / "t.####.png",
                              FixedSource(flat, srgb_to_linear(texture), count=5), mesh=mesh,
                              shot=Shot(size=SIZE), fps=10)
    reader = imageio_ffmpeg.read_frames(str(result.mp4))
    meta = next(reader)
    assert tuple(meta["size"]) == (SIZE, SIZE) and meta["fps"] == 10
    assert "h264" in meta["codec"]
    assert sum(1 for _ in reader) == 5
    with Image.open(result.gif) as gif:
        assert gif.n_frames == 5 and gif.size == (SIZE, SIZE)
    sheet = read_image(result.sheet)
    assert sheet.shape[0] > SIZE and sheet.shape[1] > SIZE


def test_a_mesh_without_uvs_is_refused(tmp_path):
    path = tmp_path / "cube.obj"
    trimesh.creation.box().export(path)
    assert "vt " not in path.read_text()
    with pytest.raises(InputError, match="UV coordinates"):
        load_mesh(path)
    code = main(["turntable", str(path), "--maps", str(tmp_path / "n.png"),
                 "-o", str(tmp_path / "t.####.png")])
    assert code == 2
    assert not list(tmp_path.glob("t.*"))


def test_compare_puts_each_method_side_by_side(tmp_path, capsys):
    out = tmp_path / "cmp" / "c.####.png"
    code = main(["turntable", "--rig", str(BUNDLED_RIG), "--curves", str(BUNDLED_TAKE),
                 "--count", "2", "--size", str(SIZE), "--compare", "compound,average",
                 "-o", str(out), "--quiet"])
    assert code == 0 and capsys.readouterr().out == ""
    frame = read_image(out.parent / "c.0001.png")
    assert frame.shape == (SIZE, 2 * SIZE, 4) or frame.shape == (SIZE, 2 * SIZE, 3)
    for name in ("c.mp4", "c.gif", "c.sheet.png"):
        assert (out.parent / name).stat().st_size > 0


def test_without_gl_the_error_names_the_packages(tmp_path):
    import subprocess
    import sys

    env = {"PATH": "/usr/bin:/bin", "__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}
    run = subprocess.run([sys.executable, "-m", "facerig", "turntable", "--maps",
                          str(tmp_path / "missing.png"), "-o", str(tmp_path / "t.####.png")],
                         capture_output=True, text=True, env=env, timeout=120)
    # the missing map is found first: bad input is reported before the machine's failure
    assert run.returncode == 2 and "missing.png" in run.stderr
    normal = tmp_path / "n.png"
    Image.fromarray(np.full((4, 4, 3), (128, 128, 255), np.uint8)).save(normal)
    run = subprocess.run([sys.executable, "-m", "facerig", "turntable", "--maps", str(normal),
                          "--count", "1", "--size", "16", "-o", str(tmp_path / "t.####.png")],
                         capture_output=True, text=True, env=env, timeout=120)
    assert run.returncode == 1
    assert "libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libxrender1" in run.stderr
    assert not (tmp_path / "t.0001.png").exists()


@pytest.mark.parametrize("suffix", [".obj", ".glb", ".ply"])
def test_meshes_keep_their_uvs_through_each_format(tmp_path, suffix):
    sphere = trimesh.creation.icosphere(subdivisions=1)
    uv = np.column_stack([sphere.vertices[:, 0] * 0.4 + 0.5, sphere.vertices[:, 1] * 0.3 + 0.5])
    sphere.visual = trimesh.visual.TextureVisuals(uv=uv)
    path = tmp_path / f"ball{suffix}"
    sphere.export(path)
    mesh = load_mesh(path)
    # every vertex comes back with the UV its position was given (v up, whatever the format)
    expected = np.column_stack([mesh.positions[:, 0] * 0.4 + 0.5, mesh.positions[:, 1] * 0.3 + 0.5])
    np.testing.assert_allclose(mesh.uv, expected, atol=1e-5)


def test_a_swing_sways_to_each_side_and_back(tmp_path):
    mesh, texture = coloured_box()
    flat = np.broadcast_to(np.array([0, 0, 1], np.float32), (4, 4, 3)).copy()
    result = render_turntable(tmp_path / "s.####.png",
                              FixedSource(flat, srgb_to_linear(texture), count=4), mesh=mesh,
                              shot=Shot(size=32, swing=30))
    np.testing.assert_allclose(result.yaws, [0, 30, 0, -30], atol=1e-9)
    frames = [read_image(path) for path in result.frames]
    np.testing.assert_array_equal(frames[0], frames[2])  # the same yaw, the same picture
    # swayed either way, the box shows the side it turns towards: -x (green) at +30, +x (red)
    # at -30, beside the front (blue)
    left, right = frames[1][16, 4:28, :3], frames[3][16, 4:28, :3]
    assert left[:, 1].max() > 0.4 and right[:, 0].max() > 0.4


def _old_outputs(folder):
    """A turntable already in ``folder``: what a refused run must leave as it is."""
    folder.mkdir()
    for name in ("t.0001.png", "t.mp4", "t.gif", "t.sheet.png"):
        (folder / name).write_bytes(b"old " + name.encode())
    return {p.name: p.read_bytes() for p in folder.iterdir()}


@pytest.mark.parametrize("record", ["v nan nan nan", "v 0 inf 0", "vt nan 0.5"])
def test_a_mesh_with_a_value_not_finite_is_refused_naming_its_line(tmp_path, capsys, record):
    """A NaN vertex drew blank frames over the old ones and exited 0."""
    ball = trimesh.creation.icosphere(subdivisions=1)
    ball.visual = trimesh.visual.TextureVisuals(uv=ball.vertices[:, :2] * 0.4 + 0.5)
    path = tmp_path / "ball.obj"
    ball.export(path)
    lines = path.read_text().splitlines()
    where = next(i for i, line in enumerate(lines) if line.startswith(record.split()[0] + " "))
    lines[where + 2] = record
    path.write_text("\n".join(lines) + "\n")
    normal = tmp_path / "n.png"
    Image.fromarray(np.full((4, 4, 3), (128, 128, 255), np.uint8)).save(normal)
    before = _old_outputs(tmp_path / "out")
    code = main(["turntable", str(path), "--maps", str(normal), "--count", "2", "--size", "16",
                 "-o", str(tmp_path / "out" / "t.####.png"), "--quiet"])
    assert code == 2
    err = capsys.readouterr().err
    assert f"{path}:{where + 3}: " in err and "not finite" in err, err
    assert {p.name: p.read_bytes() for p in (tmp_path / "out").iterdir()} == before


@pytest.mark.parametrize("argv, named", [
    (["--yaw", "nan"], "argument --yaw: expected a finite number of degrees, not 'nan'"),
    (["--yaw", "inf"], "argument --yaw: expected a finite number of degrees, not 'inf'"),
    (["--yaw=-inf"], "argument --yaw: expected a finite number of degrees, not '-inf'"),
    (["--swing", "nan"], "argument --swing: expected a finite number of degrees, not 'nan'"),
    (["--count=-3"], "argument --count: expected at least 1 frame, not '-3'"),
    (["--count", "0"], "argument --count: expected at least 1 frame, not '0'"),
])
def test_an_argument_that_draws_nothing_is_refused_naming_it(tmp_path, capsys, argv, named):
    """NaN or infinite degrees drew blank frames over the old ones and exited 0; a negative
    count of a take's frames ended in numpy's traceback (exit 1)."""
    before = _old_outputs(tmp_path / "out")
    with pytest.raises(SystemExit) as caught:
        main(["turntable", "--rig", str(BUNDLED_RIG), "--curves", str(BUNDLED_TAKE), *argv,
              "--size", "16", "-o", str(tmp_path / "out" / "t.####.png"), "--quiet"])
    assert caught.value.code == 2
    assert capsys.readouterr().err.startswith(f"facerig ERROR: turntable: {named}\n")
    assert {p.name: p.read_bytes() for p in (tmp_path / "out").iterdir()} == before


def test_the_library_refuses_what_the_cli_refuses():
    for options in ({"turn": float("nan")}, {"swing": float("inf")}):
        with pytest.raises(InputError, match="expected a finite number of degrees"):
            Shot(**options)
    with pytest.raises(InputError, match="a count of -3 frames: expected at least 1"):
        pick_frames(np.arange(10), -3)
    with pytest.raises(InputError, match="a turntable of 0 frames"):
        FixedSource(np.zeros((1, 1, 3)), count=0)
