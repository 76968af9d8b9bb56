"""Verbs on rigs: ``validate``, ``weights`` and ``pose``."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from facerig.cli.maps import add_bits_option, add_repair_option
from facerig.curves.curve import Curve
from facerig.curves.readers.livelink import GAP_RULES
from facerig.curves.timing import parse_fps, parse_frame_range
from facerig.errors import InputError
from facerig.io.sequences import is_sequence
from facerig.rig import Rig, load_rig

__all__ = ["register", "add_curve_options", "CurveOptions"]


def add_curve_options(p: argparse.ArgumentParser) -> None:
    """The options every verb that reads a curve file takes: its rate and how it is read."""
    p.add_argument("--fps", default="24", metavar="F",
                   help="frame rate of the frames, and of curve files in frames that state "
                        "none: 24, 23.976, 30, 60, film, ntsc... (default 24)")
    p.add_argument("--take-fps", metavar="F",
                   help="a Live Link Face take's timecode rate, e.g. 59.94 (default: found "
                        "from its timecode, 60 or 30, 59.94 or 29.97 for drop-frame ';')")
    p.add_argument("--gaps", choices=GAP_RULES,
                   help="how curves cross a take's tracking dropouts: hold the last values "
                        "until tracking returns (default) or linear between the samples")
    p.add_argument("--animation", metavar="NAME|INDEX",
                   help="the glTF animation to read, by name or index (default: the first)")


@dataclass(frozen=True)
class CurveOptions:
    """What :func:`add_curve_options` asked for, checked when the verb starts (before its
    other inputs are read), applied when the curves are read."""

    fps: float
    take_fps: float | None
    gaps: str | None
    animation: str | None

    @classmethod
    def of(cls, args: argparse.Namespace) -> CurveOptions:
        fps = parse_fps(args.fps)
        take_fps = None if args.take_fps is None else parse_fps(args.take_fps)
        return cls(fps, take_fps, args.gaps, args.animation)

    def read(self, path: str, report: Callable[[str], None]) -> dict[str, Curve]:
        """The curves of ``path``; what the reader found or assumed goes to ``report``."""
        from facerig.rig.weights import load_curves

        return load_curves(path, self.fps, take_fps=self.take_fps, gaps=self.gaps,
                           animation=self.animation, report=report)


def _names(items: list[str] | tuple[str, ...] | dict) -> str:
    items = list(items)
    return f"({len(items)}) {', '.join(items) or '-'}"


def _validate(args: argparse.Namespace) -> None:
    from facerig.engine.rigfiles import validate_rig

    rig = validate_rig(args.rig)
    print(f"{args.rig}: OK")
    print(f"  name {rig.name}, method {rig.method}, convention {rig.convention}")
    print(f"  inputs {_names(rig.inputs)}")
    print(f"  drivers {_names(rig.drivers)}")
    print(f"  layers, coarse to fine {_names([layer.name for layer in rig.layers])}")
    print(f"  poses {_names(rig.poses)}")
    if rig.tiles:
        print(f"  UDIM tiles {_names([str(tile) for tile in rig.tiles])}")
        for layer in rig.layers:
            tiles = layer.maps["normal"].tiles
            if tiles and tiles != rig.tiles:
                print(f"    layer {layer.name} only in {', '.join(map(str, tiles))}")
    size = "each tile's base normal map's size" if rig.tiles else "the base normal map's size"
    print(f"  files ({len(rig.files)}) all present, readable and {size}")
    if rig.head is not None or rig.tension_layers:
        _validate_tension(rig)


def _validate_tension(rig: Rig) -> None:
    """The rig's head read, and each tension layer's mask measured on it."""
    from facerig.autorig.tension import TensionPlan, read_rig_head

    tension = [layer.name for layer in rig.tension_layers]
    print(f"  weights from {rig.weights_from}; layers with tension {_names(tension)}")
    if rig.head is None:
        return
    head = read_rig_head(rig)
    print(f"  head {rig.head.path}: {len(head.positions):,} vertices, {len(head.faces):,} "
          f"triangles, {len(head.shapes)} shapes")
    if tension:
        plan = TensionPlan.of_rig(rig, head)
        print(f"    tension measured on {len(plan.triangles):,} triangles that shapes move "
              f"under the masks")


def _weights(args: argparse.Namespace) -> None:
    from facerig.review.plots import check_plot_path, plot_weights
    from facerig.rig.tables import write_weights_csv
    from facerig.rig.weights import rig_weights

    options = CurveOptions.of(args)
    frames = None if args.frames is None else parse_frame_range(args.frames)
    if args.plot:
        check_plot_path(args.plot)
    rig = load_rig(args.rig)
    tension = args.tension is not None or rig.weights_from == "tension"
    if is_sequence(args.curves):
        if not tension:
            raise InputError(f"{args.curves}: a mesh sequence is weighed only in tension mode "
                             f"(--tension HEAD, or a rig with weights_from: tension)")
        from facerig.autorig.tension import mesh_sequence_table, rig_head

        table = mesh_sequence_table(rig, rig_head(rig, args.tension), args.curves,
                                    options.fps, frames=frames, report=print)
        if args.plot:
            plot_weights(args.plot, table, title=f"{Path(args.curves).name} through {rig.name}")
        write_weights_csv(args.output, table)
        return
    if tension:
        from facerig.autorig.tension import TensionPlan, rig_head, tension_table

        head = rig_head(rig, args.tension)
        plan = TensionPlan.of_rig(rig, head)  # the masks read and checked before the curves
    curves = options.read(args.curves, report=print)  # what was found, assumed
    if tension:
        table = tension_table(rig, head, curves, options.fps, frames=frames,
                              source=str(args.curves), plan=plan)
        print(f"tension: {len(plan.names)} layers weighed from {head.source}'s strain")
    else:
        table = rig_weights(rig, curves, options.fps, frames=frames, source=str(args.curves))
    if args.plot:
        plot_weights(args.plot, table, title=f"{Path(args.curves).name} through {rig.name}")
    write_weights_csv(args.output, table)


def _pose(args: argparse.Namespace) -> None:
    from facerig.engine.rigfiles import pose_tiles
    from facerig.io.images import resolve_bits
    from facerig.io.mapfiles import write_normals
    from facerig.io.sequences import UDIM, check_tile_output, fill_tile

    resolve_bits(args.output, args.bits)  # refuse an impossible depth before reading anything
    rig = load_rig(args.rig)
    check_tile_output("-o", args.output, rig.tiles, rig.path, f"joy_normal.{UDIM}.png")
    for tile, normals in pose_tiles(rig, args.name, repair=args.repair).items():
        path = args.output if tile is None else fill_tile(args.output, tile)
        write_normals(path, normals, convention=rig.convention, bits=args.bits)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "validate", help="check a rig file and every file it names",
        description="Check RIG's schema, inputs, drivers and ranges, and that every map and "
                    "mask it names exists, reads, has the channels used and the base's size. "
                    "Each problem names its file, line and column.",
    )
    p.add_argument("rig", metavar="RIG")
    p.set_defaults(func=_validate)

    p = subparsers.add_parser(
        "weights", help="per-frame layer weights of a rig driven by curves",
        description="Evaluate RIG's layer weights at each frame of CURVES (.anim, Live Link "
                    "Face .csv, keyframes .yaml/.json, glTF) and write one CSV row per frame. "
                    "With --tension (or a rig with weights_from: tension), layers with "
                    "tension are weighed from the head's strain at each frame instead. "
                    "Prints the rate each file's times were read at, and a take's dropouts.",
    )
    p.add_argument("rig", metavar="RIG")
    p.add_argument("curves", metavar="CURVES",
                   help="the curves, or in tension mode a mesh sequence (head.####.obj: one "
                        "mesh a frame, the head's vertices in its order) measured directly")
    p.add_argument("--frames", metavar="RANGE",
                   help="frames to write, e.g. 1001-1240 or 1-100x2 (default: the curves' "
                        "span, or a mesh sequence's frames on disk)")
    add_curve_options(p)
    p.add_argument("-o", "--output", required=True, metavar="weights.csv")
    p.add_argument("--plot", metavar="weights.png", help="also draw inputs and weights over time")
    p.add_argument("--tension", metavar="HEAD",
                   help="weigh each layer that has tension: {gain: G} from HEAD (a folder of "
                        "OBJ files or a mesh with blendshapes) deformed by CURVES: G times the "
                        "mean compression under the layer's mask, clamped to 0..1 (a rig with "
                        "weights_from: tension does so with its own head)")
    p.set_defaults(func=_weights)

    p = subparsers.add_parser(
        "pose", help="the compounded normal map of one of a rig's poses",
        description="Blend RIG's layers over its base normal map, each weighted by pose NAME's "
                    "layer weight times its mask, in stack order, with the rig's method.",
    )
    p.add_argument("rig", metavar="RIG")
    p.add_argument("name", metavar="NAME")
    p.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="the normal map; for a UDIM rig, <UDIM> where each tile's number goes "
                        "(e.g. joy_normal.<UDIM>.png)")
    add_bits_option(p)
    add_repair_option(p)
    p.set_defaults(func=_pose)
