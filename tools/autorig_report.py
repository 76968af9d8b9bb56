"""The rig fitted to the bundled head from its own shapes, held to the hand-written
configs/arkit52.yaml: per hand layer, the fitted layer whose mask overlaps it most and the
overlap (intersection over union of the masks cut at half their maximum, and soft IoU,
sum(min) / sum(max)); then each bundled pose's weights, hand and fitted, layer by matched
layer, and the largest difference. Prints Markdown tables.

    .venv/bin/python tools/autorig_report.py [--keep DIR]

The rig is fitted with the bundled wrinkle maps (maps/layers/*_normal.png) to choose among;
``--keep`` leaves it in DIR (default: a temporary folder).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from facerig.autorig.build import autorig
from facerig.autorig.compare import match_layers, pose_weights
from facerig.rig import load_rig

ROOT = Path(__file__).resolve().parent.parent


def report(folder: Path) -> str:
    """The fitted rig written in ``folder``, and its tables."""
    maps = sorted((ROOT / "maps" / "layers").glob("*_normal.png"))
    rig_path = folder / "autorig.yaml"
    autorig(ROOT / "maps" / "head.glb", rig_path, wrinkles=maps)
    fitted, hand = load_rig(rig_path), load_rig(ROOT / "configs" / "arkit52.yaml")
    matches = match_layers(fitted, hand)
    lines = ["| hand layer | fitted layer | IoU (cut at 0.5) | soft IoU |", "|---|---|---|---|"]
    lines += [f"| `{m.hand}` | `{m.fitted}` | {m.iou:.2f} | {m.soft_iou:.2f} |"
              for m in matches]
    lines += ["", "| pose | " + " | ".join(f"`{m.hand}`" for m in matches) + " | largest |",
              "|---|" + "---|" * (len(matches) + 1)]
    for pose, rows in pose_weights(fitted, hand, matches).items():
        cells = [f"{a:.2f} / {b:.2f}" for _, a, b in rows]
        largest = max(abs(a - b) for _, a, b in rows)
        lines.append(f"| {pose} | " + " | ".join(cells) + f" | {largest:.2f} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", type=Path)
    args = parser.parse_args()
    if args.keep:
        args.keep.mkdir(parents=True, exist_ok=True)
        print(report(args.keep))
    else:
        with tempfile.TemporaryDirectory() as folder:
            print(report(Path(folder)))


if __name__ == "__main__":
    main()
