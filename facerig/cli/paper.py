"""Verbs that reproduce the paper's test: ``testmaps`` and ``compare``."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register", "add_output_options"]


def _testmaps(args: argparse.Namespace) -> None:
    from facerig.paper.run import write_test_maps
    from facerig.paper.testmaps import make_test_maps

    for path in write_test_maps(Path(args.output), make_test_maps(args.size), args.ext):
        if not args.quiet:
            print(path)


def _compare(args: argparse.Namespace) -> None:
    from facerig.paper.report import summary
    from facerig.paper.run import run_compare
    from facerig.paper.testmaps import make_test_maps

    paths, results = run_compare(Path(args.output), make_test_maps(args.size))
    if not args.quiet:
        print(summary(results))
        print("\n".join(str(p) for p in paths))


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
