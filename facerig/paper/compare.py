"""Angular error of every blend method (and the paper's failures) against geometric truth."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.maps.blend import blend, method_names
from facerig.paper.failures import FAILURES
from facerig.paper.testmaps import TestMaps

__all__ = ["ErrorStats", "Result", "angular_error", "error_stats", "compare_methods"]


def angular_error(n: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Angle in degrees between two arrays of unit vectors (float64, HxW).

    ``atan2(|n x r|, n . r)`` keeps its precision at small angles, where ``acos`` loses it.
    """
    n = np.asarray(n, dtype=np.float64)
    r = np.asarray(reference, dtype=np.float64)
    sine = np.linalg.norm(np.cross(n, r), axis=-1)
    cosine = np.einsum("...i,...i->...", n, r)
    return np.degrees(np.arctan2(sine, cosine))


@dataclass(frozen=True)
class ErrorStats:
    """Mean, 99th percentile and maximum of an angular error, in degrees."""

    mean: float
    p99: float
    max: float

    def as_dict(self) -> dict[str, float]:
        return {"mean": self.mean, "p99": self.p99, "max": self.max}


def error_stats(error: np.ndarray) -> ErrorStats:
    """Summarise an array of angular errors."""
    return ErrorStats(float(error.mean()), float(np.percentile(error, 99)), float(error.max()))


@dataclass(frozen=True)
class Result:
    """One way of combining the test maps: its output, error map and statistics."""

    name: str
    kind: str  # "method" or "failure"
    normals: np.ndarray
    error: np.ndarray
    whole: ErrorStats
    cross: ErrorStats


def _result(name: str, kind: str, normals: np.ndarray, maps: TestMaps) -> Result:
    error = angular_error(normals, maps.truth)
    return Result(
        name, kind, normals, error, error_stats(error), error_stats(error[maps.cross_region])
    )


def compare_methods(maps: TestMaps) -> list[Result]:
    """Blend the cross over the base with every method and every failure; measure each.

    Also measures the undesired outcome (the cross unaffected by the indentation), so the
    report shows how far it is from the truth.
    """
    results = [_result(name, "method", blend(maps.base, maps.cross, name), maps)
               for name in method_names()]
    results += [_result(name, "failure", failure(maps.base, maps.cross), maps)
                for name, failure in FAILURES.items()]
    results.append(_result("undesired outcome (cross unaffected)", "reference", maps.undesired,
                           maps))
    return results
