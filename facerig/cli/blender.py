"""The ``blender`` verb: a rig as a live Blender material driven by shape keys."""

from __future__ import annotations

import argparse
import sys

from facerig.cli.rig import CurveOptions, add_curve_options

__all__ = ["register"]


def _blender(args: argparse.Namespace) -> None:
    from facerig.blender import plan_blender, write_blender
    from facerig.rig.parse import load_rig

    options = CurveOptions.of(args)
    rig = load_rig(args.rig)
    take = None if args.take is None else options.read(
        args.take, report=lambda line: print(line, file=sys.stderr, flush=True))
    export = plan_blender(rig, head=args.head, take=take, source=str(args.take),
                          fps=options.fps)
    written = write_blender(export, args.output, blend=args.blend, blender=args.blender,
                            mkdir=args.mkdir)
    print(f"{args.rig}: rig {rig.name} ({rig.method}), {len(rig.layers)} layers, "
          f"{len(export.payload['drivers'])} drivers; {len(written)} file(s) in {args.output}")
    print(f"  open Blender and run {export.script_name} (Text Editor, Run Script), or: "
          f"blender --python {args.output}/{export.script_name}")
    for method, reason in export.payload["inexpressible"].items():
        print(f"  blend method {method} has no node graph: {reason}")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "blender", help="the rig as a Blender material whose wrinkles follow shape keys",
        description="Write RIG's maps and masks and a self-contained Blender script to DIR. "
                    "Run inside Blender, the script builds a node group compositing the "
                    "layers as the engine does, a material using it, and a driver per layer "
                    "weight reading the mesh's shape keys; with --head it imports the head "
                    "(glTF, morph targets as shape keys), with --take it keys the take on "
                    "them at --fps, and --blend runs it in Blender to write DIR/<rig>.blend.",
    )
    p.add_argument("rig", metavar="RIG")
    p.add_argument("-o", "--output", required=True, metavar="DIR")
    p.add_argument("--head", metavar="HEAD.glb", help="a glTF head whose morph targets "
                                                      "are the rig's inputs (maps/head.glb)")
    p.add_argument("--take", metavar="CURVES", help="a performance (.csv take, .anim, "
                                                    "keyframes, glTF) keyed on the shape keys")
    add_curve_options(p)
    p.add_argument("--blend", action="store_true", help="also write DIR/<rig>.blend")
    p.add_argument("--blender", metavar="PATH",
                   help="Blender, or a Python with bpy, for --blend (default: "
                        "$FACERIG_BLENDER, else blender on the PATH, else the .venv-blender "
                        "that ./run.sh setup-blender makes)")
    p.add_argument("--mkdir", action="store_true", help="make DIR if it does not exist")
    p.set_defaults(func=_blender)
