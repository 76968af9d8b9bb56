"""The demo job: the paper's test and the bundled rig driven by the bundled take, end to end."""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.io.bundled import BUNDLED_HEAD, BUNDLED_RIG, BUNDLED_TAKE
from facerig.demo.layout import face_crop
from facerig.engine.rigfiles import poses_normals
from facerig.io.files import ensure_folder, unstaged
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import write_normals
from facerig.io.sequences import parse_sequence
from facerig.paper.run import run_compare, write_test_maps
from facerig.paper.testmaps import make_test_maps
from facerig.review.contactsheet import Card, contact_sheet
from facerig.review.mapviews import diffuse
from facerig.rig import Rig, load_rig
from facerig.review.plots import plot_weights
from facerig.rig.tables import write_weights_csv
from facerig.rig.weights import WeightTable, load_curves, rig_weights

__all__ = ["DEMO_FPS", "DemoSettings", "QUICK", "DemoRun", "pose_sheet", "run_rig_demo",
           "run_demo", "listing"]

DEMO_FPS = 24.0

# A numbered file of a sequence: ``face_normal.0096.exr``, ``turntable_0001.png``.
_NUMBERED = re.compile(r"(?P<stem>.*[._])(?P<number>\d+)(?P<suffix>\.[^.]+)")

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
    import trimesh

    from facerig.review.stills import render_views

    mesh = trimesh.load(BUNDLED_HEAD, process=False)
    albedo = read_image(rig.base["albedo"].path)[..., :3] if "albedo" in rig.base else None
    cards = []
    for name, normals in poses.items():
        tiles = [diffuse(face_crop(normals))]
        if albedo is not None and albedo.shape[:2] == normals.shape[:2]:
            view = render_views(mesh, albedo, normals=normals, yaws=(20.0,), size=tile * 3)[0]
            tiles.insert(0, _crop(view, _HEAD_ROWS, _HEAD_COLS))
        cards.append(Card(name, tiles))
    return contact_sheet(cards, columns=4, tile=tile)


def run_rig_demo(folder: Path, rig: Rig, table: WeightTable, title: str, *,
                 tile: int = 256) -> list[Path]:
    """Write the take's weights (CSV and plot) and every pose's normal map into ``folder``."""
    ensure_folder(folder / "poses")
    written = [write_weights_csv(folder / "weights.csv", table),
               plot_weights(folder / "weights.png", table, title=title)]
    poses = poses_normals(rig, list(rig.poses))
    written += [write_normals(folder / "poses" / f"{name}.png", normals, convention=rig.convention)
                for name, normals in poses.items()]
    sheet = pose_sheet(rig, poses, tile=tile)
    written.append(write_image(folder / "poses.png", sheet, bits=8, colorspace="sRGB"))
    return written


@dataclass(frozen=True)
class DemoSettings:
    """How big the demo's outputs are: the full run, or ``QUICK`` for tests and a first look."""

    paper_size: int = 512
    bake_frames: str = "96-119"  # one second of the take, as the film pipeline bakes it
    review_frames: int = 48
    review_size: int = 512
    pose_tile: int = 256
    static: bool = False  # the head holds still in the review (the wrinkles play alone)


QUICK = DemoSettings(paper_size=64, bake_frames="100-101", review_frames=4, review_size=128,
                     pose_tile=96)


@dataclass(frozen=True)
class DemoRun:
    """What the demo wrote, with the figures it prints."""

    written: list[Path]
    results: list
    bake: object
    review: object


def run_demo(out: Path, *, settings: DemoSettings = DemoSettings(),
             rig_path: Path = BUNDLED_RIG, take_path: Path = BUNDLED_TAKE,
             progress: Callable[[str], None] | None = None) -> DemoRun:
    """The whole toolkit on the bundled face: the paper's test and comparison, the take
    through the rig (weights, plot, every pose), a baked sequence (normal and albedo EXR),
    and the review page with its turntable. Every input is read before anything is written."""
    from facerig.batch import bake
    from facerig.review.frames import Shot, Take
    from facerig.review.jobs import HeadSpec
    from facerig.review.page import write_review

    say = progress or (lambda text: None)
    rig = load_rig(rig_path)
    take = Path(take_path)
    curves = load_curves(take, DEMO_FPS)
    table = rig_weights(rig, curves, DEMO_FPS, source=str(take))
    say(f"paper: test maps and the comparison at {settings.paper_size}²")
    maps = make_test_maps(settings.paper_size)
    written = write_test_maps(out / "testmaps", maps)
    paths, results = run_compare(out / "compare", maps)
    written += paths
    say(f"rig: {take.name} through {rig.name}: weights, plot, {len(rig.poses)} poses")
    written += run_rig_demo(out / "rig", rig, table, f"{take.name} through {rig.name}",
                            tile=settings.pose_tile)
    say(f"bake: frames {settings.bake_frames}, normal and albedo")
    template = parse_sequence(out / "bake" / "face_{channel}.####.exr")
    with unstaged():  # a bake lands frame by frame, as `facerig bake` does
        baked = bake(rig_path, take, template.template, fps=DEMO_FPS,
                     frames=settings.bake_frames, channels=("normal", "albedo"), mkdir=True,
                     workers=1, progress=False, command=["facerig", "demo", "-o", str(out)])
    written += [template.path(frame, channel) for channel in baked.channels
                for frame in baked.frames] + [baked.manifest]
    say(f"review: a {settings.review_frames}-frame turntable at {settings.review_size}² "
        f"and the page")
    performance = Take.from_rig(rig, table, take.name, DEMO_FPS, curves)
    review = write_review(out / "review", performance,
                          mesh=HeadSpec(static=settings.static).motion(performance, say),
                          shot=Shot(size=settings.review_size, swing=35.0),
                          count=settings.review_frames)
    written += list(review.files)
    return DemoRun(written, results, baked, review)



def _span(numbers: list[int], padding: int) -> str:
    """``0096-0119``, or ``0001-0009x2`` for a constant step; the ends alone otherwise."""
    first, last = (f"{n:0{padding}d}" for n in (numbers[0], numbers[-1]))
    steps = {b - a for a, b in zip(numbers, numbers[1:])}
    return f"{first}-{last}" + (f"x{steps.pop()}" if len(steps) == 1 and 1 not in steps else "")


def listing(root: str | os.PathLike, paths: Sequence[str | os.PathLike], *,
            first: str | os.PathLike | None = None) -> list[str]:
    """``paths`` relative to ``root``, one line each, ``first`` at the top; the numbered files
    of a sequence (one folder, stem, padding and suffix) as one line where the first of them
    stood: ``bake/face_normal.0096-0119.exr  24 files``."""
    ordered = sorted(paths, key=lambda p: first is None or Path(p) != Path(first))
    groups: dict[tuple, list[int]] = {}
    for path in ordered:
        name = os.path.relpath(path, root)
        match = _NUMBERED.fullmatch(os.path.basename(name))
        key: tuple = (name,)
        if match:
            key = (os.path.dirname(name), match["stem"], len(match["number"]), match["suffix"])
        groups.setdefault(key, []).append(int(match["number"]) if match else 0)
    lines = []
    for key, numbers in groups.items():
        if len(key) == 1 or len(numbers) == 1:
            lines.append(key[0] if len(key) == 1 else os.path.join(
                key[0], f"{key[1]}{numbers[0]:0{key[2]}d}{key[3]}"))
            continue
        folder, stem, padding, suffix = key
        lines.append(f"{os.path.join(folder, stem + _span(sorted(numbers), padding) + suffix)}  "
                     f"{len(numbers)} files")
    return lines
