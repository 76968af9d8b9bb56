"""The picture of a rig fitted to a head with no wrinkle maps: the ICT-FaceKit head (its
``FaceXModel`` folder) rigged by ``facerig autorig`` with fold maps synthesised from its
strain, posed neutral, brows raised, brows down, smiling and squinting, each frame
captioned with the layers it turns on.

    .venv/bin/python tools/make_autorig_figure.py --ict FaceXModel [--rig DIR]
        [-o docs/images/autorig_ict.png]

``--rig`` keeps the fitted rig in DIR (default: a temporary folder).
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

from facerig.cli import main as facerig

ROOT = Path(__file__).resolve().parent.parent
#: The poses, one frame each, as ARKit inputs (the ICT head's halves take the one input).
POSES = ({}, {"browInnerUp": 1, "browOuterUpLeft": 1, "browOuterUpRight": 1},
         {"browDownLeft": 1, "browDownRight": 1}, {"mouthSmileLeft": 1, "mouthSmileRight": 1},
         {"cheekSquintLeft": 1, "cheekSquintRight": 1, "eyeSquintLeft": 1, "eyeSquintRight": 1})


def keyframes() -> str:
    """The poses as a keyframes file, one frame each from frame 0."""
    lines = ["fps: 24", "tangent: linear", "channels:"]
    for name in sorted({name for pose in POSES for name in pose}):
        lines += [f"  {name}:", "    keys:"]
        lines += [f"      - {{frame: {frame}, value: {pose.get(name, 0)}}}"
                  for frame, pose in enumerate(POSES)]
    return "\n".join(lines) + "\n"


def make(ict: Path, folder: Path, output: Path, size: int) -> None:
    rig = folder / "ict.yaml"
    take = folder / "poses.yaml"
    take.write_text(keyframes())
    (folder / "frames").mkdir(exist_ok=True)
    for argv in (["autorig", ict, "-o", rig, "--quiet"],
                 ["turntable", ict, "--rig", rig, "--curves", take, "--frames",
                  f"0-{len(POSES) - 1}", "--yaw", "0", "--size", size, "--quiet",
                  "-o", folder / "frames" / "pose.####.png"]):
        if facerig([str(a) for a in argv]) != 0:
            raise SystemExit(f"facerig {argv[0]} failed")
    output.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(folder / "frames" / "pose.sheet.png", output)
    print(output)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ict", type=Path, required=True)
    parser.add_argument("--rig", type=Path)
    parser.add_argument("--size", type=int, default=384)
    parser.add_argument("-o", "--output", type=Path,
                        default=ROOT / "docs" / "images" / "autorig_ict.png")
    args = parser.parse_args()
    if args.rig:
        args.rig.mkdir(parents=True, exist_ok=True)
        make(args.ict, args.rig, args.output, args.size)
    else:
        with tempfile.TemporaryDirectory() as folder:
            make(args.ict, Path(folder), args.output, args.size)


if __name__ == "__main__":
    main()
