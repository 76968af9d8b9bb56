"""Verbs on heads: ``deform``."""

from __future__ import annotations

import argparse
import sys

from facerig.cli.rig import CurveOptions, add_curve_options
from facerig.curves.timing import parse_frame_range

__all__ = ["register"]


def _deform(args: argparse.Namespace) -> None:
    from facerig.heads import load_head
    from facerig.heads.frames import shape_weights
    from facerig.heads.sequence import check_deformable, check_sequence, write_sequence
    from facerig.io.sequences import parse_sequence
    from facerig.rig import load_rig
    from facerig.rig.weights import curve_frames

    def say(line: str) -> None:
        if not args.quiet:
            print(line, file=sys.stderr, flush=True)

    sequence = parse_sequence(args.output)
    check_sequence(sequence, mkdir=args.mkdir)
    options = CurveOptions.of(args)
    frames = None if args.frames is None else parse_frame_range(args.frames)
    head = load_head(args.head, neutral=args.neutral, report=say)
    check_deformable(head)
    rig = None if args.rig is None else load_rig(args.rig)
    curves = options.read(args.curves, report=say)
    if frames is None:
        frames = curve_frames(curves, options.fps, source=str(args.curves))
    table = shape_weights(head.shapes.names, curves, options.fps, frames, rig=rig,
                          source=str(args.curves))
    for line in table.match.notes(str(args.head)):
        say(line)
    write_sequence(head, table, sequence, progress=not args.quiet)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "deform", help="a head's blendshapes driven by curves, one mesh file a frame",
        description="Deform HEAD (a folder of OBJ files: a neutral and one per shape; or a "
                    "glTF/GLB with morph targets) by CURVES (.anim, Live Link Face .csv, "
                    "keyframes, glTF) and write each frame's mesh (OBJ, PLY or GLB), UVs and "
                    "materials kept. Shapes take the input of their name in any spelling "
                    "(eyeBlink_L is eyeBlinkLeft); a rig's shapes section overrides that.",
    )
    p.add_argument("head", metavar="HEAD")
    p.add_argument("curves", metavar="CURVES")
    p.add_argument("-o", "--output", required=True, metavar="head.####.obj",
                   help="frame template: #### (or %%04d, $F4) is the frame number; .obj, "
                        ".ply or .glb")
    p.add_argument("--frames", metavar="RANGE",
                   help="frames to write, e.g. 1001-1240 or 1-100x2 (default: the curves' span)")
    p.add_argument("--rig", metavar="RIG", help="a rig whose shapes section drives some shapes")
    p.add_argument("--neutral", metavar="NAME",
                   help="the neutral's file in a folder head (default generic_neutral_mesh.obj "
                        "or neutral.obj)")
    add_curve_options(p)
    p.add_argument("--mkdir", action="store_true", help="create a missing output folder")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(func=_deform)
