"""Where the files that ship with facerig are: the demo rig, take and head, which the demo,
the turntable and the tests use when no other is given. The head comes twice: as an OBJ
(the still mesh) and as a GLB that also holds its ARKit blendshapes as named morph
targets."""

from __future__ import annotations

from pathlib import Path

__all__ = ["ROOT", "BUNDLED_RIG", "BUNDLED_TAKE", "BUNDLED_HEAD", "BUNDLED_HEAD_SHAPES"]

ROOT = Path(__file__).resolve().parents[2]
BUNDLED_RIG = ROOT / "configs" / "arkit52.yaml"
BUNDLED_TAKE = ROOT / "configs" / "performances" / "demo.csv"
BUNDLED_HEAD = ROOT / "maps" / "head.obj"
BUNDLED_HEAD_SHAPES = ROOT / "maps" / "head.glb"
