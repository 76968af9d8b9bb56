"""Verbs on heads: ``deform``, ``strain``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from facerig.cli.lists import comma_list
from facerig.cli.rig import CurveOptions, add_curve_options
from facerig.curves.timing import parse_frame_range
from facerig.heads.strainmaps import PNG_SCALE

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


def _strain(args: argparse.Namespace) -> None:
    from facerig.heads import load_head
    from facerig.heads.sequence import check_deformable
    from facerig.heads.strainmaps import HeadStrainMaps, write_strain_maps
    from facerig.review.strainsheet import write_strain_sheet

    def say(line: str) -> None:
        if not args.quiet or line.startswith("warning:"):
            print(line, file=sys.stderr, flush=True)

    head = load_head(args.head, neutral=args.neutral, report=say)
    check_deformable(head)
    maps = HeadStrainMaps(head, args.size, args.tile, materials=args.material, pad=args.pad)
    written = write_strain_maps(maps, args.output, fmt=args.format, shapes=args.shapes,
                                side=args.sheet_tile, report=say)
    sheet = write_strain_sheet(args.output / f"compression_sheet.{args.tile}.png", maps,
                               written, tile=args.sheet_tile)
    files = [*written.files, sheet]
    if not args.quiet:
        print(f"{len(written.thumbnails)} shapes, {maps.raster.coverage.mean():.1%} of tile {args.tile} "
              f"covered by {', '.join(maps.materials)}: {len(files)} files in {args.output}")


def _add_neutral_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--neutral", metavar="NAME",
                   help="the neutral's file in a folder head (default generic_neutral_mesh.obj "
                        "or neutral.obj)")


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
    _add_neutral_option(p)
    add_curve_options(p)
    p.add_argument("--mkdir", action="store_true", help="create a missing output folder")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(func=_deform)

    p = subparsers.add_parser(
        "strain", help="each blendshape's compression, stretch and fold direction as UV maps",
        description="Measure how each of HEAD's blendshapes compresses and stretches the skin "
                    "(the principal stretches of the surface deformation, per triangle) and "
                    "draw it into the head's UV space: per shape NAME_compression, "
                    "NAME_stretch and NAME_direction maps of one UDIM tile, strain.TILE.json "
                    "(the scale and what each shape holds) and compression_sheet.TILE.png. "
                    "See docs/strain.md.",
    )
    p.add_argument("head", metavar="HEAD", help="a folder of OBJ files or a glTF/GLB file")
    p.add_argument("-o", "--output", required=True, type=Path, metavar="DIR")
    p.add_argument("--size", type=int, default=1024, help="map size in texels (default 1024)")
    p.add_argument("--format", choices=("png", "exr"), default="png",
                   help=f"16-bit PNG (log strain / {PNG_SCALE:g}) or float EXR (default png)")
    p.add_argument("--shapes", type=comma_list, action="extend", metavar="N1,N2",
                   help="only these shapes (repeatable)")
    p.add_argument("--tile", type=int, default=1001, help="the UDIM tile to draw (default 1001)")
    p.add_argument("--material", action="append", metavar="NAME",
                   help="draw this material's triangles (repeatable; default: the one that "
                        "covers most of the tile and those beside it, not over it)")
    p.add_argument("--pad", type=float, default=4,
                   help="seam padding in texels around each UV island (default 4)")
    _add_neutral_option(p)
    p.add_argument("--sheet-tile", type=int, default=128, metavar="N",
                   help="contact sheet card size in pixels (default 128)")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors and warnings")
    p.set_defaults(func=_strain)
