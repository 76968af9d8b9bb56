"""``facerig demo``: the main job on the bundled defaults, end to end."""

from __future__ import annotations

import argparse
from pathlib import Path

from facerig.cli.paper import add_output_options
from facerig.io.bundled import BUNDLED_RIG, BUNDLED_TAKE

__all__ = ["register"]


def _demo(args: argparse.Namespace) -> None:
    from facerig.demo.job import run_demo
    from facerig.paper.report import summary

    written, results = run_demo(Path(args.output), size=args.size, rig_path=Path(args.rig),
                                take_path=Path(args.curves))
    if not args.quiet:
        print(summary(results))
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
