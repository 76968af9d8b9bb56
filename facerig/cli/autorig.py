"""Verbs that fit a rig to a head: ``autorig``."""

from __future__ import annotations

import argparse
import sys

from facerig.cli.lists import comma_list, settings_of
from facerig.maps.blend import method_names, resolve

__all__ = ["register"]


def _autorig(args: argparse.Namespace) -> None:
    from facerig.autorig.build import autorig
    from facerig.autorig.folds import FoldParams
    from facerig.autorig.regions import RegionParams

    def say(line: str) -> None:
        if not args.quiet:
            print(line, file=sys.stderr, flush=True)

    layers = autorig(args.head, args.output, wrinkles=args.wrinkles, size=args.size,
                     base=args.base, method=resolve(args.method), choices=args.choices,
                     face_materials=args.face_materials,
                     regions=args.regions or RegionParams(), folds=args.folds or FoldParams(),
                     report=say)
    for layer in layers:
        say(f"{layer.region.name}: {', '.join(t.input for t in layer.driver.terms)} "
            f"-> {layer.normal.name}")
    say(f"{args.output}: {len(layers)} layers")


def _size(text: str) -> int:
    value = int(text)
    if not 16 <= value <= 16384:
        raise argparse.ArgumentTypeError(f"{text}: expected 16 to 16384 texels")
    return value


def _settings(kind: str):
    """The argparse type of ``--regions`` or ``--folds``, importing the autorig only when
    the option is given."""

    def parse(text: str):
        from facerig.autorig.folds import FoldParams
        from facerig.autorig.regions import RegionParams

        return settings_of(RegionParams if kind == "regions" else FoldParams)(text)

    return parse


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "autorig", help="fit a wrinkle rig to a head's own blendshapes",
        description="Find where HEAD's shapes compress the skin, make each region a layer "
                    "(its mask from the strain, split left and right where the shapes are), "
                    "drive it by the inputs that compress it with gains fitted so it reaches "
                    "1 where its strongest input reaches full strain, give it the wrinkle map "
                    "with most detail there (or folds synthesised from the strain where no "
                    "--wrinkles are given), and write an ordinary rig file with its masks "
                    "and maps beside it.",
    )
    p.add_argument("head", metavar="HEAD",
                   help="a folder of OBJ files (a neutral and one per shape) or a glTF/GLB "
                        "with morph targets")
    p.add_argument("--wrinkles", nargs="+", default=[], metavar="MAP",
                   help="wrinkle normal maps to choose among (e.g. wm1 wm2 wm3)")
    p.add_argument("-o", "--output", required=True, metavar="rig.yaml")
    p.add_argument("--size", type=_size, metavar="N",
                   help="map and mask size where no map gives one (default 1024)")
    p.add_argument("--base", metavar="NORMAL", help="the base normal map (default: flat)")
    p.add_argument("--method", default="compound",
                   help=f"the rig's blend method: {', '.join(method_names())} "
                        f"(default compound)")
    p.add_argument("--choices", metavar="FILE",
                   help="YAML mapping layer names to wrinkle maps, overriding the choice")
    p.add_argument("--face-materials", type=comma_list, default=[], metavar="M1,M2",
                   help="the materials the maps cover (default: the one named like face, "
                        "else the first)")
    p.add_argument("--regions", type=_settings("regions"), metavar="NAME=VALUE,...",
                   help="how regions are found, e.g. min_mean=0.03,merge=0.3: "
                        "facerig.autorig.regions.RegionParams (docs/autorig.md)")
    p.add_argument("--folds", type=_settings("folds"), metavar="NAME=VALUE,...",
                   help="how fold maps are synthesised, e.g. spacing=16,depth=0.7: "
                        "facerig.autorig.folds.FoldParams (docs/folds-and-tension.md)")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(func=_autorig)
