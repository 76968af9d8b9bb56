"""What every verb promises about its outputs: argument errors in facerig's own words,
outputs that land together or not at all, and interrupts that leave nothing behind,
tested with real processes and real signals."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from facerig.cli import main

FACERIG = [sys.executable, "-m", "facerig"]


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


@pytest.mark.parametrize("argv, verb, reason", [
    (["blend"], "blend", "the following arguments are required: BASE"),
    (["pose", "rig.yaml"], "pose", "the following arguments are required: NAME"),
    (["nosuch"], "usage", "invalid choice: 'nosuch'"),
    (["testmaps", "-o", "x", "--size", "big"], "testmaps", "argument --size: invalid int value"),
])
def test_argument_errors_read_as_facerig_errors(argv, verb, reason, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    first, usage = err.splitlines()[0], err.splitlines()[1]
    assert first.startswith(f"facerig ERROR: {verb}: ") and reason in first
    assert usage.startswith("usage: facerig")


def test_a_verb_that_fails_half_way_keeps_every_earlier_output(tmp_path, capsys):
    """compare writes a table, its data and a picture: a picture it cannot write (its name
    is taken by a folder) must leave the old table and data as they were."""
    out = tmp_path / "compare"
    assert main(["compare", "-o", str(out), "--size", "32", "--quiet"]) == 0
    before = _snapshot(out)
    (out / "comparison.png").unlink()
    (out / "comparison.png").mkdir()
    assert main(["compare", "-o", str(out), "--size", "48", "--quiet"]) == 2
    assert "comparison.png: cannot write, it is a folder" in capsys.readouterr().err
    after = _snapshot(out)
    assert after == {k: v for k, v in before.items() if k != "comparison.png"}
    assert sorted(p.name for p in out.iterdir()) == ["comparison.json", "comparison.md",
                                                     "comparison.png"]


def test_a_failed_verb_removes_the_folders_it_made(tmp_path, capsys):
    out = tmp_path / "new" / "deeper"
    (tmp_path / "new").mkdir()
    code = main(["demo", "-o", str(out), "--size", "32", "--quiet",
                 "--rig", str(tmp_path / "missing.yaml")])
    assert code == 2 and "missing.yaml: rig file does not exist" in capsys.readouterr().err
    assert list((tmp_path / "new").iterdir()) == []


@pytest.mark.parametrize("sig, code, word", [(signal.SIGTERM, 143, "terminated"),
                                             (signal.SIGINT, 130, "interrupted")])
def test_a_signal_mid_write_leaves_the_old_outputs_and_no_temporaries(tmp_path, sig, code, word,
                                                                       wait_for_write):
    out = tmp_path / "maps"
    subprocess.run([*FACERIG, "testmaps", "-o", str(out), "--size", "16", "--quiet"], check=True)
    before = _snapshot(out)
    run = subprocess.Popen([*FACERIG, "testmaps", "-o", str(out), "--size", "1024", "--quiet"],
                           stderr=subprocess.PIPE, text=True)
    wait_for_write(run, out)
    run.send_signal(sig)
    _, err = run.communicate(timeout=60)
    assert run.returncode == code
    assert f"facerig ERROR: testmaps: {word}; nothing was written" in err
    assert _snapshot(out) == before
    assert sorted(p.name for p in out.iterdir()) == sorted(before)


def test_temporaries_of_a_killed_run_are_removed_by_the_next(tmp_path, wait_for_write):
    out = tmp_path / "maps"
    out.mkdir()
    run = subprocess.Popen([*FACERIG, "testmaps", "-o", str(out), "--size", "1024", "--quiet"])
    wait_for_write(run, out)
    os.kill(run.pid, signal.SIGKILL)
    run.wait()
    assert any(p.name.startswith(".~fr.") for p in out.iterdir())  # SIGKILL cannot clean up
    subprocess.run([*FACERIG, "testmaps", "-o", str(out), "--size", "16", "--quiet"], check=True)
    assert sorted(p.name for p in out.iterdir()) == ["base.png", "cross.png", "truth.png",
                                                     "undesired.png"]
