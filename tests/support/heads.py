"""Real heads and glTF files beside the repository (test data, never committed): where
they are, and the ICT-FaceKit head unpacked once for a run."""

from __future__ import annotations

import subprocess
from pathlib import Path

from support.paths import ROOT

#: Test data beside the repository; tests that read it skip, saying why, where it is absent.
SHARED = ROOT.parent / "shared"
ICT_ARCHIVE = SHARED / "heads" / "ICT-FaceKit.tar.xz"
FACECAP = SHARED / "real" / "gltf" / "dynamic98__Sound_Substitution_2022__face__models__facecap.glb"
LIVELINK = SHARED / "real" / "livelink"


def unpack_ict(folder: Path) -> Path | None:
    """ICT-FaceKit's ``FaceXModel`` folder unpacked into ``folder``, or None (and why is
    :data:`ICT_ARCHIVE` missing) when the archive is absent."""
    if not ICT_ARCHIVE.is_file():
        return None
    subprocess.run(["tar", "-xJf", str(ICT_ARCHIVE), "-C", str(folder)], check=True,
                   timeout=300)
    return folder / "ICT-FaceKit" / "FaceXModel"
