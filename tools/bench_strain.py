"""Speed of strain: every shape's strain maps at one size, beside the time to read the
head; and one deformed frame's strain (tension mode) beside a render of that frame and
beside two numpy versions, the array passes the kernel is checked against
(``StrainPlan.reference``) and a naive one (``np.linalg.eigh`` per triangle).

    .venv/bin/python tools/bench_strain.py --head ICT-FaceKit/FaceXModel [--size 1024]
        [--repeat 10] [--no-render]

Without ``--head``, the bundled head with its shapes (maps/head.glb). Maps are timed
computed (setup once, then each shape's compression, stretch and direction drawn) and
written (16-bit PNGs and the sidecar, into a temporary folder), encoded on one thread and
on the pool ``facerig strain`` uses (one thread per core, at most 4).
"""

from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np
from bench_heads import timed

from facerig.heads import deform, load_head, surface
from facerig.heads.strain import head_plan
from facerig.heads.strainmaps import HeadStrainMaps, write_strain_maps
from facerig.io.bundled import BUNDLED_HEAD_SHAPES


def naive(plan, deformed: np.ndarray) -> np.ndarray:
    """Compression per triangle by one ``np.linalg.eigh`` of C = F^T F each."""
    out = np.zeros(len(plan.faces))
    corners = np.asarray(deformed, np.float64)[plan.faces]
    for f in np.flatnonzero(plan.rest_valid):
        edges = np.column_stack([corners[f, 1] - corners[f, 0], corners[f, 2] - corners[f, 0]])
        gradient = edges @ plan.rest_inverse[f]
        smallest = np.linalg.eigh(gradient.T @ gradient)[0][0]
        out[f] = max(0.0, -0.5 * np.log(smallest))
    return out


def render_ms(head, vertices: np.ndarray, size: int, repeat: int) -> float:
    """The best milliseconds of a render of ``vertices``' surface, as bench_heads times it."""
    from facerig.review.framing import frame_mesh
    from facerig.review.renderer import Renderer

    mesh = surface(head, vertices)
    with Renderer(mesh, size) as renderer:
        renderer.set_maps(normal=np.array([[[0.0, 0.0, 1.0]]], np.float32),
                          albedo=np.full((1, 1, 3), 0.45, np.float32))
        framing = frame_mesh(mesh.positions, "face")
        renderer.render(framing, yaw=20)
        return timed(lambda: renderer.render(framing, yaw=20), repeat)[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--head", default=str(BUNDLED_HEAD_SHAPES))
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--no-render", action="store_true", help="skip the render frame")
    args = parser.parse_args()

    started = time.perf_counter()
    head = load_head(args.head)
    read = time.perf_counter() - started
    names = head.shapes.names
    print(f"{args.head}: {len(head.positions):,} vertices, {len(head.faces):,} triangles, "
          f"{len(names)} shapes")

    HeadStrainMaps(head, 16).shape(names[0])  # compiles (or loads) both kernels
    started = time.perf_counter()
    maps = HeadStrainMaps(head, args.size)
    setup = time.perf_counter() - started
    started = time.perf_counter()
    for name in names:
        maps.shape(name)
    drawn = time.perf_counter() - started
    def write(threads: int | None) -> float:
        with tempfile.TemporaryDirectory() as folder:
            started = time.perf_counter()
            write_strain_maps(maps, folder, threads=threads)
            return time.perf_counter() - started

    one_thread, written = write(1), write(None)
    print(f"\nmaps of {len(names)} shapes at {args.size}x{args.size} "
          f"({', '.join(maps.materials)}, {len(maps.triangles):,} triangles)")
    print(f"{'':>28} {'s':>7} {'of read':>8}")
    for label, seconds in (("read the head", read), ("setup (coverage, plan)", setup),
                           ("every shape's maps", drawn), ("setup + maps", setup + drawn),
                           ("written (PNG), one thread", one_thread),
                           ("written (PNG), a pool", written)):
        print(f"{label:>28} {seconds:>7.2f} {seconds / read:>7.0%}")

    plan = head_plan(head)
    weights = np.random.default_rng(16).uniform(0.0, 1.0, len(names)).astype(np.float32)
    frame = deform(head, weights)
    rows = {"strain (kernel)": timed(lambda: plan(frame), args.repeat)[0],
            "deform + strain": timed(lambda: plan(deform(head, weights)), args.repeat)[0],
            "numpy array passes": timed(lambda: plan.reference(frame), max(3, args.repeat // 2))[0],
            "numpy eigh per triangle": timed(lambda: naive(plan, frame), 1)[0]}
    if not args.no_render:
        rows["render 512x512"] = render_ms(head, frame, 512, args.repeat)
    print(f"\ntension per frame ({len(head.positions):,} vertices, {len(plan.faces):,} triangles)")
    header = f"{'':>28} {'best ms':>8} {'of kernel':>10}"
    print(header + ("" if args.no_render else f" {'of render':>10}"))
    for label, ms in rows.items():
        line = f"{label:>28} {ms:>8.2f} {ms / rows['strain (kernel)']:>9.1f}x"
        if not args.no_render:
            line += f" {ms / rows['render 512x512']:>9.0%}"
        print(line)


if __name__ == "__main__":
    main()
