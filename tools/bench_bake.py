"""What a bake costs, beside bare OpenImageIO writing the same frames.

1. EXR codecs on one 4K half RGB normal frame (skin-like: broad folds and fine pores):
   write and read seconds (best of --repeats) and size, lossless ones first. The bake's
   default codec is chosen from this table.
2. Frames per second of ``facerig bake`` (a rig of --layers masked layers at --size,
   --frames frames, --workers processes) beside bare OpenImageIO writing the same frames'
   pixels with the same codec, threads and worker count (the pixels already in memory):
   the bake is bounded by encoding, not by facerig, when the ratio is near 1. The bake's
   steady rate counts the frames finished after each worker's first (whose time holds
   the worker's start: process spawn, imports, the stack read, the kernels' first call);
   the start is printed apart.

    .venv/bin/python tools/bench_bake.py [--size 2048] [--frames 16] [--workers N]
        [--layers 8] [--codec-size 4096] [--repeats 3] [--skip-codecs]
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
from bench_blend import best_of

from facerig.batch import DEFAULT_EXR_COMPRESSION, bake
from facerig.batch.runners import cores
from facerig.io.images import read_image, write_image
from facerig.maps.normals import encode, from_heights

__all__ = ["skin_normals", "codec_table", "write_rig", "throughput", "main"]

LOSSLESS = ("none", "rle", "zips", "zip", "piz", "pxr24", "zstd")
LOSSY = ("b44", "dwaa")


def skin_normals(size: int, seed: int = 1) -> np.ndarray:
    """Unit normals of broad folds plus pore-scale noise, as a face's detail map holds."""
    rng = np.random.default_rng(seed)
    u = np.linspace(0.0, 1.0, size, endpoint=False, dtype=np.float32)
    folds = 0.004 * np.outer(np.sin(2 * np.pi * 7 * u), np.cos(2 * np.pi * 5 * u))
    pores = (0.16 / size) * rng.standard_normal((size, size)).astype(np.float32)
    return from_heights(folds + pores)


def _write(path: Path, pixels: np.ndarray, compression: str) -> None:
    """Bare OpenImageIO: one half EXR, no facerig in the way."""
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], "half")
    spec.attribute("compression", compression)
    out = oiio.ImageOutput.create(str(path))
    if out is None or not (out.open(str(path), spec) and out.write_image(pixels)):
        raise RuntimeError(oiio.geterror())
    out.close()


def codec_table(size: int, repeats: int, folder: Path) -> list[tuple[str, float, float, float]]:
    """``(codec, write s, read s, MB)`` for each codec on one ``size`` half RGB frame."""
    pixels = encode(skin_normals(size))
    rows = []
    for codec in LOSSLESS + LOSSY:
        path = folder / f"codec_{codec}.exr"
        written = best_of(repeats, lambda: _write(path, pixels, codec))
        read = best_of(repeats, lambda: read_image(path))
        rows.append((codec, written, read, path.stat().st_size / 1e6))
        path.unlink()
    return rows


RIG_HEAD = """
method: compound
base: {normal: base.exr, albedo: base_albedo.exr}
layers:
"""
RIG_LAYER = """
  - name: l{i}
    maps: {{normal: l{i}.exr, albedo: l{i}_albedo.exr}}
    mask: m{i}.png
    weight: {{input: custom{i}}}
"""


def write_rig(folder: Path, size: int, layers: int, frames: int) -> tuple[Path, Path]:
    """A rig of ``layers`` masked layers (each mask ~5 % of the map) at ``size``, and
    keyframes that move every layer over ``frames`` frames (no two frames alike)."""
    rng = np.random.default_rng(2)
    write_image(folder / "base.exr", encode(skin_normals(size, seed=3)))
    write_image(folder / "base_albedo.exr", 0.3 + 0.4 * rng.random((size, size, 3)),
                colorspace="sRGB")
    side = int(size * 0.22)
    text = [RIG_HEAD.lstrip("\n")]
    keys = ["channels:"]
    for i in range(layers):
        write_image(folder / f"l{i}.exr", encode(skin_normals(size, seed=10 + i)))
        write_image(folder / f"l{i}_albedo.exr", np.full((size, size, 3), 0.8), colorspace="sRGB")
        mask = np.zeros((size, size), np.float32)
        row, col = rng.integers(0, size - side, 2)
        mask[row:row + side, col:col + side] = 1.0
        write_image(folder / f"m{i}.png", mask, bits=8)
        text.append(RIG_LAYER.format(i=i))
        keys.append(f"  custom{i}: {{keys: [{{frame: 1, value: 0.{i + 1}}}, "
                    f"{{frame: {frames}, value: 1.0}}]}}")
    text.insert(0, "custom_inputs: {" + ", ".join(f"custom{i}: [0, 1]"
                                                  for i in range(layers)) + "}\n")
    (folder / "rig.yaml").write_text("".join(text))
    (folder / "keys.yaml").write_text("tangent: linear\n" + "\n".join(keys) + "\n")
    return folder / "rig.yaml", folder / "keys.yaml"


_pixels: list[np.ndarray] = []


def _load(paths: list[str], threads: int) -> None:
    oiio.attribute("threads", threads)
    oiio.attribute("exr_threads", threads)
    _pixels.extend(read_image(p) for p in paths)


def _bare_frame(index: int, folder: str, compression: str) -> None:
    _write(Path(folder) / f"bare.{index:04d}.exr", _pixels[index % len(_pixels)], compression)


def bare_rate(sources: list[Path], frames: int, workers: int, compression: str,
              folder: Path) -> float:
    """Frames per second of ``workers`` processes writing ``frames`` EXRs from pixels they
    hold (the bake's own frames, read before the clock starts)."""
    context = multiprocessing.get_context("spawn")
    threads = max(1, cores() // workers)
    with ProcessPoolExecutor(workers, mp_context=context, initializer=_load,
                             initargs=([str(p) for p in sources], threads)) as pool:
        list(pool.map(_bare_frame, range(workers), [str(folder)] * workers,
                      [compression] * workers))  # every worker up and holding its pixels
        start = time.perf_counter()
        list(pool.map(_bare_frame, range(frames), [str(folder)] * frames,
                      [compression] * frames))
        return frames / (time.perf_counter() - start)


def throughput(size: int, frames: int, workers: int, layers: int, folder: Path,
               channels: tuple[str, ...]) -> dict[str, float]:
    """The bake's end-to-end and steady frames per second, its start, and bare
    OpenImageIO's frames per second on the same frames."""
    rig, keys = write_rig(folder, size, layers, frames)
    out = folder / "out"
    out.mkdir()
    summary = bake(rig, keys, out / "f_{channel}.####.exr", frames=f"1-{frames}",
                   channels=channels, workers=workers, progress=False)
    sources = sorted(out.glob("f_*.exr"))[:2 * len(channels)]
    bare = bare_rate(sources, frames * len(channels), workers, DEFAULT_EXR_COMPRESSION, folder)
    return {"end_to_end": summary.rate, "steady": summary.steady_rate,
            "start": summary.finished[0], "bare": bare / len(channels)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=2048)
    parser.add_argument("--frames", type=int, default=16)
    parser.add_argument("--workers", type=int, default=cores())
    parser.add_argument("--layers", type=int, default=8)
    parser.add_argument("--channels", default="normal")
    parser.add_argument("--codec-size", type=int, default=4096)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-codecs", action="store_true")
    args = parser.parse_args()
    print(f"{cores()} core(s), OpenImageIO {oiio.__version__}, "
          f"{oiio.get_int_attribute('threads')} thread(s) per process by default")
    with tempfile.TemporaryDirectory(prefix="bench_bake.") as name:
        folder = Path(name)
        if not args.skip_codecs:
            print(f"\nEXR codecs, one {args.codec_size}x{args.codec_size} half RGB normal "
                  f"frame (best of {args.repeats})\n")
            print("| codec | lossless | write s | read s | MB |")
            print("|---|---|---:|---:|---:|")
            for codec, written, read, mb in codec_table(args.codec_size, args.repeats, folder):
                mark = " (default)" if codec == DEFAULT_EXR_COMPRESSION else ""
                print(f"| {codec}{mark} | {'yes' if codec in LOSSLESS else 'no'} | "
                      f"{written:.2f} | {read:.2f} | {mb:.1f} |")
        channels = tuple(args.channels.split(","))
        rates = throughput(args.size, args.frames, args.workers, args.layers, folder, channels)
        print(f"\nBake throughput: {args.size}x{args.size}, {args.layers} masked layers, "
              f"channels {','.join(channels)}, EXR half {DEFAULT_EXR_COMPRESSION}, "
              f"{args.workers} worker(s)\n")
        print("| what | frames/s | vs bare OpenImageIO |")
        print("|---|---:|---:|")
        print(f"| bare OpenImageIO write (pixels in memory) | {rates['bare']:.2f} | 1.00 |")
        print(f"| facerig bake, steady | {rates['steady']:.2f} | "
              f"{rates['steady'] / rates['bare']:.2f} |")
        print(f"| facerig bake, end to end ({args.frames} frames) | "
              f"{rates['end_to_end']:.2f} | {rates['end_to_end'] / rates['bare']:.2f} |")
        print(f"\nbake start, to its first frame (spawn, imports, stack read, first "
              f"kernels): {rates['start']:.1f} s")


if __name__ == "__main__":
    os.environ.setdefault("PYTHONWARNINGS", "ignore")
    main()
