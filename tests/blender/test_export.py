"""What ``facerig blender`` puts in its folder: the rig's files as they are, each once,
the head, and a script holding the rig's program, drivers and take; bad input is refused
before anything is written."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from facerig.blender import plan_blender, write_blender
from facerig.blender.export import find_blender, script_text
from facerig.blender.textures import pack_textures
from facerig.errors import InputError, MissingBackend
from facerig.io.images import read_image
from facerig.io.mapfiles import read_mask
from facerig.rig.parse import load_rig
from facerig.rig.weights import load_curves

from support.blender import shrunk_rig
from support.paths import ROOT

TAKE = ROOT / "configs" / "performances" / "demo.csv"


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The arkit52 rig on 32x32 maps."""
    return shrunk_rig(tmp_path_factory.mktemp("rig"), "small", size=32)


def _payload(script: Path) -> dict:
    line = next(l for l in script.read_text().splitlines() if l.startswith("RIG = json.loads("))
    return json.loads(json.loads(line[len("RIG = json.loads("):-1]))


def test_the_folder_holds_the_rigs_files_and_the_script(tmp_path: Path, small: Path) -> None:
    rig = load_rig(small)
    curves = load_curves(TAKE, 30.0)
    written = write_blender(plan_blender(rig, head=ROOT / "maps" / "head.glb", take=curves,
                                         fps=30.0), tmp_path / "out", mkdir=True)
    script = tmp_path / "out" / "facerig_small.py"
    assert script in written
    payload = _payload(script)
    assert payload["rig"] == "small" and payload["layers"] == [layer.name for layer in rig.layers]
    assert len(payload["images"]) == 9  # of the rig's 32 files: Eevee samples some 30
    images = [read_image(tmp_path / "out" / spec["file"]) for spec in payload["images"]]
    assert [spec["data"] for spec in payload["images"]] == ["albedo" not in spec["file"]
                                                            for spec in payload["images"]]
    for kind in ("normal", "albedo"):  # the base's maps as they are
        copy = tmp_path / "out" / payload["images"][("normal", "albedo").index(kind)]["file"]
        assert copy.read_bytes() == rig.base[kind].path.read_bytes()
    # each layer's maps, exactly, wherever its mask is on; its mask, exactly
    plan = pack_textures(rig).plan
    for layer, read in zip(rig.layers, plan.layers):
        texture, channel = read.mask
        mask = read_mask(layer.mask.file.path, layer.mask.index)
        np.testing.assert_array_equal(images[texture][..., channel], mask)
        on = mask > 0
        for kind, image in [("normal", read.normal), ("albedo", read.colour["albedo"][0])]:
            own = read_image(layer.maps[kind].path)[..., :3]
            np.testing.assert_allclose(images[image][on], own[on], atol=1e-6, rtol=0)
    assert (tmp_path / "out" / payload["head"]).read_bytes() == (ROOT / "maps" / "head.glb").read_bytes()
    # the take: every head shape keyed per frame with its curve's values
    take = payload["take"]
    values = np.asarray(take["keys"]["mouthSmileLeft"]["values"])
    seconds = (take["start"] + np.arange(len(values))) / 30.0
    np.testing.assert_allclose(values, curves["MouthSmileLeft"].evaluate(seconds), atol=1e-6)
    assert take["fps"] == 30.0 and len(take["keys"]) == 37
    assert payload["inputs"]["mouthSmileLeft"]["spellings"][0] == "mouthsmileleft"
    assert "import facerig" not in script.read_text() and "yaml" not in script.read_text()


def test_the_script_compiles_and_names_no_facerig_module(tmp_path: Path, small: Path) -> None:
    rig = load_rig(small)
    text = script_text(plan_blender(rig))
    compile(text, "facerig_small.py", "exec")
    imports = {line.split()[1] for line in text.splitlines()
               if line.startswith(("import ", "from "))}
    assert imports <= {"json", "os", "sys", "bpy"}


def test_a_head_blender_cannot_import_shapes_from_is_refused(tmp_path: Path, small: Path) -> None:
    rig = load_rig(small)
    with pytest.raises(InputError, match=r"head.obj: Blender imports a head's shapes from glTF"):
        plan_blender(rig, head=ROOT / "maps" / "head.obj")


def test_a_missing_folder_is_refused_unless_made(tmp_path: Path, small: Path) -> None:
    export = plan_blender(load_rig(small))
    with pytest.raises(InputError, match="output folder does not exist"):
        write_blender(export, tmp_path / "none")
    assert not (tmp_path / "none").exists()


def test_blender_is_found_given_then_on_the_path_then_in_a_venv_beside(tmp_path: Path,
                                                                     monkeypatch) -> None:
    monkeypatch.delenv("FACERIG_BLENDER", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path / "bin"))
    monkeypatch.setattr(sys, "prefix", str(tmp_path / ".venv"))
    with pytest.raises(MissingBackend, match="run.sh setup-blender"):
        find_blender()
    beside = tmp_path / ".venv-blender" / "bin" / "python"
    beside.parent.mkdir(parents=True)
    beside.write_text("#!/bin/sh\n")
    beside.chmod(0o755)
    assert find_blender() == [str(beside)]
    blender = tmp_path / "bin" / "blender"
    blender.parent.mkdir()
    blender.write_text("#!/bin/sh\n")
    blender.chmod(0o755)
    assert find_blender() == [str(blender), "--background", "--factory-startup", "--python"]
    assert find_blender(str(beside)) == [str(beside)]
    with pytest.raises(MissingBackend, match="is not a program"):
        find_blender(str(tmp_path / "nowhere" / "python3"))
