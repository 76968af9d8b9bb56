"""The frame engine against a numpy copy of the map, today's fold, and oiiotool, in one run.

Prints, each as a Markdown table: the copy baseline and the engine per method for 8
wrinkle-sized masked layers (each mask 3-8 % of the map) and 8 dense ones at the top size,
as ms and as copies; the reference fold (``blend_stack``) on the same masked stack and the
engine's speed-up over it; the memory the stack holds and the peak of a frame; albedo on
those layers for every mode, by the colour kernel and by the numpy path, beside the normal
kernel on the same stack; ms per frame at every size for 1, 4, 8 and 16 layers; numba's
first-call (compile) cost, with and without its cache; base detail kept by every method;
reading a normal map against a bare OpenImageIO read; and ``facerig blend`` against
``oiiotool`` doing the same compound.

    .venv/bin/python tools/bench_engine.py [--sizes 1024,2048,4096] [--repeats 5] [--quick]
    .venv/bin/python tools/bench_engine.py --cli-only   # only blend against oiiotool, 4K
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
from bench_blend import best_of

from facerig.engine import LayerStack, composite
from facerig.engine.composite import active_layers, reference_colour
from facerig.engine.detail import contrast_kept, detail_kept
from facerig.maps.blend import blend_stack, method_names
from facerig.maps.modes import MODES, mode_stack
from facerig.maps.normals import from_heights

__all__ = ["main"]

KERNEL_METHODS = ("compound", "rnm", "surface")
LAYER_COUNTS = (1, 4, 8, 16)


def skin(size: int, seed: int) -> np.ndarray:
    """Unit normals of pore-like noise (float32 HxWx3)."""
    rng = np.random.default_rng(seed)
    from scipy.ndimage import gaussian_filter

    heights = gaussian_filter(rng.normal(0.0, 1.0, (size, size)).astype(np.float32), 1.0)
    return from_heights(heights * np.float32(0.5 / size))


def wrinkle_masks(size: int, count: int, seed: int) -> list[np.ndarray]:
    """``count`` 8-bit soft elliptical masks, each covering 3-8 % of the map."""
    rng = np.random.default_rng(seed)
    masks = []
    for _ in range(count):
        cover = rng.uniform(0.03, 0.08)
        aspect = rng.uniform(0.4, 1.0)
        ry = size * np.sqrt(cover * aspect / np.pi)
        rx = size * np.sqrt(cover / aspect / np.pi)
        cy, cx = rng.uniform(ry, size - ry), rng.uniform(rx, size - rx)
        rows = ((np.arange(size) - cy) / ry)[:, None] ** 2
        cols = ((np.arange(size) - cx) / rx)[None, :] ** 2
        soft = np.clip(1.5 * (1.0 - rows - cols), 0.0, 1.0)
        masks.append((np.rint(soft * 255) / 255).astype(np.float32))
    return masks


def wrinkles(size: int) -> np.ndarray:
    """A layer's normals: parallel creases across the whole map."""
    v = np.arange(size, dtype=np.float32)[:, None] / size
    u = np.arange(size, dtype=np.float32)[None, :] / size
    return from_heights(0.004 * np.sin(2 * np.pi * 40 * v) * np.cos(2 * np.pi * 3 * u))


def skin_albedo(size: int, seed: int) -> np.ndarray:
    """Linear skin colour with freckles (float32 HxWx3), as :func:`detail_scene`'s."""
    rng = np.random.default_rng(seed)
    freckles = 0.6 + 0.15 * (rng.random((size, size, 1), dtype=np.float32) > 0.97)
    return (freckles * np.array([1.0, 0.8, 0.7], np.float32)).astype(np.float32)


def crease_albedo(size: int) -> np.ndarray:
    """A layer's multiply map: darker along the creases of :func:`wrinkles` (float32 HxWx3)."""
    v = np.arange(size, dtype=np.float32)[:, None] / size
    u = np.arange(size, dtype=np.float32)[None, :] / size
    shade = 1.0 - 0.3 * (np.sin(2 * np.pi * 40 * v) * np.cos(2 * np.pi * 3 * u)) ** 2
    return np.repeat(shade.astype(np.float32)[..., None], 3, axis=-1)


def table(header: list[str], rows: list[list[object]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


class Scene:
    """The maps of one size: a base, one layer map (shared by every layer), 16 masks."""

    def __init__(self, size: int):
        self.size = size
        self.base = skin(size, 1)
        self.layer = wrinkles(size)
        self.masks = wrinkle_masks(size, max(LAYER_COUNTS), 2)

    def stack(self, method: str, count: int, masked: bool = True) -> LayerStack:
        masks = self.masks[:count] if masked else None
        return LayerStack.from_maps(self.base, [self.layer] * count, method=method, masks=masks)

    def colour_stack(self, count: int, masked: bool = True, mode: str = "multiply"
                     ) -> LayerStack:
        """A compound stack whose layers also carry an albedo map applied by ``mode``."""
        if not hasattr(self, "albedo"):
            self.albedo, self.crease = skin_albedo(self.size, 3), crease_albedo(self.size)
        return LayerStack.from_maps(
            self.base, [self.layer] * count, method="compound",
            masks=self.masks[:count] if masked else None,
            colour={"albedo": (self.albedo, [self.crease] * count)},
            modes={"albedo": [mode] * count})

    def copy_time(self, repeats: int) -> float:
        """A numpy copy of the base into a new array, as a frame is (pages faulted in)."""
        return best_of(repeats, lambda: np.array(self.base, copy=True))

    def copyto_time(self, repeats: int) -> float:
        """A numpy copy of the base into an array allocated beforehand."""
        out = np.empty_like(self.base)
        return best_of(repeats, lambda: np.copyto(out, self.base))


def frame_time(stack: LayerStack, repeats: int, weight: float = 0.8,
               channels: list[str] | None = None) -> float:
    weights = {layer.name: weight for layer in stack.layers}
    composite(stack, weights, channels=channels)  # compiles (or loads) the kernel
    return best_of(repeats, lambda: composite(stack, weights, channels=channels))


def bench_methods(scene: Scene, repeats: int, fold: bool) -> str:
    copy = scene.copy_time(repeats)
    copyto = scene.copyto_time(repeats)
    rows = [["numpy copy of the base (new array): the baseline", f"{copy * 1e3:.1f}", "1.0", ""],
            ["numpy copyto of the base (array allocated before)", f"{copyto * 1e3:.1f}",
             f"{copyto / copy:.2f}", ""]]
    for method in KERNEL_METHODS:
        masked = frame_time(scene.stack(method, 8), repeats)
        dense = frame_time(scene.stack(method, 8, masked=False), max(1, repeats // 2))
        rows.append([f"engine {method}, 8 masked", f"{masked * 1e3:.1f}", f"{masked / copy:.1f}",
                     ""])
        rows.append([f"engine {method}, 8 dense", f"{dense * 1e3:.1f}", f"{dense / copy:.1f}",
                     ""])
        if fold:
            start = time.perf_counter()
            blend_stack(scene.base, [scene.layer] * 8, method, weights=[0.8] * 8,
                        masks=scene.masks[:8])
            folded = time.perf_counter() - start
            rows.append([f"blend_stack {method}, 8 masked", f"{folded * 1e3:.0f}",
                         f"{folded / copy:.0f}", f"{folded / masked:.0f}x"])
    return (f"### {scene.size}x{scene.size}, frame time (best of {repeats})\n\n"
            + table(["", "ms", "copies", "engine speed-up"], rows))


def bench_colour(scene: Scene, repeats: int) -> str:
    """Albedo by the fused colour kernel and by the numpy path, beside the compound normal
    kernel on the same stacks."""
    copy = scene.copy_time(repeats)
    rows = [["numpy copy of the base normal map (new array): the baseline",
             f"{copy * 1e3:.1f}", "1.0", "", "", ""]]
    cases = [(f"albedo {mode}, 8 masked", True, mode) for mode in MODES]
    cases.append(("albedo multiply, 8 dense", False, "multiply"))
    for label, masked, mode in cases:
        stack = scene.colour_stack(8, masked, mode)
        runs = repeats if masked else max(1, repeats // 2)
        normal = frame_time(stack, runs, channels=["normal"])
        albedo = frame_time(stack, runs, channels=["albedo"])
        active = active_layers(stack, {layer.name: 0.8 for layer in stack.layers})
        numpy_path = best_of(runs, lambda: reference_colour(stack, "albedo", active))
        rows.append([label, f"{albedo * 1e3:.1f}", f"{albedo / copy:.1f}",
                     f"{numpy_path * 1e3:.1f}", f"{normal * 1e3:.1f}",
                     f"{albedo / normal:.2f} / {numpy_path / normal:.2f}"])
    return (f"### {scene.size}x{scene.size} albedo (HxWx3 linear), frame time beside the "
            f"compound normal kernel on the same stack (best of {repeats})\n\n"
            + table(["", "albedo ms (kernel)", "copies", "albedo ms (numpy path)",
                     "normals ms", "albedo / normals: kernel / numpy"], rows))


def bench_grid(sizes: list[int], repeats: int) -> str:
    rows = []
    for size in sizes:
        scene = Scene(size)
        copy = scene.copy_time(repeats)
        cells = [f"{size}", f"{copy * 1e3:.1f}"]
        for count in LAYER_COUNTS:
            cells.append(f"{frame_time(scene.stack('compound', count), repeats) * 1e3:.1f}")
        rows.append(cells)
        del scene
    return ("### compound, masked layers: ms per frame\n\n"
            + table(["size", "copy", *(f"{n} layers" for n in LAYER_COUNTS)], rows))


def bench_memory(scene: Scene) -> str:
    stack = scene.stack("compound", 8)
    weights = {layer.name: 0.8 for layer in stack.layers}
    composite(stack, weights)
    tracemalloc.start()
    composite(stack, weights)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    full = scene.base.nbytes * 9 + scene.masks[0].nbytes * 8
    frame = scene.base.nbytes
    mb = 1 / 2**20
    rows = [["decoded maps, uncropped (base + 8 layers + 8 float masks)", f"{full * mb:.0f}"],
            ["the stack (base + cropped layers + uint8 masks)", f"{stack.nbytes * mb:.0f}"],
            ["peak of one frame beyond the stack", f"{peak * mb:.0f}"],
            ["one frame's normal map", f"{frame * mb:.0f}"]]
    return f"### memory at {scene.size}x{scene.size}, 8 masked layers (MB)\n\n" + table(
        ["", "MB"], rows)


_FIRST_CALL = """
import time, numpy as np
from facerig.engine import LayerStack, composite
base = np.zeros((256, 256, 3), np.float32); base[..., 2] = 1
stack = LayerStack.from_maps(base, [base], method="compound")
start = time.perf_counter(); composite(stack, {"1": 0.5}); first = time.perf_counter() - start
start = time.perf_counter(); composite(stack, {"1": 0.5}); second = time.perf_counter() - start
print(first - second)
"""


def bench_compile() -> str:
    def first_call(cache: str | None) -> float:
        env = dict(os.environ)
        if cache:
            env["NUMBA_CACHE_DIR"] = cache
        done = subprocess.run([sys.executable, "-c", _FIRST_CALL], env=env, check=True,
                              capture_output=True, text=True)
        return float(done.stdout.split()[-1])

    with tempfile.TemporaryDirectory() as cache:
        cold = first_call(cache)
        warm = first_call(cache)
    return ("### numba first call (one process each)\n\n"
            + table(["", "s"], [["compile (empty cache)", f"{cold:.1f}"],
                                ["load from cache (cache=True)", f"{warm:.2f}"]]))


def detail_scene(size: int = 384):
    """Pores on the base, a broad crease layer, a mask that is 1 over the middle."""
    rng = np.random.default_rng(5)
    from scipy.ndimage import gaussian_filter

    pores = gaussian_filter(rng.normal(0, 1, (size, size)), 0.8) * 0.004
    v, u = np.mgrid[0:size, 0:size] / size
    crease = 0.02 * np.sin(2 * np.pi * 3 * v) * np.exp(-((u - 0.5) ** 2) / 0.08)
    mask = np.zeros((size, size), np.float32)
    mask[size // 6:-size // 6, size // 6:-size // 6] = 1.0
    region = np.zeros((size, size), bool)
    region[size // 5:-size // 5, size // 5:-size // 5] = True
    freckles = (0.6 + 0.15 * (rng.random((size, size, 1)) > 0.97)) * np.array([1.0, 0.8, 0.7])
    darken = np.repeat((1.0 - 0.3 * np.sin(np.pi * v) ** 2)[..., None], 3, -1)
    return (from_heights(pores), from_heights(crease), mask, region,
            freckles.astype(np.float32), darken.astype(np.float32))


def bench_detail() -> str:
    base, layer, mask, region, freckles, darken = detail_scene()
    rows = []
    for method in method_names():
        stack = LayerStack.from_maps(base, [layer], method=method, masks=[mask])
        out = composite(stack, {"1": 1.0})["normal"]
        rows.append([method, f"{detail_kept(out[..., :2], base[..., :2], region):.3f}", ""])
    for mode in MODES:
        out = mode_stack(freckles, [darken], [mode], weights=[1.0], masks=[mask])
        rows.append([f"albedo {mode}", f"{detail_kept(out, freckles, region):.3f}",
                     f"{contrast_kept(out, freckles, region):.3f}"])
    return ("### base detail kept inside a fully weighted layer (high-pass correlation; "
            "freckle contrast)\n\n" + table(["method / mode", "correlation", "contrast"], rows))


def bench_reading(size: int, repeats: int, folder: Path) -> str:
    import OpenImageIO as oiio

    from facerig.io.mapfiles import read_normals, write_normals

    normals = skin(size, 3)
    rows = []
    for name, bits in (("normal.exr", "half"), ("normal.png", "16")):
        path = folder / name
        write_normals(path, normals, bits=bits)

        def bare() -> None:
            image = oiio.ImageInput.open(str(path))
            image.read_image(format="float")
            image.close()

        plain = best_of(repeats, bare)
        ours = best_of(repeats, lambda: read_normals(path))
        rows.append([name, f"{plain * 1e3:.0f}", f"{ours * 1e3:.0f}", f"{ours / plain:.2f}"])
    return (f"### reading a {size}x{size} normal map (ms)\n\n"
            + table(["file", "OpenImageIO read", "read_normals", "ratio"], rows))


#: Runs its arguments as a command; prints the command's wall seconds and peak resident
#: memory in KB. A small process starts it, as a child's peak counts the pages it inherits.
_TIMED = ("import os, subprocess, sys, time; start = time.perf_counter(); "
          "child = subprocess.Popen(sys.argv[1:]); _, status, usage = os.wait4(child.pid, 0); "
          "print(time.perf_counter() - start, usage.ru_maxrss); "
          "sys.exit(os.waitstatus_to_exitcode(status))")


def _run_once(command: list[str], folder: Path) -> tuple[float, float]:
    """Wall seconds and peak resident memory (MB) of one run of ``command`` in ``folder``."""
    done = subprocess.run([sys.executable, "-c", _TIMED, *command], cwd=folder,
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed: {done.stderr}")
    seconds, peak = done.stdout.split()[-2:]
    return float(seconds), int(peak) / 1024


def bench_cli(size: int, folder: Path, repeats: int = 3) -> str:
    """``facerig blend`` against ``oiiotool`` doing the same compound of two zip EXRs (the
    issue's files), each with its default output codec and with the other's, and against
    the codecs' floor for facerig's output codec. The three take turns, so that a load
    that comes and goes weighs on each alike."""
    from facerig.io.images import write_image
    from facerig.maps.normals import encode

    write_image(folder / "base.exr", encode(skin(size, 4)), bits="half", compression="zip")
    write_image(folder / "layer.exr", encode(wrinkles(size)), bits="half", compression="zip")
    oiiotool = shutil.which("oiiotool") or str(Path(sys.executable).parent / "oiiotool")
    if not Path(oiiotool).exists():
        return "### facerig blend against oiiotool\n\noiiotool not found"
    facerig = [sys.executable, "-m", "facerig", "blend", "base.exr", "layer.exr"]
    peer = [oiiotool, "base.exr", "layer.exr", "--add", "--subc", "0,0,0.5",
            "--normalize:incenter=1:outcenter=0.5:scale=0.5"]
    cases = [  # (output codecs, facerig's codec, facerig's command, oiiotool's)
        ("each its default: piz / zip (the input's)", "piz", facerig + ["-o", "f.exr"],
         peer + ["-o", "o.exr"]),
        ("both zip", "zip", facerig + ["--compression", "zip", "-o", "f.exr"],
         peer + ["-o", "o.exr"]),
        ("both piz", "piz", facerig + ["-o", "f.exr"],
         peer + ["--compression", "piz", "-o", "o.exr"]),
    ]
    rows = []
    for label, codec, ours, theirs in cases:
        _bare_io(folder, codec)  # the file cache, and this process's OpenImageIO, warm
        _run_once(ours, folder)
        _run_once(theirs, folder)
        runs = [(_bare_io(folder, codec), _run_once(ours, folder), _run_once(theirs, folder))
                for _ in range(repeats)]
        floor = min(run[0] for run in runs)
        mine, peers = min(run[1] for run in runs), min(run[2] for run in runs)
        rows.append([label, f"{mine[0]:.2f}", f"{peers[0]:.2f}", f"{peers[0] / mine[0]:.2f}x",
                     f"{floor:.2f}", f"{mine[0] / floor:.2f}x", f"{mine[1]:.0f} / {peers[1]:.0f}"])
    return (f"### compound of two {size}x{size} half zip EXRs, whole process (s, best of "
            f"{repeats}; peak memory of that run)\n\n`{' '.join(['facerig'] + facerig[3:])} -o "
            f"f.exr` against `oiiotool {' '.join(peer[1:])} -o o.exr`, and against the "
            "codecs' floor: OpenImageIO in this process, with no start-up, reading both files "
            "and writing one with facerig's codec, nothing computed\n\n"
            + table(["output codec", "facerig blend", "oiiotool", "oiiotool / facerig",
                     "floor", "facerig / floor", "peak MB facerig / oiiotool"], rows))


def _bare_io(folder: Path, codec: str) -> float:
    """Read both inputs whole and write the base again as half ``codec``: what any tool
    doing the compound pays to the codecs, with nothing computed. Its wall seconds."""
    import OpenImageIO as oiio

    start = time.perf_counter()
    pixels = []
    for name in ("base.exr", "layer.exr"):
        image = oiio.ImageInput.open(str(folder / name))
        pixels.append(image.read_image(format="float"))
        image.close()
    spec = oiio.ImageSpec(pixels[0].shape[1], pixels[0].shape[0], 3, "half")
    spec.attribute("compression", codec)
    out = oiio.ImageOutput.create(str(folder / "bare.exr"))
    out.open(str(folder / "bare.exr"), spec)
    out.write_image(pixels[0])
    out.close()
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1024,2048,4096", help="map sizes, comma-separated")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="small maps, few repeats")
    parser.add_argument("--cli-only", action="store_true",
                        help="only facerig blend against oiiotool, at the largest size")
    args = parser.parse_args(argv)
    sizes = [512, 1024] if args.quick else [int(s) for s in args.sizes.split(",")]
    repeats = 2 if args.quick else args.repeats
    top = max(sizes)
    print(f"# facerig engine benchmark ({os.cpu_count()} cores)\n")
    if args.cli_only:
        with tempfile.TemporaryDirectory() as folder:
            print(bench_cli(top, Path(folder)))
        return
    print(bench_compile(), end="\n\n")
    scene = Scene(top)
    print(bench_methods(scene, repeats, fold=True), end="\n\n")
    print(bench_memory(scene), end="\n\n")
    print(bench_colour(scene, repeats), end="\n\n")
    del scene
    print(bench_grid(sizes, repeats), end="\n\n")
    print(bench_detail(), end="\n\n")
    with tempfile.TemporaryDirectory() as folder:
        print(bench_reading(top, repeats, Path(folder)), end="\n\n")
        print(bench_cli(top, Path(folder)))


if __name__ == "__main__":
    main()
