"""Heads for tests: a small OBJ head and its shapes written as text, and the real heads
and glTF files beside the repository (test data, never committed): where they are, and
the ICT-FaceKit head unpacked once for a run."""

from __future__ import annotations

import subprocess
from pathlib import Path

from support.paths import ROOT

#: Test data beside the repository; tests that read it skip, saying why, where it is absent.
SHARED = ROOT.parent / "shared"
ICT_ARCHIVE = SHARED / "heads" / "ICT-FaceKit.tar.xz"
FACECAP = SHARED / "real" / "gltf" / "dynamic98__Sound_Substitution_2022__face__models__facecap.glb"
LIVELINK = SHARED / "real" / "livelink"
MORPH_STRESS = (SHARED / "real" / "gltf" / "assimp__assimp__test__models__glTF2__MorphStressTest"
                / "MorphStressTest.gltf")


def unpack_ict(folder: Path) -> Path | None:
    """ICT-FaceKit's ``FaceXModel`` folder unpacked into ``folder``, or None (and why is
    :data:`ICT_ARCHIVE` missing) when the archive is absent."""
    if not ICT_ARCHIVE.is_file():
        return None
    subprocess.run(["tar", "-xJf", str(ICT_ARCHIVE), "-C", str(folder)], check=True,
                   timeout=300)
    return folder / "ICT-FaceKit" / "FaceXModel"


# A quad and a pentagon sharing an edge, in two materials; vertex 2 sits on a UV seam
# (two vt), so it is two render vertices.
NEUTRAL = """\
# a neutral
mtllib m.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
v 2 1 0
v 1.5 1.5 0
vt 0 0
vt 0.5 0
vt 0.5 1
vt 0 1
vt 1 0
vt 1 1
vt 0.75 1
vt 0.6 1
usemtl skin
f 1/1 2/2 3/3 4/4
usemtl lips
f 2/2 5/5 6/6 7/7 3/8
"""


def shape_text(moves: dict[int, tuple[float, float, float]], text: str = NEUTRAL) -> str:
    lines, vertex = [], 0
    for line in text.splitlines():
        if line.startswith("v "):
            if vertex in moves:
                line = "v " + " ".join(f"{c:g}" for c in moves[vertex])
            vertex += 1
        lines.append(line)
    return "\n".join(lines) + "\n"


def folder_of(tmp_path: Path, files: dict[str, str]) -> Path:
    folder = tmp_path / "head"
    folder.mkdir()
    for name, text in files.items():
        (folder / name).write_text(text)
    return folder
