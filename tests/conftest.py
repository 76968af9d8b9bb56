"""Shared fixtures: seeded random normal maps, a hypothesis strategy for unit normals, the
storage type of a written file as OpenImageIO reads it, and the ICT-FaceKit head, unpacked
and read once per run (skipped where absent)."""

from __future__ import annotations

import os
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from support.heads import ICT_ARCHIVE, unpack_ict

from facerig.heads import Head, load_head

# CI runs the same examples every time; local runs explore new ones. No deadlines: the
# suite shares two cores.
settings.register_profile("ci", derandomize=True, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


def _tilted(tilt: np.ndarray, azimuth: np.ndarray, min_z: float) -> np.ndarray:
    """Unit normals tilted by ``tilt`` (0..1 of the widest angle allowed by ``min_z``)."""
    theta = tilt.astype(np.float64) * np.arccos(min_z)
    phi = azimuth.astype(np.float64)
    n = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], -1)
    return n.astype(np.float32)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20260101)


@pytest.fixture
def random_normals(rng: np.random.Generator) -> Callable[..., np.ndarray]:
    """``random_normals(h, w, min_z=0.3)``: float32 HxWx3 unit normals with z >= min_z."""

    def make(height: int, width: int, min_z: float = 0.3) -> np.ndarray:
        shape = (height, width)
        return _tilted(rng.random(shape), rng.random(shape) * 2 * np.pi, min_z)

    return make


@pytest.fixture(scope="session")
def normal_arrays() -> Callable[..., st.SearchStrategy[np.ndarray]]:
    """``normal_arrays(shape, min_z)``: a strategy of float32 unit normals with z >= min_z.

    Flat texels and the steepest allowed tilt are among the values drawn.
    """

    def strategy(shape: tuple[int, int], min_z: float) -> st.SearchStrategy[np.ndarray]:
        unit = st.floats(0.0, 1.0, width=32)
        tilt = hnp.arrays(np.float32, shape, elements=unit)
        azimuth = hnp.arrays(np.float32, shape, elements=unit)
        return st.builds(lambda t, p: _tilted(t, p * 2 * np.pi, min_z), tilt, azimuth)

    return strategy


@pytest.fixture(scope="session")
def disk_format() -> Callable[[Path], str]:
    """``disk_format(path)``: the pixel type a file stores (``uint8``, ``half``, ...)."""

    def read(path: Path) -> str:
        image = oiio.ImageInput.open(str(path))
        assert image is not None, oiio.geterror()
        try:
            return str(image.spec().format)
        finally:
            image.close()

    return read


#: A rig of two layers over a base: ``brow`` driven by browInnerUp, ``jaw`` by jawOpen.
TWO_LAYER_RIG = """\
method: compound
base: {normal: base.png}
layers:
  - name: brow
    maps: {normal: brow.png}
    weight: browInnerUp
  - name: jaw
    maps: {normal: jaw.png}
    weight: jawOpen
"""


@pytest.fixture
def two_layer_rig(tmp_path: Path, random_normals: Callable[..., np.ndarray]) -> Path:
    """``tmp_path/rig.yaml``, :data:`TWO_LAYER_RIG`, with its 4x4 maps beside it."""
    from facerig.io.mapfiles import write_normals

    for name in ("base", "brow", "jaw"):
        write_normals(tmp_path / f"{name}.png", random_normals(4, 4, min_z=0.5))
    path = tmp_path / "rig.yaml"
    path.write_text(TWO_LAYER_RIG)
    return path


@pytest.fixture(scope="session")
def wait_for_write() -> Callable[[subprocess.Popen, Path], None]:
    """``wait_for_write(process, folder)``: wait until ``process`` has begun a write into
    ``folder`` (a facerig temporary is there); fail if it ends or 120 s pass first."""

    def wait(process: subprocess.Popen, folder: Path) -> None:
        deadline = time.monotonic() + 120
        while not any(p.name.startswith(".~fr.") for p in folder.iterdir()):
            assert process.poll() is None and time.monotonic() < deadline
            time.sleep(0.01)

    return wait


@pytest.fixture(scope="session")
def ict_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = unpack_ict(tmp_path_factory.mktemp("ict"))
    if folder is None:
        pytest.skip(f"the ICT-FaceKit head is not here ({ICT_ARCHIVE} is absent)")
    return folder


@pytest.fixture(scope="session")
def ict_head(ict_folder: Path) -> Head:
    return load_head(ict_folder)
