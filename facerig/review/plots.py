"""Weight plots: every input a rig reads and every layer weight it drives, over time."""

from __future__ import annotations

import math
import os
from pathlib import Path

from facerig.errors import InputError
from facerig.io.files import atomic_target
from facerig.rig.weights import WeightTable

__all__ = ["check_plot_path", "plot_weights"]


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
