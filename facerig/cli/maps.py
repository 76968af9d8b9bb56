"""Verbs on normal maps: ``blend`` and ``methods``."""

from __future__ import annotations

import argparse

import math

from facerig.errors import InputError
from facerig.io.files import note_input
from facerig.maps.blend import ALIASES, describe, method_names, resolve
from facerig.maps.channels import parse_mask_spec
from facerig.maps.normals import CONVENTIONS, ENCODINGS

__all__ = ["register", "add_map_options", "add_repair_option", "add_bits_option",
           "add_compression_option"]


def add_map_options(parser: argparse.ArgumentParser) -> None:
    """The options every verb that reads normal maps shares."""
    parser.add_argument("--convention", choices=CONVENTIONS, default="gl",
                        help="green channel: gl (+Y up, default) or dx (+Y down)")
    parser.add_argument("--encoding", choices=ENCODINGS, default="encoded",
                        help="encoded (0..1, default) or signed (-1..1 float files)")
    add_repair_option(parser)


def add_repair_option(parser: argparse.ArgumentParser) -> None:
    """``--repair``: fix unusable texels of the maps read instead of refusing them."""
    parser.add_argument("--repair", action="store_true",
                        help="fix NaN and z <= 0 texels instead of refusing them")


def add_bits_option(parser: argparse.ArgumentParser) -> None:
    """``--bits``: the output's depth, where its format offers a choice."""
    parser.add_argument("--bits", choices=("8", "16", "32"),
                        help="bit depth (default: PNG/TIFF 16, EXR half, TGA 8)")


def add_compression_option(parser: argparse.ArgumentParser) -> None:
    """``--compression``: the codec of EXR and TIFF outputs."""
    from facerig.io.images import COMPRESSIONS, DEFAULT_EXR_COMPRESSION

    exr, tiff = COMPRESSIONS["OpenEXR"][0], COMPRESSIONS["TIFF"][0]
    parser.add_argument("--compression", metavar="CODEC",
                        help=f"EXR: {', '.join(exr)} (default {DEFAULT_EXR_COMPRESSION}); "
                             f"TIFF: {', '.join(tiff)}")


def _split_list(text: str | None, count: int, what: str) -> list[str] | None:
    if text is None:
        return None
    items = [item.strip() for item in text.split(",")]
    if len(items) != count:
        raise InputError(f"--{what} has {len(items)} item(s) for {count} layer(s): {text!r}")
    return items


def _parse_weights(text: str | None, count: int) -> list[float]:
    items = _split_list(text, count, "weights")
    if items is None:
        return [1.0] * count
    weights = []
    for item in items:
        try:
            weight = float(item)
        except ValueError:
            raise InputError(f"--weights: {item!r} is not a number") from None
        if not math.isfinite(weight):  # nan, inf and overflowing literals such as 1e400
            raise InputError(f"--weights: {item!r} is not a finite number")
        weights.append(weight)
    return weights


def _blend(args: argparse.Namespace) -> None:
    from facerig.engine.streamed import MaskFile, fold_files, reuse_freed_memory

    reuse_freed_memory()

    masks = []
    for spec in _split_list(args.masks, len(args.layers), "masks") or [""] * len(args.layers):
        masks.append(None if spec.lower() in ("", "none", "-") else MaskFile(*parse_mask_spec(spec)))
    note_input(args.base, "the base map")  # the roles an output over one of them names
    for number, (layer, mask) in enumerate(zip(args.layers, masks), 1):
        note_input(layer, f"the map of layer {number}")
        if mask is not None:
            note_input(mask.path, f"the mask of layer {number}")
    fold_files(args.base, args.layers, args.output, method=resolve(args.method),
               weights=_parse_weights(args.weights, len(args.layers)), masks=masks,
               convention=args.convention, encoding=args.encoding, repair=args.repair,
               bits="32" if args.float else args.bits, compression=args.compression)


def _methods(args: argparse.Namespace) -> None:
    aliases = {target: name for name, target in ALIASES.items()}
    for name in method_names():
        label = f"{name} ({aliases[name]})" if name in aliases else name
        print(f"{label:<18} {describe(name)}")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "blend", help="combine a base normal map with weighted layers",
        description="Fold LAYERs over BASE in order, each over the composite beneath it.",
    )
    p.add_argument("base", metavar="BASE")
    p.add_argument("layers", metavar="LAYER", nargs="+")
    p.add_argument("--method", default="compound",
                   help=f"blend method: {', '.join(method_names())} (default compound; "
                        "`facerig methods` gives each one's source)")
    p.add_argument("--weights", metavar="W1,W2,...", help="one weight per layer (default 1)")
    p.add_argument("--masks", metavar="M1,M2,...",
                   help="one mask per layer: FILE or FILE:CHANNEL (R, G, B, A); 'none' for none")
    add_map_options(p)
    p.add_argument("-o", "--output", required=True, metavar="OUT")
    p.add_argument("--float", action="store_true", help="write full float (EXR, TIFF)")
    add_bits_option(p)
    add_compression_option(p)
    p.set_defaults(func=_blend)

    p = subparsers.add_parser("methods", help="list the blend methods and their sources")
    p.set_defaults(func=_methods)
