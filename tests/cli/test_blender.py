"""The ``blender`` verb end to end: it writes the folder and says how to use it; a head it
cannot import is refused (exit 2) and a .blend without Blender is the machine's failure
(exit 1), each before anything is written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from support.blender import shrunk_rig
from support.paths import ROOT


def _run(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "facerig", "blender", *args],
                          capture_output=True, text=True, env=env)


def test_blender_writes_the_folder_and_refuses_bad_input_first(tmp_path: Path) -> None:
    rig = shrunk_rig(tmp_path, "small", size=32)
    out = tmp_path / "out"
    result = _run(str(rig), "-o", str(out), "--mkdir", "--head", str(ROOT / "maps" / "head.obj"))
    assert result.returncode == 2
    assert "Blender imports a head's shapes from glTF" in result.stderr
    assert not out.exists()
    # a Blender that is not there is told before anything is written (how one is found
    # when none is named: tests/blender/test_export.py)
    missing = {**os.environ, "FACERIG_BLENDER": str(tmp_path / "no" / "blender")}
    result = _run(str(rig), "-o", str(out), "--mkdir", "--blend", env=missing)
    assert result.returncode == 1 and "no/blender (--blender or $FACERIG_BLENDER) is not " \
        "a program" in result.stderr and "pip install bpy" in result.stderr
    assert not out.exists()
    result = _run(str(rig), "-o", str(out), "--mkdir")
    assert result.returncode == 0, result.stderr
    assert "run facerig_small.py" in result.stdout
    assert (out / "facerig_small.py").is_file() and (out / "maps" / "base_normal.png").is_file()
