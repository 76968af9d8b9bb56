"""The prepare config as YAML: read by the guarded tree reader, every problem placed at
FILE:LINE:COLUMN, hostile files refused at once through the real CLI, and its settings
laid over the preset's."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from facerig.gamekit.config import load_config
from facerig.gamekit.presets import NAME_TEMPLATES, settings
from facerig.io.yamltree import MAX_NODES, QUOTED

from support.paths import ROOT


def _prepare(*args: str, timeout: float = 60) -> tuple[subprocess.CompletedProcess, float]:
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-m", "facerig", "prepare", *args],
                            capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    return result, time.perf_counter() - start


def _bomb() -> str:
    """Nine levels of ten aliases each: 10**9 strings if expanded."""
    lines = ["a: &a [x, x, x, x, x, x, x, x, x, x]"]
    for prev, name in zip("abcdefgh", "bcdefghi"):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 10) + "]")
    return "\n".join(["rig: rig.yaml", *lines, "poses: *i"]) + "\n"


def test_an_alias_bomb_config_is_refused_at_once_naming_the_file_and_the_limit(tmp_path):
    config = tmp_path / "bomb.yaml"
    config.write_text(_bomb())
    result, seconds = _prepare("--check", str(config))
    assert result.returncode == 2, result.stderr
    assert seconds < 10
    assert f"{config}:" in result.stderr
    assert f"expands to more than {MAX_NODES} values through its aliases" in result.stderr


def test_a_config_nested_past_the_limit_is_refused(tmp_path):
    config = tmp_path / "deep.yaml"
    config.write_text("rig: rig.yaml\nposes: " + "[" * 5000 + "]" * 5000 + "\n")
    result, _ = _prepare("--check", str(config))
    assert result.returncode == 2
    assert "nested deeper than the 64-level limit" in result.stderr


@pytest.mark.parametrize("content", [
    "hello world, this is a log line and no rig at all\n" * 20000,  # about 1 MB, one scalar
    "x" * 5000,
])
def test_a_rig_that_is_no_yaml_is_quoted_one_line_at_most(tmp_path, content):
    (tmp_path / "notes.txt").write_text(content)
    config = tmp_path / "c.yaml"
    config.write_text("rig: notes.txt\n")
    result, _ = _prepare("--check", str(config))
    assert result.returncode == 2
    quoted = next(line for line in result.stderr.splitlines() if "notes.txt:1:1" in line)
    assert "the rig must be a mapping, not '" in quoted and quoted.endswith("'...")
    assert len(quoted) < len(str(tmp_path)) + 60 + QUOTED
    assert len(result.stderr) < 1000


def test_a_png_given_as_the_rig_is_refused_without_its_bytes(tmp_path):
    (tmp_path / "face.png").write_bytes((ROOT / "maps" / "base_albedo.png").read_bytes())
    config = tmp_path / "c.yaml"
    config.write_text("rig: face.png\n")
    result, _ = _prepare("--check", str(config))
    assert result.returncode == 2
    assert "face.png: exists but is not UTF-8 text" in result.stderr
    assert len(result.stderr) < 500


def test_every_problem_is_placed_as_field_must_be_not(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("rig: r.yaml\npreset: unreal\nbits: 12\nshaders: [glsl, cg]\n"
                      "names: {shader: 'X_{pose}'}\ngroups: {wm1: brow}\nsize: 0\n")
    _, problems = load_config(config)
    assert [str(p).removeprefix(f"{config}:") for p in problems] == [
        "3:7: bits must be 8 or 16, not '12'",
        "4:17: shaders[1] must be glsl or hlsl or gdshader, not 'cg'",
        "5:17: names.shader must be a template using {rig}, not 'X_{pose}'",
        "6:15: groups.wm1 must be a list of layer names, not 'brow'",
        "7:7: size must be null or a size 1..16384, not '0'",
    ]


def test_a_setting_written_wrong_takes_its_default_and_the_rest_still_apply(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("rig: r.yaml\npreset: unreal\nformat: exr\nmips: true\n")
    loaded, problems = load_config(config)
    assert len(problems) == 1 and loaded.settings.format == "png" and loaded.settings.mips


def test_a_config_field_overrides_the_preset_and_names_merge_key_by_key(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("rig: r.yaml\npreset: unreal\nconvention: gl\nnames: {shader: 'X_{rig}'}\n")
    loaded, problems = load_config(config)
    s = loaded.settings
    assert problems == [] and s.convention == "gl" and s.format == "tga"
    assert s.names["shader"] == "X_{rig}"
    assert s.names["base_normal"] == settings("unreal").names["base_normal"] == "T_{rig}_N"
    assert settings("generic").names["mip"] == NAME_TEMPLATES["mip"][0]
