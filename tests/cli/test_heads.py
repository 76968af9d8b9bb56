"""``facerig deform`` end to end: each frame's mesh from a head's shapes and a take, UVs and
materials kept; bad heads exit 2 and write nothing."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from support.heads import FACECAP, NEUTRAL, folder_of, shape_text

from facerig.cli import main
from facerig.heads import deform, load_head
from facerig.heads.meshfiles import write_mesh
from facerig.heads.strainmaps import PNG_SCALE
from facerig.io.images import read_image

TAKE = """\
fps: 24
channels:
  JawOpen:
    keys: [{frame: 1, value: 0}, {frame: 3, value: 1}]
  mouthSmile_L:
    keys: [{frame: 1, value: 0.5}, {frame: 3, value: 0.5}]
"""


@pytest.fixture
def head(tmp_path: Path) -> Path:
    return folder_of(tmp_path, {
        "generic_neutral_mesh.obj": NEUTRAL,
        "jawOpen.obj": shape_text({0: (0, -1, 0), 1: (1, -0.5, 0)}),
        "mouthSmileLeft.obj": shape_text({6: (1.5, 2.5, 0)}),
    })


@pytest.fixture
def take(tmp_path: Path) -> Path:
    path = tmp_path / "take.yaml"
    path.write_text(TAKE)
    return path


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".glb"])
def test_each_frame_is_the_head_deformed_by_its_weights(tmp_path, head, take, suffix, capsys):
    out = tmp_path / "out"
    out.mkdir()
    code = main(["deform", str(head), str(take), "-o", str(out / f"f.####{suffix}"),
                 "--quiet"])
    assert code == 0 and capsys.readouterr().err == ""
    assert sorted(p.name for p in out.iterdir()) == [f"f.{n:04d}{suffix}" for n in (1, 2, 3)]
    source = load_head(head)
    for frame, jaw in ((1, 0.0), (2, 0.5), (3, 1.0)):
        written = load_head(out / f"f.{frame:04d}{suffix}")
        assert len(written.shapes) == 0
        expected = deform(source, np.array([jaw, 0.5]))
        np.testing.assert_allclose(written.positions[written.vertex_source],
                                   expected[source.vertex_source], atol=1e-6)
        np.testing.assert_allclose(written.uv, source.uv, atol=1e-6)
        if suffix != ".ply":  # PLY keeps the material as a face number, not a name
            assert written.materials == ("skin", "lips")
            assert np.array_equal(written.face_material, source.face_material)


def test_a_rig_may_drive_a_shape_itself(tmp_path, head, take):
    rig = tmp_path / "rig.yaml"
    (tmp_path / "base.png").write_bytes(b"")
    rig.write_text("base: {normal: base.png}\nlayers:\n  - name: l\n    maps: {normal: base.png}\n"
                   "    weight: jawOpen\nshapes:\n  mouthSmileLeft: {input: jawOpen, gain: 2}\n")
    out = tmp_path / "r.####.obj"
    assert main(["deform", str(head), str(take), "--rig", str(rig), "--frames", "3",
                 "-o", str(out), "--quiet"]) == 0
    written = load_head(tmp_path / "r.0003.obj")
    np.testing.assert_allclose(written.positions[6], [1.5, 1.5 + 2 * 1.0, 0], atol=1e-6)


#: Shape files beside the neutral that a head folder refuses, and what the error says.
BAD_SHAPES = {
    "count": ({"bad.obj": NEUTRAL.replace("v 1.5 1.5 0\n", "")}, "6 vertices, where the neutral"),
    "faces": ({"bad.obj": NEUTRAL.replace("f 2/2 5/5 6/6 7/7 3/8", "f 2/2 5/5 6/6 3/8")},
              "face 2 joins other vertices than face 2"),
    "nan": ({"bad.obj": shape_text({2: (1, float("inf"), 0)})},
            "bad.obj:5: the position of vertex 2 is not finite"),
    "twice": ({"jawOpen.obj": shape_text({0: (0, -1, 0)}),
               "JAWOPEN.obj": shape_text({0: (0, -1, 0)})}, "is named twice"),
}


def bad_head(tmp_path: Path, case: str) -> tuple[Path, str]:
    """A head of the kind ``case`` names, and what its error says."""
    if case in BAD_SHAPES:
        files, message = BAD_SHAPES[case]
        return folder_of(tmp_path, {"generic_neutral_mesh.obj": NEUTRAL, **files}), message
    if case in ("no shapes", "glTF without targets"):
        still = tmp_path / "still.obj"
        still.write_text(NEUTRAL)
        if case == "no shapes":
            return still, "the head has no blendshapes"
        glb = write_mesh(tmp_path / "still.glb", load_head(still), load_head(still).positions)
        return glb, "the head has no blendshapes"
    zero = tmp_path / "zero" / "generic_neutral_mesh.obj"  # a neutral that never ends
    zero.parent.mkdir()
    zero.symlink_to("/dev/zero")
    return zero.parent, "larger than the 256 MiB limit"


@pytest.mark.parametrize("case", [*BAD_SHAPES, "no shapes", "glTF without targets",
                                  "over the limit"])
def test_a_bad_head_exits_2_and_writes_nothing(tmp_path, take, case, capsys):
    path, message = bad_head(tmp_path, case)
    out = tmp_path / "out"
    out.mkdir()
    code = main(["deform", str(path), str(take), "-o", str(out / "f.####.obj"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("facerig ERROR: deform: ") and message in err
    assert list(out.iterdir()) == []


def test_an_output_no_writer_has_is_refused_first(tmp_path, head, take, capsys):
    assert main(["deform", str(head), str(take), "-o", str(tmp_path / "f.####.fbx")]) == 2
    assert "cannot write a mesh as '.fbx'" in capsys.readouterr().err


@pytest.mark.skipif(not FACECAP.is_file(), reason=f"three.js's facecap.glb is not here ({FACECAP})")
def test_facecap_plays_its_own_animation(tmp_path, capsys):
    out = tmp_path / "face.####.glb"
    assert main(["deform", str(FACECAP), str(FACECAP), "--frames", "1,120", "-o", str(out),
                 "--quiet"]) == 0
    first, later = (load_head(tmp_path / f"face.{n:04d}.glb") for n in (1, 120))
    assert np.abs(first.positions - later.positions).max() > 1e-3


def test_a_missing_folder_is_refused_unless_asked_for_and_removed_on_failure(tmp_path, head,
                                                                              take, capsys):
    out = tmp_path / "new" / "f.####.obj"
    assert main(["deform", str(head), str(take), "-o", str(out), "--quiet"]) == 2
    assert "does not exist (--mkdir makes it)" in capsys.readouterr().err
    still = tmp_path / "still.obj"
    still.write_text(NEUTRAL)
    assert main(["deform", str(still), str(take), "-o", str(out), "--mkdir", "--quiet"]) == 2
    assert not (tmp_path / "new").exists()
    assert main(["deform", str(head), str(take), "-o", str(out), "--mkdir", "--quiet"]) == 0
    assert len(list((tmp_path / "new").iterdir())) == 3


# facerig strain: each shape's strain maps, the sidecar and the contact sheet.


def test_strain_writes_every_shape_maps_and_a_contact_sheet(tmp_path, head, capsys):
    out = tmp_path / "strain"
    assert main(["strain", str(head), "-o", str(out), "--size", "32"]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("2 shapes, ") and f"8 files in {out}" in captured.out
    names = {f"{s}_{k}.1001.png" for s in ("jawOpen", "mouthSmileLeft")
             for k in ("compression", "stretch", "direction")}
    assert {p.name for p in out.iterdir()} == names | {"strain.1001.json",
                                                       "compression_sheet.1001.png"}
    sidecar = json.loads((out / "strain.1001.json").read_text())
    assert sidecar["materials"] == ["skin", "lips"] and sidecar["size"] == [32, 32]
    # jawOpen moves vertices 1 and 2 of the quad; its strain is the file's, on its texels
    compression = read_image(out / "jawOpen_compression.1001.png")[..., 0] * PNG_SCALE
    assert compression.max() == pytest.approx(sidecar["shapes"]["jawOpen"]["max_compression"],
                                              abs=PNG_SCALE / 65535)
    sheet = read_image(out / "compression_sheet.1001.png")
    assert sheet.shape[2] == 3 and sheet.shape[1] > 2 * 128


def test_strain_exr_and_a_chosen_shape(tmp_path, head):
    out = tmp_path / "strain"
    assert main(["strain", str(head), "-o", str(out), "--size", "16", "--format", "exr",
                 "--shapes", "mouthSmileLeft", "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == [
        "compression_sheet.1001.png", "mouthSmileLeft_compression.1001.exr",
        "mouthSmileLeft_direction.1001.exr", "mouthSmileLeft_stretch.1001.exr", "strain.1001.json"]


@pytest.mark.parametrize("shapes", [["--shapes", "jawOpen,mouthSmileLeft"],
                                    ["--shapes", "jawOpen", "--shapes", "mouthSmileLeft"]])
def test_strain_shapes_are_a_comma_list_or_repeated(tmp_path, head, shapes):
    out = tmp_path / "strain"
    assert main(["strain", str(head), "-o", str(out), "--size", "16", *shapes, "--quiet"]) == 0
    sidecar = json.loads((out / "strain.1001.json").read_text())
    assert sorted(sidecar["shapes"]) == ["jawOpen", "mouthSmileLeft"]


@pytest.mark.parametrize("extra, message", [
    (["--shapes", "nosuch"], "no shape named 'nosuch'"),
    (["--tile", "1002"], "no triangle's UVs lie in tile 1002 (they lie in 1001)"),
    (["--material", "skni"], "no material named 'skni' (it has skin, lips); did you mean 'skin'?"),
    (["--size", "0"], "size 0: expected a texel count 1 to 16384"),
])
def test_strain_refuses_a_bad_request_and_writes_nothing(tmp_path, head, extra, message, capsys):
    out = tmp_path / "strain"
    assert main(["strain", str(head), "-o", str(out), "--size", "16", *extra]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_strain_needs_blendshapes(tmp_path, capsys):
    still = folder_of(tmp_path, {"generic_neutral_mesh.obj": NEUTRAL})
    assert main(["strain", str(still), "-o", str(tmp_path / "out")]) == 2
    assert "the head has no blendshapes" in capsys.readouterr().err


def test_strain_warns_of_turned_over_triangles_even_when_quiet(tmp_path, capsys):
    folded = folder_of(tmp_path, {"generic_neutral_mesh.obj": NEUTRAL,
                                  "fold.obj": shape_text({2: (-0.2, -0.2, 0)})})
    assert main(["strain", str(folded), "-o", str(tmp_path / "out"), "--size", "16",
                 "--quiet"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("warning: fold: turns over ") and err.count("\n") == 1
