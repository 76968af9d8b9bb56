"""Blender for the tests: the Python with bpy that ``./run.sh test`` installs in
``.venv-blender`` (tests that need it skip, saying why, where it is absent), the job
runner of :mod:`support.blender_job`, and the bundled rigs shrunk for quick bakes."""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from facerig.io.images import read_image, write_image

from support.paths import ROOT

#: The Python with bpy (``$FACERIG_BLENDER_PYTHON`` overrides it).
PYTHON = Path(os.environ.get("FACERIG_BLENDER_PYTHON", ROOT / ".venv-blender" / "bin" / "python"))
JOB = Path(__file__).with_name("blender_job.py")


def blender_python() -> Path:
    """The Python with bpy, or a skip that says how to get one."""
    if not PYTHON.is_file():
        pytest.skip(f"no Blender: {PYTHON} does not exist (./run.sh test installs bpy 5.0.1 "
                    f"there where a wheel fits this platform and Python 3.11)")
    return PYTHON


def run_blender(*args: str | Path, timeout: float = 240) -> subprocess.CompletedProcess:
    """``args`` run by the Python with bpy, headless; its output checked for success."""
    run = subprocess.run([str(blender_python()), *map(str, args)], capture_output=True,
                         text=True, timeout=timeout, env={**os.environ, "PYTHONNOUSERSITE": "1"})
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return run


def run_job(folder: Path, job: dict) -> None:
    """:mod:`support.blender_job` run on ``job``."""
    path = folder / "job.json"
    path.write_text(json.dumps(job))
    run_blender(JOB, path)


def shrunk_rig(folder: Path, name: str, *, method: str = "compound", mode: str | None = None,
               size: int = 128, source: Path = ROOT / "configs" / "arkit52.yaml") -> Path:
    """``source`` with every map it names averaged down to ``size`` square (written once in
    ``folder``/maps), under the name ``name``, with ``method`` and each layer's albedo
    ``mode``."""
    maps = folder / "maps"
    maps.mkdir(exist_ok=True)
    text = source.read_text()
    for rel in sorted(set(re.findall(r"\.\./maps/[\w/]+\.png", text))):
        target = maps / rel.replace("../maps/", "").replace("/", "_")
        if not target.exists():
            pixels = read_image(source.parent / rel)
            k = pixels.shape[0] // size
            small = pixels.reshape(size, k, size, k, -1).mean(axis=(1, 3))
            albedo = "albedo" in rel
            write_image(target, small, bits=16 if not albedo else 8,
                        colorspace="sRGB" if albedo else "Raw")
        text = text.replace(rel, f"maps/{target.name}")
    text = re.sub(r"^name: .*$", f"name: {name}", text, count=1, flags=re.M)
    text = re.sub(r"^method: .*$", f"method: {method}", text, count=1, flags=re.M)
    if mode is not None:
        text = re.sub(r"^(    maps: \{.*\})$", rf"\1\n    modes: {{albedo: {mode}}}", text,
                      flags=re.M)
    path = folder / f"{name}.yaml"
    path.write_text(text)
    return path


def eight_bit_steps(a: np.ndarray, b: np.ndarray) -> float:
    """The largest difference of two 0..1 arrays, in 8-bit steps (1/255)."""
    return float(np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64)).max() * 255)
