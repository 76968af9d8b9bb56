"""Verbs that reproduce the paper's test: ``testmaps`` and ``compare``."""

from __future__ import annotations

import argparse
from pathlib import Path

from facerig.paper.compare import compare_methods
from facerig.io.files import ensure_folder
from facerig.io.mapfiles import write_normals
from facerig.paper.report import ordered, write_report
from facerig.paper.testmaps import TestMaps, make_test_maps

__all__ = ["register", "add_output_options", "write_test_maps", "run_compare"]

TEST_MAP_FILES = ("base", "cross", "truth", "undesired")


def write_test_maps(folder: Path, maps: TestMaps, ext: str = "png") -> list[Path]:
    """Write the four test maps (16-bit PNG, or half EXR / 16-bit TIFF by ``ext``)."""
    ensure_folder(folder)
    return [write_normals(folder / f"{name}.{ext}", getattr(maps, name))
            for name in TEST_MAP_FILES]


def run_compare(folder: Path, maps: TestMaps, quiet: bool = False) -> list[Path]:
    """Blend the test maps with every method and write the comparison report."""
    results = compare_methods(maps)
    paths = write_report(folder, maps, results)
    if not quiet:
        width = max(len(r.name) for r in results)
        for r in ordered(results):
            print(f"{r.name:<{width}}  cross mean {r.cross.mean:6.2f}°  whole mean {r.whole.mean:6.2f}°")
    return paths


def _testmaps(args: argparse.Namespace) -> None:
    for path in write_test_maps(Path(args.output), make_test_maps(args.size), args.ext):
        if not args.quiet:
            print(path)


def _compare(args: argparse.Namespace) -> None:
    for path in run_compare(Path(args.output), make_test_maps(args.size), args.quiet):
        if not args.quiet:
            print(path)


def add_output_options(p: argparse.ArgumentParser, size: int) -> None:
    """``-o DIR``, ``--size`` and ``--quiet``, shared by the verbs that write test maps."""
    p.add_argument("-o", "--output", required=True, metavar="DIR")
    p.add_argument("--size", type=int, default=size, help=f"map size in texels (default {size})")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("testmaps", help="write the paper's test maps and ground truth")
    add_output_options(p, 512)
    p.add_argument("--ext", choices=("png", "exr", "tif"), default="png",
                   help="file type (16-bit PNG, half EXR, 16-bit TIFF)")
    p.set_defaults(func=_testmaps)

    p = subparsers.add_parser("compare", help="measure every blend method against the truth")
    add_output_options(p, 512)
    p.set_defaults(func=_compare)
