"""glTF 2.0 morph-target weight animations (``.gltf`` and ``.glb``): parse.

Follows the Khronos glTF 2.0 specification (sections 3.6 "Buffers, buffer views and
accessors", 3.11 "Animations" and appendix C "Animation sampler interpolation modes"):

* binary data comes from a GLB's ``BIN`` chunk, a base64 ``data:`` URI, or an external
  file named by a relative URI (read through the ``load_uri`` callback);
* accessors are read with numpy, honouring ``byteStride``, ``normalized`` integer weights
  (``c / 127``, ``c / 255``, ``c / 32767``, ``c / 65535``) and sparse substitution;
* channels whose ``target.path`` is ``weights`` become one curve per morph target, named
  where exporters put the names: the mesh's ``extras.targetNames`` (Blender, three.js),
  the names of the targets' accessors, the primitive's ``extras.targetNames``, in that
  order, else ``target<i>``;
* ``LINEAR`` samples become linear tangents, ``STEP`` holds, and ``CUBICSPLINE`` reads
  (in-tangent, value, out-tangent) triplets as the Hermite spline of appendix C, whose
  tangents are scaled by the time between keys: fixed tangents with those slopes.
"""

from __future__ import annotations

import base64
import json
import os
import struct
from collections.abc import Callable
from typing import Any
from urllib.parse import unquote

import numpy as np

from facerig.curves.curve import Curve, slope_angle
from facerig.errors import InputError, located

__all__ = ["parse_gltf", "COMPONENT_TYPES", "INTERPOLATIONS"]

#: glTF componentType -> (little-endian dtype, divisor for normalized integers).
COMPONENT_TYPES: dict[int, tuple[str, float]] = {
    5120: ("<i1", 127.0), 5121: ("<u1", 255.0), 5122: ("<i2", 32767.0),
    5123: ("<u2", 65535.0), 5125: ("<u4", 0.0), 5126: ("<f4", 0.0),
}
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")
_GLB_MAGIC, _JSON_CHUNK, _BIN_CHUNK = b"glTF", 0x4E4F534A, 0x004E4942


class _Document:
    def __init__(self, data: bytes, source: str,
                 load_uri: Callable[[str], bytes] | None) -> None:
        self.source = source
        self.load_uri = load_uri
        self.binary: bytes | None = None
        if data[:4] == _GLB_MAGIC:
            text = self._split_glb(data)
        else:
            text = data.decode("utf-8-sig", errors="replace")
        try:
            self.json: dict[str, Any] = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InputError(f"{located(source, exc.lineno, exc.colno)}: not valid JSON "
                             f"({exc.msg})") from None
        if not isinstance(self.json, dict) or "asset" not in self.json:
            raise self.error("not a glTF document (no 'asset')")
        version = str(self.json["asset"].get("version", ""))
        if not version.startswith("2."):
            raise self.error(f"glTF version {version!r}; expected 2.x")
        self.buffers: dict[int, bytes] = {}

    def error(self, message: str) -> InputError:
        return InputError(f"{self.source}: {message}")

    def _split_glb(self, data: bytes) -> str:
        if len(data) < 20:
            raise self.error("GLB header is truncated")
        _, version, length = struct.unpack_from("<4sII", data, 0)
        if version != 2:
            raise self.error(f"GLB version {version}; expected 2")
        if length > len(data):
            raise self.error(f"GLB says {length} bytes but the file has {len(data)}")
        offset, text = 12, None
        while offset + 8 <= length:
            size, kind = struct.unpack_from("<II", data, offset)
            chunk = data[offset + 8: offset + 8 + size]
            if len(chunk) != size:
                raise self.error(f"GLB chunk at byte {offset} is truncated")
            if kind == _JSON_CHUNK and text is None:
                text = chunk.decode("utf-8")
            elif kind == _BIN_CHUNK and self.binary is None:
                self.binary = chunk
            offset += 8 + size + (-size % 4)
        if text is None:
            raise self.error("GLB has no JSON chunk")
        return text

    def item(self, kind: str, index: Any, where: str) -> dict[str, Any]:
        items = self.json.get(kind, [])
        if not isinstance(index, int) or not 0 <= index < len(items):
            raise self.error(f"{where}: {kind} index {index!r} does not exist "
                             f"(the file has {len(items)})")
        return items[index]

    def buffer(self, index: int, where: str) -> bytes:
        if index not in self.buffers:
            spec = self.item("buffers", index, where)
            uri = spec.get("uri")
            if uri is None:
                if self.binary is None:
                    raise self.error(f"buffer {index} has no uri and there is no GLB BIN chunk")
                data = self.binary
            elif uri.startswith("data:"):
                header, _, payload = uri.partition(",")
                if not header.endswith(";base64"):
                    raise self.error(f"buffer {index}: only base64 data URIs are read")
                data = base64.b64decode(payload)
            elif self.load_uri is None:
                raise self.error(f"buffer {index} names the file {uri!r}, which cannot be "
                                 "read from here")
            else:
                data = self.load_uri(unquote(uri))
            if len(data) < spec.get("byteLength", 0):
                raise self.error(f"buffer {index} has {len(data)} bytes; byteLength says "
                                 f"{spec['byteLength']}")
            self.buffers[index] = data
        return self.buffers[index]

    def _view(self, view_index: int, offset: int, dtype: np.dtype, count: int, width: int,
              where: str) -> np.ndarray:
        view = self.item("bufferViews", view_index, where)
        data = self.buffer(view.get("buffer"), f"bufferView {view_index}")
        item = dtype.itemsize * width
        stride = view.get("byteStride") or item
        start = view.get("byteOffset", 0) + offset
        end = start + stride * (count - 1) + item if count else start
        if end > view.get("byteOffset", 0) + view["byteLength"] or end > len(data):
            raise self.error(f"{where}: {count} items run past the end of bufferView "
                             f"{view_index}")
        return np.ndarray((count, width), dtype, buffer=data, offset=start,
                          strides=(stride, dtype.itemsize)).copy()

    def accessor(self, index: int, where: str) -> np.ndarray:
        """An accessor's data as float64 (count, width), normalized integers scaled."""
        spec = self.item("accessors", index, where)
        where = f"accessor {index}"
        kind = spec.get("componentType")
        if kind not in COMPONENT_TYPES or spec.get("type") not in _WIDTHS:
            raise self.error(f"{where}: componentType {kind!r} / type {spec.get('type')!r} "
                             "is not one glTF defines")
        code, divisor = COMPONENT_TYPES[kind]
        dtype, width, count = np.dtype(code), _WIDTHS[spec["type"]], spec.get("count", 0)
        if "bufferView" in spec:
            values = self._view(spec["bufferView"], spec.get("byteOffset", 0), dtype, count,
                                width, where)
        else:
            values = np.zeros((count, width), dtype)
        sparse = spec.get("sparse")
        if sparse:
            indices = sparse["indices"]
            index_type = np.dtype(COMPONENT_TYPES[indices["componentType"]][0])
            at = self._view(indices["bufferView"], indices.get("byteOffset", 0), index_type,
                            sparse["count"], 1, f"{where} sparse indices")[:, 0]
            if at.size and at.max() >= count:
                raise self.error(f"{where}: sparse index {at.max()} is past count {count}")
            values[at] = self._view(sparse["values"]["bufferView"],
                                    sparse["values"].get("byteOffset", 0), dtype,
                                    sparse["count"], width, f"{where} sparse values")
        result = values.astype(np.float64)
        if spec.get("normalized") and divisor:
            result = np.maximum(result / divisor, -1.0)
        return result


def _usable(names: object, count: int) -> bool:
    return (isinstance(names, list) and len(names) == count and len(set(names)) == count
            and all(isinstance(n, str) and n for n in names))


def _accessor_names(doc: _Document, targets: list[Any]) -> list[Any]:
    """Each morph target's name from its accessors (POSITION's first), None where unnamed."""
    names = []
    for target in targets:
        attributes = target if isinstance(target, dict) else {}
        order = sorted(attributes, key=lambda a: a != "POSITION")
        found = [doc.json.get("accessors", [])[attributes[a]].get("name") for a in order
                 if isinstance(attributes[a], int)
                 and 0 <= attributes[a] < len(doc.json.get("accessors", []))]
        names.append(next((n for n in found if n), None))
    return names


def _target_names(doc: _Document, node_index: int, where: str) -> tuple[str, list[str]]:
    """The node's name and its morph targets' names, from where exporters put them:
    ``mesh.extras.targetNames``, the targets' accessor names, ``primitive.extras
    .targetNames``, in that order; ``target<i>`` when none names every target once."""
    node = doc.item("nodes", node_index, where)
    if "mesh" not in node:
        raise doc.error(f"{where}: node {node_index} animates weights but has no mesh")
    mesh = doc.item("meshes", node["mesh"], f"node {node_index}")
    primitive = (mesh.get("primitives") or [{}])[0]
    targets = primitive.get("targets", [])
    count = len(targets) if targets else len(mesh.get("weights", []))
    candidates = ((mesh.get("extras") or {}).get("targetNames"),
                  _accessor_names(doc, targets),
                  (primitive.get("extras") or {}).get("targetNames"))
    names = next((c for c in candidates if _usable(c, count)),
                 [f"target{i}" for i in range(count)])
    return str(node.get("name", f"node{node_index}")), [str(n) for n in names]


def _choose(doc: _Document, animations: list[dict[str, Any]],
            animation: int | str | None) -> int:
    """The index of the animation named or indexed (the first when None)."""
    if animation is None:
        return 0
    named = [i for i, a in enumerate(animations) if a.get("name") == animation]
    if named:
        return named[0]
    text = str(animation).strip()
    if text.lstrip("-").isdigit() and 0 <= int(text) < len(animations):
        return int(text)
    listed = ", ".join(f"#{i} {a.get('name', '(unnamed)')!r}" for i, a in enumerate(animations))
    raise doc.error(f"no animation named or numbered {animation!r}; it has {listed}")


def _curves_of(times: np.ndarray, output: np.ndarray, mode: str, names: list[str],
               label: str) -> dict[str, Curve]:
    count, targets = times.size, len(names)
    per_key = 3 if mode == "CUBICSPLINE" else 1
    if output.size != count * per_key * targets:
        raise InputError(f"{label}: {output.size} output values for {count} keys x "
                         f"{per_key} x {targets} morph targets")
    values = output.reshape(count, per_key, targets)
    curves = {}
    for j, name in enumerate(names):
        options: dict[str, Any]
        if mode == "STEP":
            options = {"in_types": "step", "out_types": "step"}
        elif mode == "CUBICSPLINE":
            options = {"in_types": "fixed", "out_types": "fixed",
                       "in_angles": slope_angle(values[:, 0, j]),
                       "out_angles": slope_angle(values[:, 2, j])}
        else:
            options = {"in_types": "linear", "out_types": "linear"}
        curves[name] = Curve(times, values[:, per_key // 2, j], name=f"{label}: {name}",
                             **options)
    return curves


def parse_gltf(data: bytes, *, source: str | os.PathLike = "<gltf>",
               load_uri: Callable[[str], bytes] | None = None,
               animation: int | str | None = None) -> dict[str, Curve]:
    """Morph-target weight curves of one glTF animation: the first, or ``animation`` by
    name, else by index (``2`` or ``"2"``); the error for a wrong one lists them all.

    Keyed by target name; a name animated on two nodes becomes ``node.target``.
    """
    doc = _Document(data, str(source), load_uri)
    animations = doc.json.get("animations", [])
    if not animations:
        raise doc.error("holds no animations")
    chosen = _choose(doc, animations, animation)
    spec = doc.item("animations", chosen, "animation")
    label = f"{doc.source}: animation {spec.get('name', chosen)!r}"
    found: list[tuple[str, str, Curve]] = []
    nodes_seen: set[int] = set()
    for c, channel in enumerate(spec.get("channels", [])):
        target = channel.get("target", {})
        if target.get("path") != "weights":
            continue
        node_index = target.get("node")
        if node_index in nodes_seen:
            raise doc.error(f"channel {c}: node {node_index}'s weights are animated twice")
        nodes_seen.add(node_index)
        node_name, names = _target_names(doc, node_index, f"channel {c}")
        samplers = spec.get("samplers", [])
        sampler_index = channel.get("sampler")
        if not isinstance(sampler_index, int) or not 0 <= sampler_index < len(samplers):
            raise doc.error(f"channel {c}: sampler {sampler_index!r} does not exist")
        sampler = samplers[sampler_index]
        mode = sampler.get("interpolation", "LINEAR")
        if mode not in INTERPOLATIONS:
            raise doc.error(f"sampler {sampler_index}: unknown interpolation {mode!r}; "
                            f"expected one of {', '.join(INTERPOLATIONS)}")
        times = doc.accessor(sampler.get("input"), f"sampler {sampler_index} input")
        output = doc.accessor(sampler.get("output"), f"sampler {sampler_index} output")
        curves = _curves_of(times[:, 0], output, mode, names,
                            f"{label} sampler {sampler_index}")
        found += [(node_name, name, curve) for name, curve in curves.items()]
    if not found:
        raise doc.error(f"animation {spec.get('name', chosen)!r} animates no morph weights")
    names = [name for _, name, _ in found]
    return {name if names.count(name) == 1 else f"{node}.{name}": curve
            for node, name, curve in found}
