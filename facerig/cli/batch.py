"""The ``bake`` verb: a performance's frames as map sequences."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from facerig.cli.maps import add_bits_option, add_repair_option
from facerig.curves.timing import parse_fps
from facerig.errors import InputError
from facerig.io.images import DEFAULT_EXR_COMPRESSION
from facerig.rig.schema import MAP_KINDS as CHANNELS

if TYPE_CHECKING:
    from facerig.batch import Chunk

__all__ = ["register"]


def _chunk(args: argparse.Namespace) -> Chunk | None:
    from facerig.batch import Chunk

    if (args.chunk is None) != (args.chunk_index is None):
        raise InputError("--chunk and --chunk-index go together: the chunk's size in frames "
                         "and which chunk (from 0)")
    return None if args.chunk is None else Chunk(args.chunk, args.chunk_index)


def _command(args: argparse.Namespace) -> list[str]:
    """The command as the manifest records it: every option given, in one order."""
    command = ["facerig", "bake", args.rig, args.curves, "-o", args.output]
    for flag in ("frames", "fps", "channels", "bits", "compression", "workers", "dask",
                 "chunk", "chunk_index", "manifest"):
        if getattr(args, flag) is not None:
            command += [f"--{flag.replace('_', '-')}", str(getattr(args, flag))]
    return command + [f"--{flag}" for flag in ("resume", "repair", "mkdir", "quiet")
                      if getattr(args, flag)]


def _bake(args: argparse.Namespace) -> None:
    from facerig.autorig.tension import weigher
    from facerig.batch import bake, parse_channels

    summary = bake(
        args.rig, args.curves, args.output, fps=parse_fps(args.fps), frames=args.frames,
        channels=parse_channels(args.channels), bits=args.bits, compression=args.compression,
        workers=args.workers, dask=args.dask, chunk=_chunk(args), resume=args.resume,
        repair=args.repair, mkdir=args.mkdir, manifest=args.manifest,
        progress=not args.quiet, command=_command(args), weigh=weigher(args.tension),
    )
    if not args.quiet:
        print("\n".join(summary.lines()))


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "bake", help="every frame of a performance as map files, one sequence per channel",
        description="Composite RIG's maps at each frame of CURVES (.anim, Live Link Face "
                    ".csv, keyframes .yaml/.json, glTF) and write one file per frame and "
                    "channel, atomically, with a JSON manifest beside the sequence that lets "
                    "--resume skip the frames already whole.",
    )
    p.add_argument("rig", metavar="RIG")
    p.add_argument("curves", metavar="CURVES")
    p.add_argument("-o", "--output", required=True, metavar="TEMPLATE",
                   help="frame files: one of ####, %%04d, $F4, @@@@ for the frame, {channel} "
                        "for the channel, <UDIM> for the tile of a UDIM rig (e.g. "
                        "out/face_{channel}.####.exr, out/face_{channel}.<UDIM>.####.exr)")
    p.add_argument("--frames", metavar="RANGE",
                   help="frames to bake, e.g. 1001-1240 or 1-100x2 (default: the curves' span)")
    p.add_argument("--fps", default="24", metavar="F",
                   help="frame rate: 24, 23.976, 30, 60, film, ntsc... (default 24)")
    p.add_argument("--channels", default="normal", metavar="C1,C2",
                   help=f"maps to bake, of {', '.join(CHANNELS)} (default normal)")
    add_bits_option(p)
    p.add_argument("--compression", metavar="CODEC",
                   help=f"EXR: none, rle, zips, zip, piz, pxr24, zstd (default "
                        f"{DEFAULT_EXR_COMPRESSION}; lossy dwaa, dwab, b44 for albedo only); "
                        f"TIFF: none, lzw, zip, packbits")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes (default: the cores)")
    p.add_argument("--dask", metavar="local|tcp://HOST:PORT",
                   help="run frames as Dask tasks: on a LocalCluster of --workers processes, "
                        "or on the scheduler at that address")
    p.add_argument("--chunk", type=int, metavar="N", help="bake one chunk of N frames ...")
    p.add_argument("--chunk-index", type=int, metavar="I",
                   help="... the I-th (from 0), as a farm task would")
    p.add_argument("--resume", action="store_true",
                   help="keep frames whose files are whole and whose inputs and weights the "
                        "manifest shows unchanged; bake the rest")
    p.add_argument("--manifest", metavar="FILE.json",
                   help="the manifest (default: beside the sequence, named for it)")
    p.add_argument("--mkdir", action="store_true", help="create missing output folders")
    p.add_argument("--tension", metavar="HEAD",
                   help="weigh each layer that has tension: {gain: G} from HEAD deformed by "
                        "CURVES, as facerig weights --tension does (a rig with weights_from: "
                        "tension does so with its own head)")
    add_repair_option(p)
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")
    p.set_defaults(func=_bake, staged=False)  # frames land as they finish: see batch.bake
