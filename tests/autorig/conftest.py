"""The ICT-FaceKit head for the autorig's tests, unpacked once per run and read once
(skipped where absent)."""

from __future__ import annotations

from pathlib import Path

import pytest
from support.heads import ICT_ARCHIVE, unpack_ict

from facerig.heads import Head, load_head


@pytest.fixture(scope="session")
def ict_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = unpack_ict(tmp_path_factory.mktemp("ict"))
    if folder is None:
        pytest.skip(f"the ICT-FaceKit head is not here ({ICT_ARCHIVE} is absent)")
    return folder


@pytest.fixture(scope="session")
def ict_head(ict_folder: Path) -> Head:
    return load_head(ict_folder)
