"""Megapixels per second of every blend method at 2K and 4K, beside a plain numpy copy.

The baseline copies the same bytes (the base and the layer, float32 HxWx3) into
preallocated outputs with ``np.copyto``, in the same process, so the last column reads as
"this method costs N copies of its inputs". Prints a Markdown table.

    .venv/bin/python tools/bench_blend.py [--sizes 2048,4096] [--repeats 5]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from facerig.maps.blend import blend, method_names
from facerig.maps.normals import from_slopes

__all__ = ["best_of", "bumps", "bench_pair", "main"]


def best_of(repeats: int, run: Callable[[], object]) -> float:
    """The shortest wall time of ``repeats`` calls, in seconds."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def bumps(size: int, cycles: float, amplitude: float) -> np.ndarray:
    """Decoded unit normals (float32) of h = amplitude * sin(2 pi cycles u) sin(2 pi cycles v).

    A smooth map, as real ones are: which branch a texel takes (overlay's B < 0.5, a clamp)
    changes in coherent regions, not at random from texel to texel.
    """
    phase = np.linspace(0.0, 2.0 * np.pi * cycles, size, endpoint=False, dtype=np.float32)
    sin, cos = np.sin(phase), np.cos(phase)
    gain = np.float32(amplitude * 2.0 * np.pi * cycles / size)  # slopes per texel
    return from_slopes(gain * np.outer(sin, cos), gain * np.outer(cos, sin))


def bench_pair(size: int) -> tuple[np.ndarray, np.ndarray]:
    """A coarse base (4 bumps across) and a fine layer (37 across), both tilting up to ~50°."""
    return bumps(size, 4, size / 20), bumps(size, 37, size / 180)


def _copy(b: np.ndarray, a: np.ndarray) -> Callable[[], None]:
    out_b, out_a = np.empty_like(b), np.empty_like(a)

    def run() -> None:
        np.copyto(out_b, b)
        np.copyto(out_a, a)

    return run


def _time_size(size: int, repeats: int) -> dict[str, float]:
    """Best times of the copy and of every method on one pair of maps of ``size``²."""
    b, a = bench_pair(size)
    times = {"numpy copy (baseline)": best_of(repeats, _copy(b, a))}
    for name in method_names():
        times[name] = best_of(repeats, lambda: blend(b, a, name))
    return times


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="2048,4096", help="square sizes, comma-separated")
    parser.add_argument("--repeats", type=int, default=5, help="best of this many runs")
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]

    rows: dict[str, list[float]] = {"numpy copy (baseline)": []}
    rows.update({name: [] for name in method_names()})
    for size in sizes:
        for name, seconds in _time_size(size, args.repeats).items():
            rows[name].append(seconds)

    megapixels = [s * s / 1e6 for s in sizes]
    labels = [f"{s // 1024}K MP/s" if s % 1024 == 0 else f"{s}² MP/s" for s in sizes]
    print(f"| method | {' | '.join(labels)} | time relative to the copy |")
    print(f"|---|{'---:|' * len(sizes)}---:|")
    copy = rows["numpy copy (baseline)"]
    for name, times in rows.items():
        rates = " | ".join(f"{mp / t:,.0f}" for mp, t in zip(megapixels, times))
        ratio = " / ".join(f"{t / c:.1f}x" for t, c in zip(times, copy))
        print(f"| {name} | {rates} | {ratio} |")


if __name__ == "__main__":
    main()
