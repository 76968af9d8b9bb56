"""The game-engine verbs end to end: ``prepare --check`` lists every problem of a bad
config and writes nothing."""

from __future__ import annotations

import subprocess
import sys

from support.gamekit import CONFIG, make_config


def test_check_writes_nothing_and_a_bad_config_lists_every_problem(tmp_path):
    config = make_config(tmp_path, "size: 100\nformat: exr\n")
    run = [sys.executable, "-m", "facerig", "prepare", "--check", str(config)]
    result = subprocess.run(run, capture_output=True, text=True)
    assert result.returncode == 2
    assert "prepare.yaml:5:9: format must be png or tga" in result.stderr
    assert "size 100 must divide" in result.stderr
    config.write_text(CONFIG.format(extra=""))
    result = subprocess.run(run, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "tiny_brow_normal.png" in result.stdout
    assert not (tmp_path / "out").exists()
