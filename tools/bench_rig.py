"""Rig evaluation speed: a rig reading all 52 ARKit inputs, over 100,000 frames.

Prints frames per second of :meth:`facerig.rig.parse.Rig.evaluate` (numpy, every frame at once)
beside a pure-Python loop that walks the same driver trees one frame at a time, the
ratio between them, and the largest difference between their weights.

    .venv/bin/python tools/bench_rig.py [--frames 100000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import bisect
import math
import time

import numpy as np

from facerig.rig.drivers import Chain, Combine, Const, Expr, Ref
from facerig.curves.names import ARKIT_BLENDSHAPES
from facerig.rig import Rig, parse_rig


def bench_rig_text() -> str:
    """13 layers, each reading 4 of the 52 inputs through every kind of operation."""
    names = ARKIT_BLENDSHAPES
    lines = ["base: {normal: base.png}", "drivers:"]
    for i in range(13):
        a, b = names[4 * i], names[4 * i + 1]
        lines.append(f"  axis{i}: {{sum: [{a}, {{input: {b}, gain: -1}}]}}")
    lines.append("layers:")
    for i in range(13):
        c, d = names[4 * i + 2], names[4 * i + 3]
        lines += [
            f"  - name: layer{i}",
            f"    maps: {{normal: layer{i}.png}}",
            "    weight:",
            "      max:",
            f"        - {{input: axis{i}, side: positive, curve: [[0, 0], [0.4, 0.1], [1, 1]]}}",
            f"        - {{input: {c}, remap: {{from: [0.1, 0.9]}}, gamma: 1.4}}",
            f"        - {{sum: [{c}, {d}], gain: 0.5, ease: true}}",
            f"        - {{product: [{d}, {{input: axis{i}, side: negative}}], offset: 0.05}}",
            "      clamp: [0, 1]",
        ]
    return "\n".join(lines) + "\n"


# --- the baseline: the same trees, one frame at a time, in plain Python ------------------

def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def _curve(x: float, xs: tuple, ys: tuple) -> float:
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, x) - 1
    t = (x - xs[i]) / (xs[i + 1] - xs[i])
    return ys[i] + t * (ys[i + 1] - ys[i])


def _smooth(x: float, e0: float, e1: float) -> float:
    t = _clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


SCALAR_OPS = {
    "gain": lambda x, k: x * k,
    "offset": lambda x, c: x + c,
    "remap": lambda x, a, b, c, d: c + _clip((x - a) / (b - a), 0.0, 1.0) * (d - c),
    "clamp": _clip,
    "ease": _smooth,
    "gamma": lambda x, g: math.copysign(abs(x) ** g, x),
    "curve": _curve,
    "side": lambda x, side: max(x if side == "positive" else -x, 0.0),
}
SCALAR_COMBINERS = {"sum": sum, "max": max, "min": min, "product": math.prod}


def scalar(expr: Expr, values: dict[str, float]) -> float:
    if isinstance(expr, Const):
        return expr.value
    if isinstance(expr, Ref):
        return values.get(expr.name, 0.0)
    if isinstance(expr, Combine):
        return SCALAR_COMBINERS[expr.kind](scalar(t, values) for t in expr.terms)
    assert isinstance(expr, Chain)
    x = scalar(expr.source, values)
    for op in expr.ops:
        x = SCALAR_OPS[op.name](x, *op.params)
    return x


def python_loop(rig: Rig, columns: dict[str, list[float]], frames: int) -> dict[str, list[float]]:
    graph = rig.graph
    limits = {layer.name: layer.range for layer in rig.layers}
    out: dict[str, list[float]] = {layer.name: [] for layer in rig.layers}
    names = list(columns)
    for f in range(frames):
        values = {name: columns[name][f] for name in names}
        for name in rig.order:
            value = scalar(graph[name], values)
            if name in limits:
                value = _clip(value, *limits[name])
            values[name] = value
        for name in out:
            out[name].append(values[name])
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=5, help="best of N numpy runs")
    args = parser.parse_args()

    rig = parse_rig(bench_rig_text(), "bench_rig.yaml")
    assert len(rig.inputs) == 52, rig.inputs
    rng = np.random.default_rng(52)
    inputs = {name: rng.random(args.frames) for name in rig.inputs}

    best = math.inf
    for _ in range(args.repeat):
        start = time.perf_counter()
        weights = rig.evaluate(inputs)
        best = min(best, time.perf_counter() - start)

    columns = {name: values.tolist() for name, values in inputs.items()}
    start = time.perf_counter()
    loop = python_loop(rig, columns, args.frames)
    slow = time.perf_counter() - start

    difference = max(float(np.max(np.abs(weights[n] - np.array(loop[n])))) for n in weights)
    print(f"rig: 52 inputs, {len(rig.drivers)} drivers, {len(rig.layers)} layers; "
          f"{args.frames:,} frames")
    print(f"numpy (Rig.evaluate):  {args.frames / best:14,.0f} frames/s  ({best * 1e3:.1f} ms)")
    print(f"pure-Python loop:      {args.frames / slow:14,.0f} frames/s  ({slow:.2f} s)")
    print(f"ratio:                 {slow / best:14,.0f}x")
    print(f"largest weight difference between the two: {difference:.2e}")


if __name__ == "__main__":
    main()
