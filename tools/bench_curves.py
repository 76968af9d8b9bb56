"""Curve evaluation speed: 52 keyframed curves of 500 keys each, over 100,000 frames.

Prints samples per second of :meth:`facerig.curves.curve.Curve.evaluate` called once per curve
on every frame at once (the frames spread over the curve's keys), beside the same method called once per sample (on a slice of
the frames, the rate extrapolated), for auto-tangent curves and for weighted curves
whose every span needs the Bezier time solve.

Then the time :func:`facerig.curves.readers.anim.parse_anim` takes over a Maya ``.anim``
of 52 curves and about a million keys (half the curves weighted, with fixed tangents),
beside reading the same file's bytes and splitting them into their fields in the same
process: the least any reader of the text must do.

    .venv/bin/python tools/bench_curves.py [--frames 100000] [--keys 500] [--anim-keys 19200]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from facerig.curves.curve import Curve
from facerig.curves.readers.anim import parse_anim, write_anim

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


def anim_times(keys: int) -> tuple[int, int, float, float]:
    """Keys and bytes of a .anim of :data:`_CURVES` curves of ``keys`` keys (every other
    curve weighted, fixed tangents), and the best of three seconds to parse it and to
    read and split its bytes."""
    curves = make_curves(keys, weighted=False) + make_curves(keys, weighted=True)
    chosen = {f"blendShape1.shape{i}": curves[i + (i % 2) * _CURVES] for i in range(_CURVES)}
    with tempfile.TemporaryDirectory() as folder:
        path = write_anim(Path(folder) / "bench.anim", chosen, fps=_FPS)
        parse, split = [], []
        for _ in range(3):
            start = time.perf_counter()
            fields = len(path.read_bytes().split())
            split.append(time.perf_counter() - start)
            start = time.perf_counter()
            parsed = parse_anim(path.read_bytes(), source=path)
            parse.append(time.perf_counter() - start)
        assert fields and sum(map(len, parsed.values())) == _CURVES * keys
        return _CURVES * keys, path.stat().st_size, min(parse), min(split)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000)
    parser.add_argument("--keys", type=int, default=500)
    parser.add_argument("--per-sample", type=int, default=200,
                        help="samples per curve timed one call at a time (default 200)")
    parser.add_argument("--anim-keys", type=int, default=19_200,
                        help="keys per curve of the .anim read (default 19200: 998,400 "
                             "keys, under the 1,000,000 keys and settings a file may hold)")
    args = parser.parse_args(argv)
    print(f"{_CURVES} curves x {args.keys} keys, {args.frames:,} frames\n")
    print("| curves | vectorised samples/s | one call per sample, samples/s | ratio |")
    print("|---|---:|---:|---:|")
    for label, weighted in (("auto tangents", False), ("weighted, fixed tangents", True)):
        fast, slow = rates(make_curves(args.keys, weighted=weighted), args.frames,
                           args.per_sample)
        print(f"| {label} | {fast:,.0f} | {slow:,.0f} | {fast / slow:,.0f}x |")
    keys, size, parse, split = anim_times(args.anim_keys)
    print("\n| .anim read | keys | MB | seconds | keys/s | read and split the bytes, s | "
          "ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print(f"| parse_anim | {keys:,} | {size / 1e6:.1f} | {parse:.2f} | {keys / parse:,.0f} | "
          f"{split:.2f} | {parse / split:.1f}x |")


if __name__ == "__main__":
    main()
