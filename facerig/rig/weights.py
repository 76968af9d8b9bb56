"""Per-frame layer weights of a rig driven by animation curves: sampling, CSV and plot.

Frame ``f`` at ``fps`` frames per second is the time ``f / fps`` seconds; every curve is
evaluated there (interpolated, whatever rate it was recorded at), so a 60 fps capture
sampled at 24 fps reads between its samples rather than dropping any.
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.curves.curve import Curve
from facerig.errors import InputError
from facerig.io.files import atomic_target, write_text
from facerig.rig.schema import Rig

__all__ = [
    "WeightTable",
    "load_curves",
    "curve_frames",
    "rig_weights",
    "write_weights_csv",
    "check_plot_path",
    "plot_weights",
]

# Frames within this many frames of a curve's ends count as inside it (float time).
_FRAME_SLACK = 1e-6


@dataclass(frozen=True)
class WeightTable:
    """Frames, their times, the rig inputs the curves animate, and each layer's weight."""

    frames: np.ndarray
    seconds: np.ndarray
    inputs: dict[str, np.ndarray]
    weights: dict[str, np.ndarray]


def load_curves(path: str | os.PathLike, fps: float, *, take_fps: float | None = None,
                gaps: str | None = None, animation: int | str | None = None,
                report: Callable[[str], None] | None = None) -> dict[str, Curve]:
    """The curves of a file to be sampled at ``fps`` frames per second.

    ``fps`` is also the rate of a file in frames that states none; which rate applies
    to which format is the reader registry's to say
    (:data:`facerig.curves.readers.READERS`): a Live Link Face take keeps its own
    timecode rate, or ``take_fps``, since the rate the weights are sampled at is not the
    rate of the capture. The other options are :func:`~facerig.curves.readers.read_curves`'s.
    """
    from facerig.curves.readers import read_curves

    return read_curves(path, fps=fps, take_fps=take_fps, gaps=gaps, animation=animation,
                       report=report)


def curve_frames(curves: Mapping[str, Curve], fps: float) -> np.ndarray:
    """The whole frames from the earliest curve start to the latest curve end at ``fps``."""
    if not curves:
        raise InputError("no curves to take a frame range from")
    start = min(curve.start for curve in curves.values())
    end = max(curve.end for curve in curves.values())
    first = math.ceil(start * fps - _FRAME_SLACK)
    last = math.floor(end * fps + _FRAME_SLACK)
    return np.arange(first, max(first, last) + 1, dtype=np.int64)


def rig_weights(
    rig: Rig,
    curves: Mapping[str, Curve],
    fps: float,
    *,
    frames: np.ndarray | None = None,
    source: str = "the curves",
) -> WeightTable:
    """Sample the curves at each frame and evaluate the rig's layer weights there.

    Curve names may be in any spelling of an input (``EyeBlinkLeft``, ``eyeBlink_L``);
    curves that are not inputs of the rig are ignored and rig inputs with no curve read
    0, but curves sharing none of the rig's inputs are refused (the wrong rig, most likely).
    """
    frames = curve_frames(curves, fps) if frames is None else np.asarray(frames, dtype=np.int64)
    seconds = frames / fps
    wanted = set(rig.inputs)
    inputs: dict[str, np.ndarray] = {}
    for name, curve in curves.items():
        key = rig.canonical(name)
        if key not in wanted:
            continue
        if key in inputs:
            raise InputError(f"{source}: two curves are the input {key!r} (one is {name!r})")
        inputs[key] = np.asarray(curve.evaluate(seconds), dtype=np.float64)
    if not inputs:
        shown = ", ".join(list(curves)[:6]) + (", ..." if len(curves) > 6 else "")
        raise InputError(
            f"{source}: none of its curves ({shown}) is an input of the rig {rig.path}, "
            f"which reads {', '.join(rig.inputs[:6])}{', ...' if len(rig.inputs) > 6 else ''}"
        )
    ordered = {name: inputs[name] for name in rig.inputs if name in inputs}
    return WeightTable(frames, seconds, ordered, rig.evaluate(ordered))


def write_weights_csv(path: str | os.PathLike, table: WeightTable) -> Path:
    """Write ``frame,seconds,<layer>...``, one row per frame, atomically."""
    values = np.column_stack([table.seconds, *table.weights.values()])
    out = io.StringIO()
    out.write(",".join(["frame", "seconds", *table.weights]) + "\n")
    for frame, row in zip(table.frames, values):
        out.write(f"{frame}," + ",".join(f"{v:.6f}" for v in row) + "\n")
    return write_text(path, out.getvalue())


def check_plot_path(path: str | os.PathLike) -> None:
    """Refuse a plot file type matplotlib cannot write, before any work is done."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    suffix = Path(path).suffix.lower().lstrip(".")
    supported = FigureCanvasAgg.get_supported_filetypes()
    if suffix not in supported:
        raise InputError(f"{path}: cannot plot to a {suffix or 'suffix-less'!r} file; "
                         f"expected one of {', '.join(sorted(supported))}")


def plot_weights(path: str | os.PathLike, table: WeightTable, *, title: str = "") -> Path:
    """Draw every input (top) and every layer weight (bottom) over time; write atomically."""
    check_plot_path(path)
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    palette = colormaps["tab20"]
    figure = Figure(figsize=(12, 7), layout="constrained")
    FigureCanvasAgg(figure)
    top, bottom = figure.subplots(2, 1, sharex=True)
    for axes, series, label in ((top, table.inputs, "input"), (bottom, table.weights, "weight")):
        for i, (name, values) in enumerate(series.items()):  # 20 colours, then dashes
            axes.plot(table.seconds, values, linewidth=1.0, label=name, color=palette(i % 20),
                      linestyle=("-", "--", ":")[i // 20 % 3])
        axes.set_ylabel(label)
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=6, ncol=max(1, math.ceil(len(series) / 12)),
                    loc="upper left", bbox_to_anchor=(1.0, 1.0))
    bottom.set_xlabel("seconds")
    top.set_title(title)
    path = Path(path)
    with atomic_target(path) as tmp:
        figure.savefig(tmp, format=path.suffix.lstrip(".").lower(), dpi=100)
    return path
