"""The engine's fixtures: ``rig_folder``, the maps of :data:`support.engine.RIG`."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from facerig.io.images import write_image
from facerig.io.mapfiles import write_normals

from support.engine import tilted


@pytest.fixture
def rig_folder(tmp_path: Path) -> Path:
    rng = np.random.default_rng(11)
    shape = (70, 90)
    write_normals(tmp_path / "base.png", tilted(rng, shape, 0.4))
    write_normals(tmp_path / "raise.png", tilted(rng, shape, 0.6))
    write_normals(tmp_path / "furrow.png", tilted(rng, shape, 0.6))
    write_image(tmp_path / "skin.png", rng.random((*shape, 3)), bits=8, colorspace="sRGB")
    write_image(tmp_path / "raise_albedo.png", rng.random((*shape, 4)), bits=8,
                colorspace="sRGB")
    write_image(tmp_path / "cavity.png", rng.random(shape), bits=16)
    write_image(tmp_path / "furrow_cavity.png", rng.random(shape), bits=16)
    masks = np.zeros((*shape, 3))
    masks[5:30, 10:40, 1] = rng.random((25, 30))
    masks[40:66, 20:85, 2] = rng.random((26, 65))
    write_image(tmp_path / "masks.png", masks, bits=8)
    return tmp_path
