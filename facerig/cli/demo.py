"""``facerig demo``: the main job on the bundled defaults, end to end."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import trimesh

from facerig.cli.paper import add_output_options, run_compare, write_test_maps
from facerig.review.contactsheet import Card, contact_sheet
from facerig.demo.layout import face_crop
from facerig.io.files import ensure_folder
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import write_normals
from facerig.review.render import render_views
from facerig.rig import Rig, load_rig
from facerig.engine.rigfiles import poses_normals
from facerig.review.shading import diffuse
from facerig.paper.testmaps import make_test_maps
from facerig.rig.weights import (
    WeightTable,
    load_curves,
    plot_weights,
    rig_weights,
    write_weights_csv,
)

__all__ = ["register", "BUNDLED_RIG", "BUNDLED_TAKE", "run_rig_demo", "pose_sheet"]

_FPS = 24.0
_ROOT = Path(__file__).resolve().parents[2]
BUNDLED_RIG = _ROOT / "configs" / "arkit52.yaml"
BUNDLED_TAKE = _ROOT / "configs" / "performances" / "demo.csv"
_HEAD = _ROOT / "maps" / "head.obj"

# The face in a head render framed as render_views frames it.
_HEAD_ROWS = (0.14, 0.74)
_HEAD_COLS = (0.2, 0.8)


def _crop(image: np.ndarray, rows: tuple[float, float], cols: tuple[float, float]) -> np.ndarray:
    height, width = image.shape[:2]
    return image[int(height * rows[0]) : int(height * rows[1]),
                 int(width * cols[0]) : int(width * cols[1])]


def pose_sheet(rig: Rig, poses: dict[str, np.ndarray], *, tile: int = 256) -> np.ndarray:
    """Each pose on the bundled head (pyrender, three-quarter view), with the rig's base
    albedo, beside its face map under a raking light; a rig without an albedo of the
    normal maps' size gets the lit map alone."""
    mesh = trimesh.load(_HEAD, process=False)
    albedo = read_image(rig.base["albedo"].path)[..., :3] if "albedo" in rig.base else None
    cards = []
    for name, normals in poses.items():
        tiles = [diffuse(face_crop(normals))]
        if albedo is not None and albedo.shape[:2] == normals.shape[:2]:
            view = render_views(mesh, albedo, normals=normals, yaws=(20.0,), size=tile * 3)[0]
            tiles.insert(0, _crop(view, _HEAD_ROWS, _HEAD_COLS))
        cards.append(Card(name, tiles))
    return contact_sheet(cards, columns=4, tile=tile)


def run_rig_demo(folder: Path, rig: Rig, table: WeightTable, title: str) -> list[Path]:
    """Write the take's weights (CSV and plot) and every pose's normal map into ``folder``."""
    ensure_folder(folder / "poses")
    written = [write_weights_csv(folder / "weights.csv", table),
               plot_weights(folder / "weights.png", table, title=title)]
    poses = poses_normals(rig, list(rig.poses))
    written += [write_normals(folder / "poses" / f"{name}.png", normals, convention=rig.convention)
                for name, normals in poses.items()]
    sheet = pose_sheet(rig, poses)
    written.append(write_image(folder / "poses.png", sheet, bits=8, colorspace="sRGB"))
    return written


def _demo(args: argparse.Namespace) -> None:
    # read every input before writing anything, so bad input leaves no output behind
    rig = load_rig(args.rig)
    take = Path(args.curves)
    table = rig_weights(rig, load_curves(take, _FPS), _FPS, source=str(take))
    maps = make_test_maps(args.size)
    out = Path(args.output)
    written = write_test_maps(out / "testmaps", maps)
    written += run_compare(out / "compare", maps, args.quiet)
    written += run_rig_demo(out / "rig", rig, table, f"{take.name} through {rig.name}")
    if not args.quiet:
        print("\n".join(str(p) for p in written))


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "demo", help="the main job on bundled defaults",
        description="Write the paper's test maps and the method comparison, then drive the "
                    "bundled rig with the bundled take: weights, their plot, every pose.",
    )
    add_output_options(p, 512)
    p.add_argument("--rig", default=str(BUNDLED_RIG), help="rig to drive (default: %(default)s)")
    p.add_argument("--curves", default=str(BUNDLED_TAKE),
                   help="curves that drive it (default: %(default)s)")
    p.set_defaults(func=_demo)
