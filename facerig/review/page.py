"""The review page of a take: one folder holding ``index.html`` and everything it shows.

The weight plot, the turntable (MP4, the GIF where the video cannot play), its contact
sheet, the blend methods side by side at one frame, that frame's baked maps and a table of
the run. Links are relative, so the folder can be moved, zipped or opened from ``file://``.
"""

from __future__ import annotations

import html
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from urllib.parse import quote

import numpy as np

from facerig import __version__
from facerig.errors import InputError
from facerig.io.files import ensure_folder, write_text
from facerig.io.images import write_image
from facerig.io.mapfiles import write_normals
from facerig.maps.colour import linear_to_srgb
from facerig.review.frames import Shot, Take, TakeSource, pick_frames
from facerig.review.lights import STUDIO, LightRig
from facerig.review.motion import Motion
from facerig.heads import SurfaceMesh
from facerig.review.turntable import Turntable, compare_strip, render_turntable

__all__ = ["COMPARED_METHODS", "Review", "peak_frame", "table_rows", "write_review"]

#: The methods the comparison strip shows by default: the proposed one and three in use.
COMPARED_METHODS = ("compound", "average", "udn", "whiteout")


@dataclass(frozen=True)
class Review:
    """The page and every file it shows, and the turntable it holds."""

    index: Path
    files: tuple[Path, ...]
    turntable: Turntable


def peak_frame(table) -> int:
    """The frame of ``table`` where the layer weights add up to the most."""
    total = np.sum([np.abs(values) for values in table.weights.values()], axis=0)
    return int(table.frames[int(np.argmax(total))])


def table_rows(table, indices: np.ndarray):
    """The rows ``indices`` of a weight table, as a table of their own."""
    from facerig.rig.weights import WeightTable

    return WeightTable(table.frames[indices], table.seconds[indices],
                       {name: values[indices] for name, values in table.inputs.items()},
                       {name: values[indices] for name, values in table.weights.items()})


def _head_row(motion: Motion) -> str:
    """What the head did: moved, with how many shapes, or held still and why."""
    source = motion.head.source if motion.head is not None else "a surface"
    if motion.moving:
        driven = int(np.count_nonzero(np.any(motion.weights, axis=0)))
        return f"{source}: moving, {driven} of {motion.weights.shape[1]} shapes driven"
    return f"{source}: still" + (f" ({motion.note})" if motion.note else "")


def _link(folder: Path, path: Path) -> str:
    return quote(Path(os.path.relpath(path, folder)).as_posix())


def _check_inside(folder: Path, turntable: Turntable) -> None:
    """A turntable given to the page must lie in its folder: the folder is the page."""
    for path in (turntable.mp4, turntable.gif, turntable.sheet):
        if folder.resolve() not in Path(path).resolve().parents:
            raise InputError(f"{path}: the review page shows only files inside its folder "
                             f"{folder}; render the turntable there (e.g. "
                             f"{folder / 'turntable' / 'turntable.####.png'}) or let the "
                             f"page render it")


def _rows(pairs: Sequence[tuple[str, str]]) -> str:
    return "\n".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
                     for k, v in pairs)


def _figure(src: str, caption: str, alt: str) -> str:
    return (f'<figure><img src="{src}" alt="{html.escape(alt)}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


_STYLE = """
body { background: #1e1e1e; color: #ddd; font: 15px/1.45 system-ui, sans-serif;
       margin: 0 auto; max-width: 1200px; padding: 1em 2em 3em; }
h1 { font-weight: 600; } h2 { border-bottom: 1px solid #444; padding-bottom: .2em; }
img, video { max-width: 100%; height: auto; background: #111; display: block; }
a { color: #8cf; } .pair img { max-width: 560px; width: 100%; }
figure { margin: 1em 0; } figcaption { color: #999; font-size: 13px; }
.pair { display: flex; gap: 1em; flex-wrap: wrap; } .pair figure { flex: 1 1 300px; }
table { border-collapse: collapse; } th, td { text-align: left; padding: .25em 1em .25em 0;
       border-bottom: 1px solid #333; vertical-align: top; } th { color: #aaa; font-weight: 500; }
"""

# the video's source failing (no H.264 decoder) swaps the player for the GIF
_FALLBACK = ("var v = this.parentNode, g = document.createElement('img'); "
             "g.src = v.dataset.gif; g.alt = 'turntable'; v.replaceWith(g);")


def _page(title: str, links: dict[str, str], turntable: Turntable, bake: int, run: str,
          methods: Sequence[str]) -> str:
    gif = links["gif"]
    return f"""<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>{html.escape(title)}</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>{_STYLE}</style></head>
<body>
<h1>{html.escape(title)}</h1>
<h2>Turntable</h2>
<video controls autoplay loop muted playsinline width="{turntable.size * len(turntable.panels)}"
       height="{turntable.size}" data-gif="{gif}">
<source src="{links["mp4"]}" type="video/mp4" onerror="{_FALLBACK}">
<img src="{gif}" alt="turntable"></video>
<p><a href="{links["mp4"]}">MP4</a> · <a href="{gif}">GIF</a> ·
{len(turntable.frames)} frames, {f"turning {turntable.turn:.0f} degrees" if turntable.turn else "swaying side to side"}</p>
<h2>Weights</h2>
{_figure(links["plot"], "every input (top) and layer weight (bottom) over the take", "weights")}
<h2>Contact sheet</h2>
{_figure(links["sheet"], "every few frames of the turntable: frame, take frame, yaw, the strongest weights", "contact sheet")}
<h2>Blend methods at frame {bake}</h2>
{_figure(links["compare"], "the same weights through " + ", ".join(methods), "method comparison")}
<h2>Baked maps at frame {bake}</h2>
<div class="pair">
{_figure(links["normal"], "normal map (encoded)", "normal map")}
{_figure(links["albedo"], "albedo (sRGB)", "albedo")}
</div>
<h2>The run</h2>
<table>
{run}
</table>
</body>
</html>
"""


def write_review(
    folder: str | os.PathLike,
    take: Take,
    *,
    mesh: SurfaceMesh | Motion | None = None,
    shot: Shot = Shot(),
    lights: LightRig = STUDIO,
    count: int = 48,
    methods: Sequence[str] = COMPARED_METHODS,
    bake_frame: int | None = None,
    turntable: Turntable | None = None,
    progress: bool = False,
    workers: int = 1,
    dask: str | None = None,
) -> Review:
    """Write the review of ``take`` (its weight table holding every frame of the take)
    into ``folder``: ``index.html`` beside its pictures.

    ``turntable`` reuses one already rendered inside ``folder``; otherwise ``count`` frames
    spread over the take are rendered as ``shot`` shoots them under ``lights`` on ``mesh``
    (a still surface, or a head's motion over every frame of the take), on ``workers`` or
    ``dask`` (see :func:`~facerig.review.turntable.render_turntable`). ``bake_frame``
    (default: the frame where the weights peak) is the frame the method strip (at most 384
    px a panel, on that frame's surface) and the baked maps show.
    """
    from facerig.engine import composite
    from facerig.review.plots import plot_weights

    started = time.perf_counter()
    rig, table, stack = take.rig, take.table, take.stack
    frames = [int(f) for f in table.frames]
    bake = peak_frame(table) if bake_frame is None else int(bake_frame)
    if bake not in frames:
        raise InputError(f"frame {bake} is not in the take's frames {frames[0]}..{frames[-1]}")
    folder = ensure_folder(folder)
    motion = Motion.of(mesh)
    title = f"{Path(take.name).name or 'take'} through {rig.name}"
    if turntable is None:
        rows = pick_frames(np.arange(len(frames)), count)
        shown = Take(stack, table_rows(table, rows))
        turntable = render_turntable(folder / "turntable" / "turntable.####.png",
                                     TakeSource(shown), mesh=motion.rows(rows), shot=shot,
                                     lights=lights, fps=take.fps, progress=progress,
                                     workers=workers, dask=dask)
    _check_inside(folder, turntable)
    plot = plot_weights(folder / "weights.png", table, title=title)

    row = frames.index(bake)
    weights = {name: float(values[row]) for name, values in table.weights.items()}
    compose = time.perf_counter()
    maps = composite(stack, weights)
    compose = time.perf_counter() - compose
    baked = ensure_folder(folder / "baked")
    normal = write_normals(baked / f"normal.{bake:04d}.png", maps["normal"],
                           convention=rig.convention, bits=8)
    albedo_map = maps.get("albedo")
    albedo = write_image(baked / f"albedo.{bake:04d}.png",
                         linear_to_srgb(albedo_map) if albedo_map is not None
                         else np.full((8, 8, 3), 0.5, np.float32), bits=8, colorspace="sRGB")
    strip = compare_strip(stack, weights, methods, mesh=motion,
                          surface=motion.surface(row) if motion.moving else None,
                          shot=replace(shot, size=min(shot.size, 384)), lights=lights)
    compare = write_image(folder / f"compare.{bake:04d}.png", strip, bits=8, colorspace="sRGB")

    files = {"mp4": turntable.mp4, "gif": turntable.gif, "sheet": turntable.sheet,
             "plot": plot, "compare": compare, "normal": normal, "albedo": albedo}
    links = {name: _link(folder, path) for name, path in files.items()}
    seconds = turntable.seconds
    run = _rows([
        ("rig", f"{rig.name} ({rig.path})"), ("method", stack.method),
        ("take", take.name or "-"), ("fps", f"{take.fps:g}"),
        ("take frames", f"{frames[0]}..{frames[-1]} ({len(frames)})"),
        ("turntable", f"{len(turntable.frames)} frames at {turntable.size} px, "
                      f"{shot.frame} framing, panels: {', '.join(turntable.panels)}"),
        ("head", _head_row(motion)),
        ("layers", ", ".join(layer.name for layer in stack.layers)),
        ("maps", f"{stack.shape[1]}x{stack.shape[0]}, channels {', '.join(stack.channels)}"),
        ("compose", f"{seconds.get('compose', compose):.3f} s per frame (engine)"),
        ("render", f"{seconds.get('render', 0.0):.3f} s per frame"),
        ("this page", f"{time.perf_counter() - started:.1f} s"),
        ("facerig", __version__),
    ])
    index = write_text(folder / "index.html",
                       _page(title, links, turntable, bake, run, methods))
    return Review(index, (index, *files.values(), *turntable.frames), turntable)
