"""Speed of a deforming head: reading it, and per frame its deformation (every shape on),
normals and tangents, beside a render of the same mesh in the same run and beside the
dense numpy reference (every shape's full delta summed, then vertex_normals and
tangent_mesh).

    .venv/bin/python tools/bench_heads.py --head ICT-FaceKit/FaceXModel [--size 512]
        [--repeat 20]

Without ``--head``, the bundled head with its shapes (maps/head.glb). Times are the best
and the median of ``--repeat`` runs, in milliseconds.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from facerig.heads import deform, load_head, surface
from facerig.io.bundled import BUNDLED_HEAD_SHAPES


def timed(function: Callable[[], object], repeat: int) -> tuple[float, float]:
    """Best and median milliseconds of ``repeat`` calls."""
    runs = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        runs.append(time.perf_counter() - started)
    return 1e3 * min(runs), 1e3 * float(np.median(runs))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--head", default=str(BUNDLED_HEAD_SHAPES))
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()

    started = time.perf_counter()
    head = load_head(args.head)
    read = time.perf_counter() - started
    shapes = len(head.shapes)
    moved = sum(len(i) for i in head.shapes.indices)
    print(f"{args.head}: {len(head.positions):,} vertices, {len(head.faces):,} triangles, "
          f"{shapes} shapes moving {moved:,} vertices in all; read in {read:.2f} s")
    weights = np.random.default_rng(16).uniform(0.0, 1.0, shapes).astype(np.float32)
    vertices = deform(head, weights)
    mesh = surface(head, vertices)  # compiles the kernel, builds the plan
    dense = head.shapes.dense(len(head.positions))

    def reference() -> None:
        moved = head.positions + np.tensordot(weights, dense, axes=1)
        head.plan.reference(moved)

    rows = {
        "deform": timed(lambda: deform(head, weights), args.repeat),
        "normals + tangents": timed(lambda: surface(head, vertices), args.repeat),
        "frame (both)": timed(lambda: surface(head, deform(head, weights)), args.repeat),
        "dense numpy reference": timed(reference, max(3, args.repeat // 4)),
    }
    from facerig.review.framing import frame_mesh
    from facerig.review.renderer import Renderer

    framing = frame_mesh(mesh.positions, "face")
    with Renderer(mesh, args.size) as renderer:
        renderer.set_maps(normal=np.array([[[0.0, 0.0, 1.0]]], np.float32),
                          albedo=np.full((1, 1, 3), 0.45, np.float32))
        renderer.render(framing, yaw=20)  # warm: shaders compiled, buffers placed
        rows[f"render {args.size}x{args.size}"] = timed(
            lambda: renderer.render(framing, yaw=20), args.repeat)
    render = rows[f"render {args.size}x{args.size}"]
    print(f"{'per frame':>24} {'best ms':>8} {'median ms':>10} {'of render':>10}")
    for name, (best, median) in rows.items():
        print(f"{name:>24} {best:>8.2f} {median:>10.2f} {best / render[0]:>9.0%}")


if __name__ == "__main__":
    main()
