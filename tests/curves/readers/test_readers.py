"""The reader registry: one entry per file type, each saying where a file's rate comes
from, and the dispatcher's options and errors."""

from __future__ import annotations

import pytest

from facerig.curves.readers import READERS, read_curves
from facerig.errors import InputError


def test_registry_covers_every_format():
    assert list(READERS) == [".anim", ".csv", ".yaml", ".yml", ".json", ".gltf", ".glb"]
    assert all(callable(entry.reader) and entry.rate for entry in READERS.values())
    # each entry says where a file's rate comes from when the file does not state it
    assert {s: e.rate_option for s, e in READERS.items()} == {
        ".anim": "fps", ".csv": "take_fps", ".yaml": "fps", ".yml": "fps", ".json": "fps",
        ".gltf": None, ".glb": None}


def test_rate_options_reach_only_their_formats(tmp_path):
    text = "channels:\n  a:\n    keys:\n      - {frame: 30, value: 1}\n"
    (tmp_path / "k.yaml").write_text(text)
    notes: list[str] = []
    assert read_curves(tmp_path / "k.yaml", fps=60, report=notes.append)["a"].start == 0.5
    assert notes == [f"{tmp_path / 'k.yaml'}: keyframes (YAML), keys in frames at its fps, "
                     "else at the fps given (60 fps given)"]
    with pytest.raises(InputError, match="a take's timecode rate \\(take_fps\\) was given, "
                                         "but a keyframes \\(YAML\\) has no timecode"):
        read_curves(tmp_path / "k.yaml", take_fps=60)
    with pytest.raises(InputError, match="the option gaps does not apply to a keyframes"):
        read_curves(tmp_path / "k.yaml", gaps="hold")


def test_dispatcher_errors(tmp_path):
    with pytest.raises(InputError, match="missing.anim: curve file does not exist"):
        read_curves(tmp_path / "missing.anim")
    (tmp_path / "take.txt").write_text("hello")
    with pytest.raises(InputError, match="unknown curve file type '.txt'; expected one of"):
        read_curves(tmp_path / "take.txt")
    (tmp_path / "folder.anim").mkdir()
    with pytest.raises(InputError, match="is a folder"):
        read_curves(tmp_path / "folder.anim")
