"""BC5 normal maps: etcpak against facerig.gamekit.bc4, error and time.

Runs ``facerig prepare`` on a bundled config (into a temporary folder) and reads its
``T_<rig>_<pose>_N`` normal map (level 0, X and Y as 8-bit codes, as the DDS writer gets
them). Prints, in Markdown:

- each encoder's largest texel error and the texels more than 4 and 8 levels off, as
  texture2ddecoder decodes the blocks (it truncates the levels) and against the exact
  palette;
- the gap to the best of all 65,536 endpoint pairs (largest error over a block, exact
  palette) on the worst blocks of the map under each encoder, on uniform random blocks
  and on adversarial ones (texels near 0 and 255, outliers, two clusters);
- the time per 4096 x 4096 map (the prepared map tiled), beside etcpak's and a plain
  numpy copy of the same bytes, in the same process.

    .venv/bin/python tools/bench_bc.py [--config configs/prepare/metahuman_unreal.yaml]
        [--pose joy] [--blocks 100] [--repeats 3]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
import texture2ddecoder
import yaml
from bench_blend import best_of

from facerig.gamekit import bc4, dds, plan_prepare, run_prepare
from facerig.io.images import read_image

__all__ = ["prepared_normals", "etcpak_bc5", "stored_errors", "errors", "gaps", "main"]

ROOT = Path(__file__).resolve().parent.parent


def prepared_normals(config: Path, pose: str, folder: Path) -> tuple[str, np.ndarray]:
    """``facerig prepare`` of ``config`` into ``folder``: the pose's normal map name and
    its X and Y as HxWx2 uint8 codes."""
    data = yaml.safe_load(config.read_text())
    for key in ("rig", "take"):
        if key in data:
            data[key] = str((config.parent / data[key]).resolve())
    data["output"] = str(folder)
    copy = folder / config.name
    copy.write_text(yaml.safe_dump(data))
    plan = plan_prepare(copy)
    run_prepare(plan)
    path = next(folder.glob(f"*_{pose}_N.*"))
    codes = np.rint(read_image(path)[..., :2] * 255).astype(np.uint8)
    return path.stem, codes


def etcpak_bc5(codes: np.ndarray) -> bytes:
    """etcpak's BC5 of HxWx2 codes."""
    rgba = np.zeros(codes.shape[:2] + (4,), np.uint8)
    rgba[..., :2], rgba[..., 3] = codes, 255
    return dds.require_etcpak().compress_bc5(rgba.tobytes(), codes.shape[1], codes.shape[0])


def _channel_blocks(data: bytes) -> np.ndarray:
    """BC5 data as its BC4 blocks, red blocks then green, as uint64."""
    return np.frombuffer(data, "<u8").reshape(-1, 2).T.reshape(-1).astype(np.uint64)


def _texels(codes: np.ndarray) -> np.ndarray:
    """HxWx2 codes as (blocks, 16) texels, red blocks then green (as _channel_blocks orders
    BC5 data)."""
    return np.concatenate([bc4.blocks_of(codes[..., c]) for c in range(2)])


def stored_errors(texels: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    """Each texel's error (levels) under the exact palette and the indices ``blocks`` hold."""
    e0, e1, index = bc4.unpack(blocks)
    return np.abs(np.take_along_axis(bc4.palette(e0, e1), index, axis=1) - texels)


def errors(codes: np.ndarray, data: bytes) -> dict[str, float]:
    """The error of BC5 ``data`` of ``codes``: as texture2ddecoder decodes it, against the
    exact palette, and with the same endpoints and each texel's nearest level."""
    height, width = codes.shape[:2]
    decoded = np.frombuffer(texture2ddecoder.decode_bc5(data, width, height), np.uint8)
    decoded = decoded.reshape(height, width, 4)[..., [2, 1]].astype(np.int64)  # BGRA
    off = np.abs(decoded - codes)
    texels = _texels(codes)
    blocks = _channel_blocks(data)
    exact = stored_errors(texels, blocks)
    e0, e1, _ = bc4.unpack(blocks)
    nearest = bc4.texel_errors(texels, e0, e1)[1] / bc4.UNITS
    return {"worst": float(off.max()), "over 4": int((off > 4).sum()),
            "over 8": int((off > 8).sum()), "mean": float(off.mean()),
            "worst exact": float(exact.max()), "mean exact": float(exact.mean()),
            "worst nearest": float(nearest.max())}


def gaps(texels: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    """Each block's largest error above the best pair's (levels, exact palette)."""
    best = np.array([bc4.exhaustive(block) for block in texels]) / bc4.UNITS
    return stored_errors(texels, blocks).max(axis=1) - best


def _adversarial(count: int, rng: np.random.Generator) -> np.ndarray:
    third = count // 3
    extremes = np.where(rng.random((third, 16)) < 0.3, rng.choice([0, 2, 5, 250, 253, 255],
                                                                   (third, 16)),
                        rng.integers(60, 200, (third, 1)) + rng.integers(-30, 31, (third, 16)))
    ramp = np.linspace(0, 1, 16)[None] * rng.integers(20, 90, (third, 1)) + 100
    ramp[np.arange(third), rng.integers(0, 16, third)] += rng.integers(-60, 60, third)
    rest = count - 2 * third
    clusters = np.where(rng.random((rest, 16)) < 0.5, rng.integers(0, 256, (rest, 1)),
                        rng.integers(0, 256, (rest, 1))) + rng.integers(-6, 7, (rest, 16))
    return np.clip(np.concatenate([extremes, ramp, clusters]), 0, 255).astype(np.uint8)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path,
                        default=ROOT / "configs" / "prepare" / "metahuman_unreal.yaml")
    parser.add_argument("--pose", default="joy")
    parser.add_argument("--blocks", type=int, default=100, help="blocks per gap sample")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        name, codes = prepared_normals(args.config, args.pose, Path(folder))
    size = f"{codes.shape[1]}x{codes.shape[0]}"
    ours, theirs = bc4.encode(codes), etcpak_bc5(codes)
    print(f"## {name} ({size}, X and Y: {2 * codes.shape[0] * codes.shape[1]} texels)\n")
    print("| encoder | worst (levels) | texels > 4 | texels > 8 | mean | worst, exact "
          "palette | mean, exact | worst, same endpoints, nearest levels |")
    print("|---|---|---|---|---|---|---|---|")
    for label, data in (("etcpak", theirs), ("facerig bc4", ours)):
        e = errors(codes, data)
        print(f"| {label} | {e['worst']:.0f} | {e['over 4']} | {e['over 8']} | "
              f"{e['mean']:.3f} | {e['worst exact']:.2f} | {e['mean exact']:.3f} | "
              f"{e['worst nearest']:.2f} |")

    texels = _texels(codes)
    rng = np.random.default_rng(8)
    print(f"\n## Largest error above the best of all 65,536 pairs (levels, exact palette), "
          f"{args.blocks} blocks each\n")
    print("| blocks | encoder | worst gap | mean gap | blocks > 1 level |")
    print("|---|---|---|---|---|")
    samples = {"uniform random": rng.integers(0, 256, (args.blocks, 16)).astype(np.uint8),
               "adversarial": _adversarial(args.blocks, rng)}
    for label, data in (("etcpak", theirs), ("facerig bc4", ours)):
        worst = stored_errors(texels, _channel_blocks(data)).max(axis=1)
        samples[f"map's worst under {label}"] = texels[np.argsort(-worst,
                                                                  kind="stable")[:args.blocks]]
    for label, sample in samples.items():
        row = np.zeros((4, 4 * len(sample), 2), np.uint8)  # the blocks side by side, in X
        row[..., 0] = sample.reshape(-1, 4, 4).transpose(1, 0, 2).reshape(4, -1)
        theirs_sample = _channel_blocks(etcpak_bc5(row))[:len(sample)]
        for encoder, blocks in (("etcpak", theirs_sample),
                                ("facerig bc4", bc4.encode_blocks(sample))):
            g = gaps(sample, blocks)
            print(f"| {label} | {encoder} | {g.max():.2f} | {g.mean():.2f} | "
                  f"{int((g > 1).sum())} |")

    big = np.ascontiguousarray(np.tile(codes, (4096 // codes.shape[0], 4096 // codes.shape[1], 1)))
    rgba = np.zeros(big.shape[:2] + (4,), np.uint8)
    target = np.empty_like(rgba)
    bc4.encode(big[:64, :64])  # compile or load the kernel first
    copy = best_of(args.repeats, lambda: np.copyto(target, rgba))
    etcpak = best_of(args.repeats, lambda: etcpak_bc5(big))
    facerig = best_of(args.repeats, lambda: bc4.encode(big))
    print(f"\n## Time per 4096x4096 BC5 map ({name} tiled), best of {args.repeats}\n")
    print("| run | seconds | x numpy copy | x etcpak |")
    print("|---|---|---|---|")
    for label, seconds in (("numpy copy of the RGBA bytes", copy), ("etcpak", etcpak),
                           ("facerig bc4", facerig)):
        print(f"| {label} | {seconds:.3f} | {seconds / copy:.0f} | {seconds / etcpak:.1f} |")


if __name__ == "__main__":
    main()
