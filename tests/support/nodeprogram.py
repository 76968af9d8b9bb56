"""A node program (facerig.blender.nodes) run in numpy, node by node as Blender's shader
nodes compute them, float32 (safe division gives 0, as Blender's does): what the tests
hold to the numpy references without starting Blender."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np


def _safe_divide(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(q != 0, p / np.where(q != 0, q, 1), 0).astype(np.float32)


def _normalize(v: np.ndarray) -> np.ndarray:
    length = np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return _safe_divide(v, length)


VECTOR = {
    "ADD": np.add, "SUBTRACT": np.subtract, "MULTIPLY": np.multiply, "DIVIDE": _safe_divide,
    "MAXIMUM": np.maximum, "MINIMUM": np.minimum, "FLOOR": np.floor,
    "NORMALIZE": _normalize, "CROSS_PRODUCT": lambda p, q: np.cross(p, q),
    "DOT_PRODUCT": lambda p, q: np.sum(p * q, axis=-1), "LENGTH": lambda v: np.sqrt(np.sum(v * v, axis=-1)),
    "SCALE": lambda v, s: v * s[..., None], "ABSOLUTE": np.abs,
}
MATH = {
    "ADD": np.add, "SUBTRACT": np.subtract, "MULTIPLY": np.multiply, "DIVIDE": _safe_divide,
    "MAXIMUM": np.maximum, "MINIMUM": np.minimum, "FLOOR": np.floor, "ABSOLUTE": np.abs,
    "SQRT": lambda x: np.sqrt(np.maximum(x, 0)),
    "LESS_THAN": lambda p, q: (p < q).astype(np.float32),
    "GREATER_THAN": lambda p, q: (p > q).astype(np.float32),
}


def run_program(program: Mapping, inputs: Mapping[str, np.ndarray], shape: tuple[int, ...],
                groups: Mapping | None = None) -> dict[str, np.ndarray]:
    """Every output of ``program`` for named ``inputs`` (floats ``shape``, vectors
    ``shape + (3,)``); a group node runs its group (``groups``: the top program's)."""
    groups = program.get("groups", {}) if groups is None else groups
    results: list[list[np.ndarray]] = []

    def value(arg):
        if isinstance(arg, str):
            return np.asarray(inputs[arg], np.float32)
        if isinstance(arg, dict):
            return np.broadcast_to(np.asarray(arg["v"], np.float32), (*shape, 3))
        if isinstance(arg, list):
            return results[arg[0]][arg[1]]
        return np.full(shape, arg, np.float32)

    for kind, operation, args in program["nodes"]:
        a = [value(arg) for arg in args]
        if kind == "vector":
            out = [VECTOR[operation](*a)]
        elif kind == "math":
            out = [MATH[operation](*a)]
        elif kind == "split":
            out = [a[0][..., i] for i in range(3)]
        elif kind == "join":
            out = [np.stack(a, axis=-1)]
        elif kind == "group":
            inner = {f"in{i}": v for i, v in enumerate(a)}
            out = [run_program(groups[operation], inner, shape, groups)["out"]]
        else:  # mix
            factor = a[0][..., None]
            out = [a[1] + factor * (a[2] - a[1])]
        results.append([np.asarray(o, np.float32) for o in out])
    return {name: value(ref) for name, ref in program["outputs"].items()}
