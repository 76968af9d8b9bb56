"""``facerig demo``: the main job on the bundled defaults, end to end."""

from __future__ import annotations

import argparse
from pathlib import Path

from facerig.io.bundled import BUNDLED_RIG, BUNDLED_TAKE

__all__ = ["register"]


def _demo(args: argparse.Namespace) -> None:
    import dataclasses
    import time

    from facerig.demo.job import QUICK, DemoSettings, listing, run_demo
    from facerig.paper.report import summary

    settings = QUICK if args.quick else DemoSettings()
    if args.size is not None:
        settings = dataclasses.replace(settings, paper_size=args.size)
    if args.static:
        settings = dataclasses.replace(settings, static=True)
    start = time.perf_counter()
    run = run_demo(Path(args.output), settings=settings, rig_path=Path(args.rig),
                   take_path=Path(args.curves), progress=None if args.quiet else print)
    if not args.quiet:
        print(summary(run.results))
        print(f"open {run.review.index} to review the take "
              f"({time.perf_counter() - start:.0f} s; every file lands when the demo ends)")
        print(f"{len(run.written)} files in {args.output}:")
        print("\n".join(f"  {line}" for line in listing(args.output, run.written,
                                                        first=run.review.index)))


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "demo", help="the main job on bundled defaults",
        description="Write the paper's test maps and the method comparison, then drive the "
                    "bundled rig with the bundled take: weights, their plot, every pose, a "
                    "baked sequence, a turntable and the review page.",
    )
    p.add_argument("-o", "--output", required=True, metavar="DIR")
    p.add_argument("--size", type=int, help="the paper's test map size (default 512; 64 quick)")
    p.add_argument("--quick", action="store_true",
                   help="small and few: 4 turntable frames at 128², 2 baked frames")
    p.add_argument("--static", action="store_true",
                   help="hold the head still in the review: the wrinkles play on the neutral "
                        "face")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.add_argument("--rig", default=str(BUNDLED_RIG), help="rig to drive (default: %(default)s)")
    p.add_argument("--curves", default=str(BUNDLED_TAKE),
                   help="curves that drive it (default: %(default)s)")
    p.set_defaults(func=_demo)
