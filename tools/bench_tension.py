"""Tension mode on a real head: the speed of a frame's tension weights beside its
deformation and render surface, their agreement with gain-fitted drivers where a frame
is one shape, and combinations of shapes where a sum of drivers and the strain differ.

    .venv/bin/python tools/bench_tension.py --head ICT-FaceKit/FaceXModel --take TAKE.csv
        [--frames 20] [--repeat 20]

The rig is built here from the head's own shapes: one layer per shape in ``LAYERS``, its
mask the triangles that shape compresses (``clip((c - 0.2 max) / (0.3 max), 0, 1)``),
its tension gain fitted by :func:`facerig.autorig.tension.fit_gains` and its driver the
shape's input (gain 1), so both reach 1 at the shape's full strength. Times are the best
and the median of ``--repeat`` runs, in milliseconds.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from bench_heads import timed

from facerig.autorig.tension import TensionPlan, fit_gains
from facerig.curves.readers import read_curves
from facerig.heads import deform, load_head, surface
from facerig.heads.frames import shape_weights
from facerig.heads.strain import head_plan, shape_strain
from facerig.rig.weights import curve_frames

#: Each layer and the shape whose compression makes its mask.
LAYERS = {"forehead_L": "browInnerUp_L", "nasolabial_L": "mouthSmile_L",
          "crows_feet_L": "cheekSquint_L", "lower_lid_L": "eyeSquint_L",
          "frown_L": "browDown_L", "sneer_L": "noseSneer_L"}
#: Pairs of shapes, each at :data:`HALF`, whose combined strain a sum of drivers misses.
PAIRS = [("mouthSmile_L", "cheekSquint_L"), ("cheekSquint_L", "eyeSquint_L"),
         ("browInnerUp_L", "browOuterUp_L"), ("mouthSmile_L", "mouthFrown_L"),
         ("jawOpen", "mouthClose")]
HALF = 0.5


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--head", required=True)
    parser.add_argument("--take", required=True)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()

    head = load_head(args.head)
    plan = head_plan(head)
    masks = {}
    for layer, shape in LAYERS.items():
        c = shape_strain(head, shape, plan=plan).compression
        masks[layer] = np.clip((c - 0.2 * c.max()) / (0.3 * c.max()), 0, 1)
    gains = fit_gains(head, masks, {layer: [shape] for layer, shape in LAYERS.items()})
    started = time.perf_counter()
    tension = TensionPlan(head, masks, gains)
    print(f"{args.head}: {len(head.positions):,} vertices, {len(head.faces):,} triangles; "
          f"plan of {len(LAYERS)} layers built in {time.perf_counter() - started:.2f} s, "
          f"measuring {len(tension.triangles):,} triangles")

    curves = read_curves(args.take, fps=24)
    every = curve_frames(curves, 24)
    frames = every[np.linspace(0, len(every) - 1, args.frames).astype(int)]
    weights = shape_weights(head.shapes.names, curves, 24, frames).weights
    row = weights[len(weights) // 2]
    vertices = deform(head, row)
    for what, function in (("tension weights (deform + strain + means)",
                            lambda: tension.weights(row[None])),
                           ("  of which deform", lambda: deform(head, row)),
                           ("  of which strain and means", lambda: tension.compression(vertices)),
                           ("render surface (normals, tangents)",
                            lambda: surface(head, vertices))):
        best, median = timed(function, args.repeat)
        print(f"{what:44s} best {best:7.2f} ms  median {median:7.2f} ms")

    print(f"\nsingle-shape frames ({len(frames)} frames of {args.take}, each layer's shape "
          f"alone at the take's weight): tension - driver")
    measured = tension.weights(weights)
    for layer, shape in LAYERS.items():
        alone = np.zeros_like(weights)
        k = head.shape_index(shape)
        alone[:, k] = weights[:, k]
        driver = np.clip(weights[:, k], 0, 1)
        diff = tension.weights(alone)[layer] - driver
        full = measured[layer] - driver
        worst = int(np.argmax(np.abs(full)))
        others = sorted(((float(w), name) for name, w in zip(head.shapes.names, weights[worst])
                         if name != shape), reverse=True)[:3]
        print(f"  {layer:13s} {shape:14s} input up to {driver.max():.2f}: max |diff| "
              f"{np.abs(diff).max():.3f} (mean {diff.mean():+.3f}); whole frames: max "
              f"|diff| {np.abs(full).max():.3f} at frame {frames[worst]} (driver "
              f"{driver[worst]:.2f}, tension {measured[layer][worst]:.2f}; also on: "
              + ", ".join(f"{name} {w:.2f}" for w, name in others) + ")")
    print("  sweep of one shape alone, tension at inputs 0.25, 0.5, 0.75, 1:")
    for layer, shape in LAYERS.items():
        sweep = np.zeros((4, len(head.shapes)), np.float32)
        sweep[:, head.shape_index(shape)] = (0.25, 0.5, 0.75, 1.0)
        print(f"    {layer:13s} " + "  ".join(f"{w:.3f}" for w in tension.weights(sweep)[layer]))

    print(f"\npairs, each shape at {HALF}: gain x mean compression of A alone, B alone, "
          f"their sum (a linear driver's), A and B together")
    layer_gains = np.array([gains[name] for name in tension.names])
    for pair in PAIRS:
        measured_pair = []
        for on in ((pair[0],), (pair[1],), pair):
            frame = np.zeros(len(head.shapes), np.float32)
            frame[[head.shape_index(shape) for shape in on]] = HALF
            measured_pair.append(tension.compression(deform(head, frame)) * layer_gains)
        a, b, both = measured_pair
        for k, layer in enumerate(tension.names):
            if max(a[k], b[k], both[k]) > 0.15:
                print(f"  {pair[0]} + {pair[1]}: {layer:13s} {a[k]:.3f} {b[k]:.3f} "
                      f"{a[k] + b[k]:.3f} {both[k]:.3f}")


if __name__ == "__main__":
    main()
