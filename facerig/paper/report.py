"""The comparison report: a Markdown table, a JSON record and a picture of every result."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from facerig.paper.compare import Result
from facerig.review.contactsheet import Card, contact_sheet
from facerig.io.files import ensure_folder, write_text
from facerig.io.images import write_image
from facerig.review.mapviews import diffuse, encoded_rgb, heatmap
from facerig.paper.testmaps import TestMaps

__all__ = [
    "HEAT_LIMIT", "ordered", "markdown_table", "report_record", "report_picture", "summary",
    "write_report",
]

#: Angular error (degrees) shown as white in the heat maps.
HEAT_LIMIT = 10.0

_KIND_ORDER = {"method": 0, "failure": 1, "reference": 2}


def ordered(results: Sequence[Result]) -> list[Result]:
    """Methods best first (by mean error on the cross), then the failures, then the reference."""
    return sorted(results, key=lambda r: (_KIND_ORDER[r.kind], r.cross.mean))


def markdown_table(results: Sequence[Result]) -> str:
    """Angular error per result, methods best first, then the failures and the reference."""
    lines = [
        "| result | kind | cross mean ° | cross p99 ° | cross max ° | whole mean ° | whole p99 ° "
        "| whole max ° |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in ordered(results):
        c, w = r.cross, r.whole
        lines.append(
            f"| {r.name} | {r.kind} | {c.mean:.2f} | {c.p99:.2f} | {c.max:.2f} "
            f"| {w.mean:.2f} | {w.p99:.2f} | {w.max:.2f} |"
        )
    return "\n".join(lines) + "\n"


def report_record(maps: TestMaps, results: Sequence[Result]) -> dict:
    """Everything the table says, as plain data, with the size and geometry of ``maps``."""
    return {
        "size": maps.size,
        "geometry": maps.geometry.as_dict(),
        "units": "degrees",
        "results": [
            {"name": r.name, "kind": r.kind, "cross": r.cross.as_dict(),
             "whole": r.whole.as_dict()}
            for r in ordered(results)
        ],
    }


def report_picture(maps: TestMaps, results: Sequence[Result], *, tile: int = 160) -> np.ndarray:
    """Cards of the inputs and truth (map, render), then each result (map, error, render)."""
    cards = [
        Card("base: concave indentation", [encoded_rgb(maps.base), diffuse(maps.base)]),
        Card("addition: embossed cross", [encoded_rgb(maps.cross), diffuse(maps.cross)]),
        Card("ground truth (from geometry)", [encoded_rgb(maps.truth), diffuse(maps.truth)]),
    ]
    for r in ordered(results):
        cards.append(Card(
            f"{r.name}: {r.cross.mean:.2f}° on the cross",
            [encoded_rgb(r.normals), heatmap(r.error, HEAT_LIMIT), diffuse(r.normals)],
        ))
    return contact_sheet(cards, columns=2, tile=tile)


def summary(results: Sequence[Result]) -> str:
    """One line per result in the report's order: its cross and whole-map mean errors."""
    width = max(len(r.name) for r in results)
    return "\n".join(f"{r.name:<{width}}  cross mean {r.cross.mean:6.2f}°  "
                     f"whole mean {r.whole.mean:6.2f}°" for r in ordered(results))


def write_report(folder: Path, maps: TestMaps, results: Sequence[Result]) -> list[Path]:
    """Write ``comparison.md``, ``comparison.json`` and ``comparison.png`` into ``folder``."""
    ensure_folder(folder)
    heading = (
        f"# Combining normal maps: angular error against geometric truth\n\n"
        f"Test maps {maps.size}x{maps.size}; the cross region is the cross's footprint "
        f"({maps.cross_region.mean() * 100:.1f}% of the map). Heat maps: black 0°, "
        f"white {HEAT_LIMIT:.0f}° or more.\n\n"
    )
    paths = [folder / "comparison.md", folder / "comparison.json", folder / "comparison.png"]
    write_text(paths[0], heading + markdown_table(results))
    write_text(paths[1], json.dumps(report_record(maps, results), indent=2) + "\n")
    write_image(paths[2], report_picture(maps, results), bits=8, colorspace="sRGB")
    return paths
