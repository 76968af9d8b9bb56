"""Fold maps synthesised from a real head's shapes: how far their folds run from across
the strain's direction of greatest compression, and how long each map takes.

    .venv/bin/python tools/bench_folds.py --head ICT-FaceKit/FaceXModel [--size 1024]
        [--shapes browInnerUp_L,mouthSmile_L,...] [--out DIR]

Each shape's compression and direction are drawn into tile 1001 at ``--size``; the fold
map is :func:`facerig.autorig.folds.synthesise` with the default parameters over the
covered texels, measured by :func:`facerig.autorig.folds.fold_error` over the texels the
shape compresses by more than 0.05. ``--out`` also writes each map as a PNG.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from facerig.autorig.folds import fold_error, synthesise
from facerig.heads import load_head
from facerig.heads.strain import head_plan, shape_strain
from facerig.heads.uvraster import UVRaster
from facerig.io.mapfiles import write_normals

SHAPES = "browInnerUp_L,browDown_L,mouthSmile_L,cheekSquint_L,eyeSquint_L,noseSneer_L"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--head", required=True)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--shapes", default=SHAPES)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()

    head = load_head(args.head)
    plan = head_plan(head)
    raster = UVRaster(head.uv[head.faces], args.size)
    print(f"{args.head} at {args.size}x{args.size}: bias and spread in degrees, weighted "
          f"by slope, over the texels compressed by more than 0.05")
    for shape in args.shapes.split(","):
        strain = shape_strain(head, shape, plan=plan)
        compression, direction = raster(strain.compression), raster(strain.direction)
        started = time.perf_counter()
        normals = synthesise(compression, direction, raster.coverage)
        took = time.perf_counter() - started
        region = raster.coverage & (compression > 0.05)
        bias, spread = fold_error(normals, direction, region)
        print(f"  {shape:14s} {int(region.sum()):8,d} texels  bias {bias:+6.2f}  "
              f"spread {spread:5.2f}  {took:6.2f} s")
        if args.out is not None:
            write_normals(args.out / f"folds_{shape}.png", normals, bits=8)


if __name__ == "__main__":
    main()
