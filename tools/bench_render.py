"""Turntable speed and wrinkle visibility on the bundled head, rig and take.

Speed: seconds per turntable frame at 512 and 1024 pixels, split into the engine's compose
(every layer of the bundled rig at one frame of the take), the upload of its maps and the
render, with 4x multisampling and without; beside it the same frame drawn by a renderer made
for that frame alone (a GL context per frame, as still views were drawn before), and the
ratio between the two.

Visibility (``--visibility``): for each layer, at the take's frame where its weight peaks,
the RMS difference (8-bit grey levels) between that frame's render and the neutral render,
inside the layer's mask as the camera sees it, beside the noise floor: the same measure
between neutral and neutral turned a tenth of a degree (under half a pixel at 512). A layer
whose ratio is near 1 does not read.

Workers (``--workers 1,2``): frames per second of a whole turntable (``--frames``, default
240, at ``--size``), the bundled take through the bundled rig on the moving bundled head,
written as PNGs, MP4, GIF and contact sheet, on each worker count; the ratio to one worker,
and whether every count wrote the same PNG bytes.

Deformation (``--head``, default the bundled GLB; e.g. ICT-FaceKit's ``FaceXModel``): per
frame, every shape of the head at a weight (deform), then its normals and tangents
(surface), beside the render of that surface at 512 px.

    .venv/bin/python tools/bench_render.py [--sizes 512,1024] [--repeat 3] [--visibility]
        [--workers 1,2 [--frames 240] [--size 512]] [--head PATH]
"""

from __future__ import annotations

import argparse
import hashlib
import tempfile
import time
from pathlib import Path

import numpy as np

from facerig.engine import Compositor, LayerStack
from facerig.io.bundled import BUNDLED_RIG, BUNDLED_TAKE
from facerig.io.mapfiles import read_mask
from facerig.review.framing import frame_mesh
from facerig.review.lights import single_light
from facerig.heads import load_mesh
from facerig.review.renderer import Renderer
from facerig.rig import load_rig
from facerig.rig.weights import load_curves, rig_weights

FPS = 24.0
FLAT = np.array([[[0.0, 0.0, 1.0]]], np.float32)


def take_rows():
    rig = load_rig(BUNDLED_RIG)
    table = rig_weights(rig, load_curves(BUNDLED_TAKE, FPS), FPS)
    rows = [{name: float(values[i]) for name, values in table.weights.items()}
            for i in range(len(table.frames))]
    return rig, table, rows


def timed(function, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - started)
    return best


def bench_speed(sizes: list[int], repeat: int) -> None:
    rig, table, rows = take_rows()
    stack = LayerStack.from_rig(rig, channels=("normal", "albedo"))
    mesh = load_mesh()
    framing = frame_mesh(mesh.positions, "face")
    busiest = rows[int(np.argmax([sum(row.values()) for row in rows]))]
    compositor = Compositor(stack)
    frame = compositor(busiest)
    compose = timed(lambda: Compositor(stack)(busiest), repeat)
    print(f"maps {stack.shape[1]}x{stack.shape[0]}, {len(stack.layers)} layers, mesh "
          f"{len(mesh.faces)} triangles; best of {repeat}")
    print(f"{'size':>5} {'samples':>7} {'compose s':>10} {'upload s':>9} {'render s':>9} "
          f"{'frame s':>8} {'context/frame s':>16} {'ratio':>6}")
    for size in sizes:
        for samples in (4, 0):
            with Renderer(mesh, size, samples=samples) as renderer:
                renderer.set_maps(normal=frame["normal"], albedo=frame["albedo"])
                renderer.render(framing, yaw=30)  # warm: shaders compiled, buffers placed
                upload = timed(lambda: renderer.set_maps(normal=frame["normal"],
                                                         albedo=frame["albedo"]), repeat)
                render = timed(lambda: renderer.render(framing, yaw=30), repeat)

            def fresh() -> None:
                with Renderer(mesh, size, samples=samples) as once:
                    once.set_maps(normal=frame["normal"], albedo=frame["albedo"])
                    once.render(framing, yaw=30)

            alone = timed(fresh, repeat)
            total = compose + upload + render
            print(f"{size:>5} {samples:>7} {compose:>10.3f} {upload:>9.3f} {render:>9.3f} "
                  f"{total:>8.3f} {compose + alone:>16.3f} {(compose + alone) / total:>6.2f}")


def bench_visibility(size: int) -> None:
    rig, table, rows = take_rows()
    stack = LayerStack.from_rig(rig, channels=("normal", "albedo"))
    compositor = Compositor(stack)
    mesh = load_mesh()
    framing = frame_mesh(mesh.positions, "face")
    neutral = compositor({})
    print(f"\nvisibility at {size}px, face framing: RMS grey levels inside each layer's mask, "
          f"frame where it peaks vs neutral, and the floor (neutral vs neutral turned 0.1 deg)")
    print(f"{'layer':>16} {'frame':>6} {'weight':>7} {'yaw':>4} {'rms':>6} {'floor':>6} "
          f"{'ratio':>6}")
    with Renderer(mesh, size) as renderer, Renderer(
            mesh, size, lights=single_light((0.0, 0.0, 1.0))) as masks:
        for layer in rig.layers:
            weights = table.weights[layer.name]
            peak = int(np.argmax(weights))
            mask = read_mask(layer.mask.file.path, layer.mask.channel)
            masks.set_maps(normal=FLAT, albedo=np.repeat(mask[..., None], 3, axis=2))
            expression = compositor(rows[peak])
            for yaw in (0.0, 35.0 if layer.name.endswith("_R") else -35.0):
                region = masks.render(framing, yaw=yaw)[..., 0] > 0.25
                if region.sum() < 20:
                    continue
                renders = []
                for maps, turn in ((neutral, 0.0), (expression, 0.0), (neutral, 0.1)):
                    renderer.set_maps(normal=maps["normal"], albedo=maps["albedo"])
                    renders.append(renderer.render(framing, yaw=yaw + turn) * 255)
                rms = float(np.sqrt(((renders[1] - renders[0])[region] ** 2).mean()))
                floor = float(np.sqrt(((renders[2] - renders[0])[region] ** 2).mean()))
                print(f"{layer.name:>16} {int(table.frames[peak]):>6} {weights[peak]:>7.2f} "
                      f"{yaw:>4.0f} {rms:>6.2f} {floor:>6.2f} {rms / max(floor, 1e-9):>6.1f}")


def bench_workers(counts: list[int], frames: int, size: int) -> None:
    from facerig.review.frames import Shot, Take, TakeSource, pick_frames
    from facerig.review.jobs import HeadSpec
    from facerig.review.turntable import render_turntable
    from facerig.rig.weights import curve_frames
    from facerig.workers import cores

    rig = load_rig(BUNDLED_RIG)
    curves = load_curves(BUNDLED_TAKE, FPS)
    shown = pick_frames(curve_frames(curves, FPS), frames)
    take = Take.from_rig(rig, rig_weights(rig, curves, FPS, frames=shown), "demo", FPS, curves)
    motion = HeadSpec().motion(take)
    print(f"\n{frames}-frame turntable at {size}px, moving head ({motion.moving}), "
          f"{cores()} cores")
    print(f"{'workers':>7} {'seconds':>8} {'frames/s':>9} {'vs 1':>5} {'same bytes':>10}")
    first_rate, first_hashes = None, None
    for workers in counts:
        with tempfile.TemporaryDirectory() as folder:
            started = time.perf_counter()
            result = render_turntable(Path(folder) / "t.####.png", TakeSource(take),
                                      mesh=motion, shot=Shot(size=size, swing=35.0), fps=FPS,
                                      workers=workers)
            seconds = time.perf_counter() - started
            hashes = [hashlib.sha256(p.read_bytes()).hexdigest() for p in result.frames]
        rate = frames / seconds
        first_rate = first_rate or rate
        first_hashes = first_hashes or hashes
        print(f"{workers:>7} {seconds:>8.1f} {rate:>9.2f} {rate / first_rate:>5.2f} "
              f"{str(hashes == first_hashes):>10}")


def bench_deform(path: str | None, repeat: int) -> None:
    from facerig.heads import deform, load_head, surface
    from facerig.io.bundled import BUNDLED_HEAD_SHAPES

    head = load_head(BUNDLED_HEAD_SHAPES if path is None else path)
    weights = np.random.default_rng(1).uniform(0.0, 1.0, len(head.shapes)).astype(np.float32)
    surface(head, deform(head, weights))  # warm: compiled kernels
    moved = timed(lambda: deform(head, weights), repeat)
    vertices = deform(head, weights)
    framed = timed(lambda: surface(head, vertices), repeat)
    mesh = surface(head, vertices)
    framing = frame_mesh(mesh.positions, "face")
    with Renderer(mesh, 512) as renderer:
        renderer.render(framing, yaw=30)
        upload = timed(lambda: renderer.set_surface(surface(head, vertices)), repeat) - framed
        render = timed(lambda: renderer.render(framing, yaw=30), repeat)
    per_frame = moved + framed
    print(f"\n{head.source}: {len(head.positions)} vertices, {len(head.shapes)} shapes all "
          f"weighted; best of {repeat}")
    print(f"deform {moved * 1000:.1f} ms, normals + tangents {framed * 1000:.1f} ms, "
          f"upload {max(upload, 0.0) * 1000:.1f} ms; render at 512px {render * 1000:.1f} ms: "
          f"deformation is {100 * per_frame / render:.1f} % of the render")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="512,1024")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--visibility", action="store_true")
    parser.add_argument("--workers", help="worker counts to time a whole turntable on: 1,2")
    parser.add_argument("--frames", type=int, default=240)
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--head", help="a head with shapes to time deformation on")
    parser.add_argument("--skip-speed", action="store_true", help="leave out the frame split")
    args = parser.parse_args()
    if not args.skip_speed:
        bench_speed([int(s) for s in args.sizes.split(",")], args.repeat)
    if args.visibility:
        bench_visibility(512)
    bench_deform(args.head, args.repeat)
    if args.workers:
        bench_workers([int(s) for s in args.workers.split(",")], args.frames, args.size)


if __name__ == "__main__":
    main()
