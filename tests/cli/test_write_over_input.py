"""No verb writes over a file it reads: an output that is one of the command's inputs
(the same path, through a symbolic link, or a hard link of it) is refused with exit 2,
naming the output, the input and the input's role, before anything is written. Through
the real CLI: bake (its frames are written by worker processes, so the plan refuses
them), prepare, blend, pose and weights. The rule's own cases on InputFiles:
io/test_files.py."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from facerig.batch import plan_bake
from facerig.cli import main
from facerig.errors import InputError
from support.bake import write_rig
from support.gamekit import make_config


FACERIG = [sys.executable, "-m", "facerig"]


def _snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (temporaries too), by relative path."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


@pytest.fixture
def sequence_rig(tmp_path: Path) -> Path:
    """The bake test's rig whose base normal map is ``face.0001.png``, in ``tmp_path``."""
    rig, _ = write_rig(tmp_path, size=8)
    (tmp_path / "base.png").rename(tmp_path / "face.0001.png")
    rig.write_text(rig.read_text().replace("normal: base.png", "normal: face.0001.png"))
    return rig


def test_bake_refuses_a_frame_over_the_rig_s_base_map(sequence_rig: Path) -> None:
    folder = sequence_rig.parent
    before = _snapshot(folder)
    run = subprocess.run([*FACERIG, "bake", "rig.yaml", "keys.yaml", "-o", "face.####.png",
                          "--frames", "1-3", "--workers", "2", "-q"],
                         cwd=folder, capture_output=True, text=True, timeout=300)
    assert run.returncode == 2, run.stderr
    assert run.stderr == (
        f"facerig ERROR: bake: -o face.####.png: frame 1's normal file "
        f"{folder / 'face.0001.png'}: would write over face.0001.png (the base normal map "
        f"of rig.yaml), which this command reads; nothing was written: choose another "
        f"output\n")
    assert _snapshot(folder) == before  # no frame, no manifest


def test_bake_refuses_a_manifest_over_its_curves(sequence_rig: Path, tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"the manifest .*keys\.yaml: would write over "
                                         r".*keys\.yaml \(the curve file\)"):
        plan_bake(sequence_rig, tmp_path / "keys.yaml", tmp_path / "out.####.png", fps=24,
                  frames="1-2", manifest=tmp_path / "keys.yaml")


def test_prepare_refuses_an_output_over_the_rig_s_base_map(tmp_path: Path) -> None:
    config = make_config(tmp_path)
    config.write_text(config.read_text().replace("output: out", "output: ."))
    (tmp_path / "base_normal.png").rename(tmp_path / "tiny_base_normal.png")  # the output's name
    rig = tmp_path / "tiny.yaml"
    rig.write_text(rig.read_text().replace("base_normal.png", "tiny_base_normal.png"))
    before = _snapshot(tmp_path)
    run = subprocess.run([*FACERIG, "prepare", "prepare.yaml", "--quiet"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 2, run.stderr
    assert run.stderr.endswith(
        "facerig ERROR: prepare: tiny_base_normal.png: would write over tiny_base_normal.png "
        "(the base normal map of tiny.yaml), which this command reads; nothing was written: "
        "choose another output\n")
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize("output, input_, role", [
    ("raise.png", "raise.png", "the map of layer 1"),
    ("masks.png", "masks.png", "the mask of layer 1"),
    ("link.png", "base.png", "the base map"),  # a symbolic link to the base
    ("hard.png", "base.png", "the base map"),  # a hard link of it
])
def test_blend_refuses_an_output_over_any_of_its_maps(tmp_path, monkeypatch, capsys, output,
                                                      input_, role) -> None:
    write_rig(tmp_path, size=8)
    (tmp_path / "link.png").symlink_to("base.png")
    os.link(tmp_path / "base.png", tmp_path / "hard.png")
    monkeypatch.chdir(tmp_path)
    before = _snapshot(tmp_path)
    assert main(["blend", "base.png", "raise.png", "--masks", "masks.png:G", "-o",
                 output]) == 2
    assert capsys.readouterr().err == (
        f"facerig ERROR: blend: {output}: would write over {input_} ({role}), which this "
        f"command reads; nothing was written: choose another output\n")
    assert _snapshot(tmp_path) == before
    assert main(["blend", "base.png", "raise.png", "-o", "out.png"]) == 0  # elsewhere: fine


@pytest.mark.parametrize("argv, message", [
    (["pose", "rig.yaml", "raised", "-o", "masks.png"],
     "masks.png: would write over masks.png (the layer 'raise' mask map of rig.yaml)"),
    (["weights", "rig.yaml", "keys.yaml", "-o", "keys.yaml"],
     "keys.yaml: would write over keys.yaml (the curve file)"),
    (["weights", "rig.yaml", "keys.yaml", "-o", "rig.yaml"],
     "rig.yaml: would write over rig.yaml (the rig file)"),
])
def test_other_verbs_refuse_an_output_over_an_input(tmp_path, monkeypatch, capsys, argv,
                                                    message) -> None:
    write_rig(tmp_path, size=8)
    monkeypatch.chdir(tmp_path)
    before = _snapshot(tmp_path)
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith(f"facerig ERROR: {argv[0]}: {message}, which "
                                              f"this command reads; nothing was written")
    assert _snapshot(tmp_path) == before
