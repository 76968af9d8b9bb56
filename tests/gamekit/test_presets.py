"""The game presets: each reads clean and holds only settings, every engine's preset loads
with its convention and packing, and ``facerig presets --settings`` is built from the
table of settings."""

from __future__ import annotations

import subprocess
import sys

from facerig.gamekit.presets import (PRESET_FOLDER, SETTINGS, preset_names, read_settings,
                                     settings)

from support.paths import ROOT


def test_every_preset_reads_clean_and_writes_only_settings():
    for name in preset_names():
        read_settings(name)  # raises on any problem, placed in the preset's file
        text = (PRESET_FOLDER / f"{name}.yaml").read_text()
        keys = {line.split(":")[0] for line in text.splitlines()
                if line and not line.startswith((" ", "#"))}
        assert keys <= {"inherit", *SETTINGS}, name


def test_settings_help_is_built_from_the_table():
    result = subprocess.run([sys.executable, "-m", "facerig", "presets", "--settings"],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    for setting in SETTINGS.values():
        line = next(x for x in result.stdout.splitlines() if x.split()[:1] == [setting.name])
        assert setting.expected in line and setting.help in line
    assert "(default [glsl])" in result.stdout and "(default true)" in result.stdout


def test_every_preset_loads_and_unreal_is_directx_grouped_per_wrinkle_map():
    assert set(preset_names()) >= {"unreal", "unity", "godot", "generic"}
    unreal = settings("unreal")
    assert unreal.convention == "dx" and unreal.power_of_two
    assert (unreal.groups, unreal.masks) == ("by_map", "by_group")
    assert settings("unity").convention == settings("godot").convention == "gl"
