"""The paper's test as files: the four test maps, and the comparison report."""

from __future__ import annotations

from pathlib import Path

from facerig.io.files import ensure_folder
from facerig.io.mapfiles import write_normals
from facerig.paper.compare import Result, compare_methods
from facerig.paper.report import write_report
from facerig.paper.testmaps import TestMaps

__all__ = ["TEST_MAP_FILES", "write_test_maps", "run_compare"]

TEST_MAP_FILES = ("base", "cross", "truth", "undesired")


def write_test_maps(folder: Path, maps: TestMaps, ext: str = "png") -> list[Path]:
    """Write the four test maps (16-bit PNG, or half EXR / 16-bit TIFF by ``ext``)."""
    ensure_folder(folder)
    return [write_normals(folder / f"{name}.{ext}", getattr(maps, name))
            for name in TEST_MAP_FILES]


def run_compare(folder: Path, maps: TestMaps) -> tuple[list[Path], list[Result]]:
    """Blend the test maps with every method and write the comparison report into
    ``folder``; the files written and the results."""
    results = compare_methods(maps)
    return write_report(folder, maps, results), results
