"""Curve evaluation speed: 52 keyframed curves of 500 keys each, over 100,000 frames.

Prints samples per second of :meth:`facerig.curves.curve.Curve.evaluate` called once per curve
on every frame at once (the frames spread over the curve's keys), beside the same method called once per sample (on a slice of
the frames, the rate extrapolated), for auto-tangent curves and for weighted curves
whose every span needs the Bezier time solve.

    .venv/bin/python tools/bench_curves.py [--frames 100000] [--keys 500]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from facerig.curves.curve import Curve

_CURVES = 52
_FPS = 24.0


def make_curves(keys: int, *, weighted: bool, seed: int = 5) -> list[Curve]:
    """Random keys one to four frames apart; weighted curves get free tangent weights."""
    rng = np.random.default_rng(seed)
    curves = []
    for i in range(_CURVES):
        times = np.cumsum(rng.integers(1, 5, keys)) / _FPS
        values = rng.random(keys)
        if weighted:
            angles = rng.uniform(-60, 60, keys)
            weights = rng.uniform(0.02, 0.2, keys)
            curves.append(Curve(times, values, in_types="fixed", out_types="fixed",
                                in_angles=angles, out_angles=angles, in_weights=weights,
                                out_weights=weights, weighted=True, weight_locked=False,
                                name=f"weighted{i}"))
        else:
            curves.append(Curve(times, values, name=f"auto{i}"))
    return curves


def rates(curves: list[Curve], frames: int, per_sample: int) -> tuple[float, float]:
    """Samples per second, every sample inside the keys: all in one call per curve, and
    one call per sample."""
    samples = [np.linspace(curve.start, curve.end, frames) for curve in curves]
    start = time.perf_counter()
    for curve, seconds in zip(curves, samples):
        curve.evaluate(seconds)
    vectorised = len(curves) * frames / (time.perf_counter() - start)
    start = time.perf_counter()
    for curve, seconds in zip(curves, samples):
        for t in seconds[:: max(1, frames // per_sample)][:per_sample]:
            curve.evaluate(t)
    one_by_one = len(curves) * per_sample / (time.perf_counter() - start)
    return vectorised, one_by_one


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000)
    parser.add_argument("--keys", type=int, default=500)
    parser.add_argument("--per-sample", type=int, default=200,
                        help="samples per curve timed one call at a time (default 200)")
    args = parser.parse_args(argv)
    print(f"{_CURVES} curves x {args.keys} keys, {args.frames:,} frames\n")
    print("| curves | vectorised samples/s | one call per sample, samples/s | ratio |")
    print("|---|---:|---:|---:|")
    for label, weighted in (("auto tangents", False), ("weighted, fixed tangents", True)):
        fast, slow = rates(make_curves(args.keys, weighted=weighted), args.frames,
                           args.per_sample)
        print(f"| {label} | {fast:,.0f} | {slow:,.0f} | {fast / slow:,.0f}x |")


if __name__ == "__main__":
    main()
