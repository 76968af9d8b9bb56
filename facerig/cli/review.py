"""Verbs that look at results: ``turntable`` and ``review``."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable

from facerig.cli.lists import comma_list

__all__ = ["register"]

_VIEWS = {"wireframe": "wireframe", "normals": "normals"}


def _degrees(text: str) -> float:
    """A finite number of degrees: NaN and infinity would draw blank frames."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of degrees, not {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number of degrees, not {text!r}")
    return value


def _at_least_one(unit: str) -> Callable[[str], int]:
    """An argument type: a whole number of ``unit``s (plural ``unit + "s"``), at least 1."""

    def count(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number of {unit}s, not "
                                             f"{text!r}") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"expected at least 1 {unit}, not {text!r}")
        return value

    return count


def _say(args: argparse.Namespace):
    if args.quiet:
        return None
    return lambda line: print(line, file=sys.stderr, flush=True)


def _head(args: argparse.Namespace):
    from facerig.review.jobs import HeadSpec

    return HeadSpec(args.mesh, args.static, args.face_materials)


def _lighting(args: argparse.Namespace):
    from facerig.review.jobs import Lighting

    return Lighting(args.env, args.env_rotate, args.lights_fixed_to)


def _turntable(args: argparse.Namespace) -> None:
    from facerig.autorig.tension import weigher
    from facerig.curves.timing import parse_fps
    from facerig.review.frames import Shot
    from facerig.review.jobs import run_turntable

    view = next((name for name in _VIEWS if getattr(args, name)), "shaded")
    shot = Shot(size=args.size, frame=args.frame, view=view, turn=args.yaw, swing=args.swing)
    result = run_turntable(
        args.output, head=_head(args), rig=args.rig, curves=args.curves, frames=args.frames,
        maps=args.maps or (), convention=args.convention, count=args.count,
        fps=parse_fps(args.fps), methods=args.compare, split=args.split, shot=shot,
        lighting=_lighting(args), progress=not args.quiet, say=_say(args),
        workers=args.workers, dask=args.dask,
        weigh=weigher(args.mesh, as_the_rig_asks=True))
    if not args.quiet:
        print(f"{result.pattern} ({len(result.frames)} frames)")
        print("\n".join(str(p) for p in (result.mp4, result.gif, result.sheet)))


def _review(args: argparse.Namespace) -> None:
    from facerig.autorig.tension import weigher
    from facerig.curves.timing import parse_fps
    from facerig.review.frames import Shot
    from facerig.review.jobs import run_review

    kwargs = {"methods": args.compare} if args.compare else {}
    review = run_review(
        args.output, rig=args.rig, curves=args.curves, head=_head(args), frames=args.frames,
        count=args.count, bake_frame=args.bake_frame, fps=parse_fps(args.fps),
        shot=Shot(size=args.size, frame=args.frame, swing=args.swing),
        lighting=_lighting(args), progress=not args.quiet, say=_say(args),
        workers=args.workers, dask=args.dask,
        weigh=weigher(args.mesh, as_the_rig_asks=True), **kwargs)
    if not args.quiet:
        print(review.index)


def _light_options(p: argparse.ArgumentParser) -> None:
    """``--env``, ``--env-rotate`` and ``--lights-fixed-to``."""
    light = p.add_argument_group("light")
    light.add_argument("--env", metavar="FILE",
                       help="a lat-long HDR environment (.exr or .hdr, linear) lights the head "
                            "instead of the key/fill/rim rig: +Y up, the map's centre behind "
                            "the camera (lighting the face at yaw 0), its right half on the "
                            "camera's left")
    light.add_argument("--env-rotate", type=_degrees, default=0.0, metavar="DEG",
                       help="turn the environment DEG degrees about +Y, right-handed (90 moves "
                            "the map's centre to the camera's right)")
    light.add_argument("--lights-fixed-to", choices=("camera", "head"), default="camera",
                       help="camera: the head turns under the lights (default); head: the "
                            "lights or environment turn with it")


def _shared(p: argparse.ArgumentParser, count_help: str) -> None:
    p.add_argument("mesh", metavar="HEAD", nargs="?",
                   help="a head: OBJ, glTF/GLB or PLY with UVs, or a folder of OBJ shapes; its "
                        "blendshapes move with the take, and in tension mode its strain weighs "
                        "the layers (default: the rig's head: where it names one, else the "
                        "bundled head)")
    p.add_argument("--static", action="store_true",
                   help="hold the head still: the wrinkles play on the neutral face")
    p.add_argument("--face-materials", type=comma_list, default=[], metavar="M1,M2",
                   help="the materials that wear the rig's maps (default: the one named like "
                        "face, else the first); the rest are drawn plain")
    p.add_argument("--workers", type=_at_least_one("worker"), default=1, metavar="N",
                   help="render frames on N processes, each with its own GL context "
                        "(default 1); the frames are the same bytes")
    p.add_argument("--dask", metavar="local|tcp://HOST:PORT",
                   help="render frames as Dask tasks: on a LocalCluster of --workers "
                        "processes, or on the scheduler at that address")
    p.add_argument("--frames", metavar="RANGE",
                   help="take frames, e.g. 1001-1240 or 1-100x2 (default: the curves' span)")
    p.add_argument("--count", type=_at_least_one("frame"), metavar="N", help=count_help)
    p.add_argument("--fps", default="24", metavar="F", help="frame rate (default 24)")
    p.add_argument("--size", type=int, default=512, metavar="PX",
                   help="render size of each view, square (default 512)")
    p.add_argument("--frame", choices=("face", "head"), default="face",
                   help="framing from the mesh's bounds: the face, close, or the whole head "
                        "(default face)")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "turntable", help="a lit head turning while a performance plays",
        description="Render HEAD turning one revolution under a key/fill/rim light rig (or an "
                    "HDR environment, --env) while RIG, driven by CURVES, plays through the "
                    "engine (or fixed --maps) and the same curves move the head's blendshapes "
                    "(--static holds it still); one GL context per worker. Writes the PNG "
                    "sequence and, beside it, an MP4 (H.264), a GIF and a contact sheet.",
    )
    _shared(p, "turntable frames, spread evenly over the take (default 48, or every frame "
               "of --frames)")
    source = p.add_argument_group("what plays (one of)")
    source.add_argument("--rig", metavar="RIG", help="rig file; with --curves")
    source.add_argument("--curves", metavar="CURVES",
                        help=".anim, Live Link Face .csv, keyframes .yaml/.json, glTF")
    source.add_argument("--maps", nargs="+", metavar="MAP",
                        help="a fixed NORMAL map and optionally its ALBEDO (sRGB)")
    p.add_argument("--convention", choices=("gl", "dx"), default="gl",
                   help="green of the --maps normal map: gl (+Y up) or dx (default gl)")
    p.add_argument("-o", "--output", required=True, metavar="TEMPLATE",
                   help="PNG sequence, e.g. out/turntable.####.png (####, %%04d, $F4, @@@@)")
    p.add_argument("--yaw", type=_degrees, default=360.0, metavar="DEG",
                   help="degrees turned over the sequence (default 360; 0 holds still)")
    p.add_argument("--swing", type=_degrees, metavar="DEG",
                   help="instead of turning, sway DEG degrees to each side and back, the face "
                        "always in view")
    p.add_argument("--compare", type=comma_list, default=[], metavar="M1,M2",
                   help="the same frames through several blend methods, side by side")
    p.add_argument("--split", action="store_true", help="neutral beside the expression")
    _light_options(p)
    views = p.add_mutually_exclusive_group()
    views.add_argument("--wireframe", action="store_true", help="edges over the lit surface")
    views.add_argument("--normals", action="store_true", help="the normal map as colour")
    p.set_defaults(func=_turntable)

    p = subparsers.add_parser(
        "review", help="the review page of a take: index.html and its pictures",
        description="Write FOLDER/index.html: the take's weight plot, a turntable (MP4, GIF "
                    "fallback), its contact sheet, the blend methods side by side and the "
                    "baked maps at one frame, and a table of the run. One folder, relative "
                    "links: it opens from file://.",
    )
    _shared(p, "turntable frames, spread over the take (default 48)")
    p.add_argument("--rig", required=True, metavar="RIG")
    p.add_argument("--curves", required=True, metavar="CURVES")
    p.add_argument("-o", "--output", default="out/review", metavar="FOLDER",
                   help="the page's folder (default out/review)")
    p.add_argument("--compare", type=comma_list, default=[], metavar="M1,M2",
                   help="methods in the comparison strip (default compound,average,udn,whiteout)")
    p.add_argument("--swing", type=_degrees, metavar="DEG",
                   help="sway the head DEG degrees to each side instead of turning it")
    p.add_argument("--bake-frame", type=int, metavar="F",
                   help="the frame whose maps and method strip are shown (default: where the "
                        "weights peak)")
    _light_options(p)
    p.set_defaults(func=_review, count=48)
