"""glTF 2.0 morph-target weight animations (``.gltf`` and ``.glb``): parse.

Follows the Khronos glTF 2.0 specification (sections 3.6 "Buffers, buffer views and
accessors", 3.11 "Animations" and appendix C "Animation sampler interpolation modes"):

* binary data comes from a GLB's ``BIN`` chunk, a base64 ``data:`` URI, or an external
  file named by a relative URI (read through the ``load_uri`` callback); a buffer view
  compressed by ``EXT_meshopt_compression`` (what gltfpack writes) is decoded with the
  ``meshoptimizer`` package, its filters (octahedral, quaternion, exponential) undone;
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
import binascii
import json
import math
import os
import struct
import sys
from collections.abc import Callable
from typing import Any
from urllib.parse import unquote

import numpy as np

from facerig.curves.curve import MAX_FILE_KEYS, MAX_KEYS, Curve, slope_angle
from facerig.errors import InputError, located, require

__all__ = ["parse_gltf", "GltfDocument", "mesh_target_names", "COMPONENT_TYPES",
           "INTERPOLATIONS", "MAX_TARGETS"]

#: glTF componentType -> (little-endian dtype, divisor for normalized integers).
COMPONENT_TYPES: dict[int, tuple[str, float]] = {
    5120: ("<i1", 127.0), 5121: ("<u1", 255.0), 5122: ("<i2", 32767.0),
    5123: ("<u2", 65535.0), 5125: ("<u4", 0.0), 5126: ("<f4", 0.0),
}
_INDEX_TYPES = (5121, 5123, 5125)  # sparse indices are unsigned (spec 3.6.2.3)
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")
#: The most morph targets a mesh may animate (ARKit has 52, a film face a thousand or so).
MAX_TARGETS = 65_536
_GLB_MAGIC, _JSON_CHUNK, _BIN_CHUNK = b"glTF", 0x4E4F534A, 0x004E4942
_MESHOPT_MODES = ("ATTRIBUTES", "TRIANGLES", "INDICES")
#: EXT_meshopt_compression filters and the meshoptimizer function that undoes each.
_MESHOPT_FILTERS = {"NONE": "", "OCTAHEDRAL": "decode_filter_oct",
                    "QUATERNION": "decode_filter_quat", "EXPONENTIAL": "decode_filter_exp"}


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text} is not finite")
    return value


def _no_constant(text: str) -> float:
    raise ValueError(f"{text} is not a number JSON allows")


def _shown(value: Any) -> str:
    """A member's value as a message quotes it: short, strings in quotes."""
    text = repr(value) if isinstance(value, str) else json.dumps(value)
    return text if len(text) <= 40 else f"{text[:40]}..."


class GltfDocument:
    """A glTF document whose every member is checked for its shape as it is read: each
    getter names what it expected and where (``accessor 3: count``)."""

    def __init__(self, data: bytes, source: str,
                 load_uri: Callable[[str], bytes] | None) -> None:
        self.source = source
        self.load_uri = load_uri
        self.binary: bytes | None = None
        text = self._split_glb(data) if data[:4] == _GLB_MAGIC else self._text(data, "file")
        try:
            document = json.loads(text, parse_float=_finite, parse_constant=_no_constant)
        except json.JSONDecodeError as exc:
            raise InputError(f"{located(source, exc.lineno, exc.colno)}: not valid JSON "
                             f"({exc.msg})") from None
        except ValueError as exc:
            raise self.error(f"not valid JSON ({exc})") from None
        except RecursionError:
            raise self.error(f"JSON nested deeper than the limit of about "
                             f"{sys.getrecursionlimit()} levels the reader follows") from None
        if not isinstance(document, dict) or not isinstance(document.get("asset"), dict):
            raise self.error("not a glTF document (no 'asset' object)")
        self.json: dict[str, Any] = document
        version = document["asset"].get("version")
        if not isinstance(version, str) or not version.startswith("2."):
            raise self.error(f"glTF version {version!r}; expected 2.x")
        self.buffers: dict[int, bytes] = {}
        self._decoded: dict[int, bytes] = {}

    def error(self, message: str) -> InputError:
        return InputError(f"{self.source}: {message}")

    def _text(self, data: bytes, what: str) -> str:
        try:
            return data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise self.error(f"the JSON {what} is not UTF-8 text (byte {exc.start})") from None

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
                text = self._text(chunk, "chunk")
            elif kind == _BIN_CHUNK and self.binary is None:
                self.binary = chunk
            offset += 8 + size + (-size % 4)
        if text is None:
            raise self.error("GLB has no JSON chunk")
        return text

    # -- members, checked -------------------------------------------------------------

    def member(self, owner: dict[str, Any], key: str, kind: type | tuple[type, ...],
               where: str, default: Any = None) -> Any:
        """``owner[key]`` when it is of ``kind``; ``default`` when absent (None: required)."""
        if key not in owner:
            if default is None:
                raise self.error(f"{where} has no {key!r}")
            return default
        value = owner[key]
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if not isinstance(value, kinds) or isinstance(value, bool) and bool not in kinds:
            names = " or ".join(k.__name__ for k in kinds)
            raise self.error(f"{where}: {key} is {_shown(value)}; expected a JSON {names}")
        return value

    def count(self, owner: dict[str, Any], key: str, where: str, default: int | None = None,
              minimum: int = 0) -> int:
        """A whole number ``owner[key]`` of at least ``minimum`` (offsets, lengths, indices)."""
        value = self.member(owner, key, int, where, default)
        if value < minimum:
            raise self.error(f"{where}: {key} is {value}; expected at least {minimum}")
        return value

    def items(self, kind: str) -> list[Any]:
        return self.member(self.json, kind, list, "the document", [])

    def item(self, kind: str, index: Any, where: str) -> dict[str, Any]:
        items = self.items(kind)
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(items):
            raise self.error(f"{where}: {kind} index {_shown(index)} does not exist "
                             f"(the file has {len(items)})")
        if not isinstance(items[index], dict):
            raise self.error(f"{kind} {index} is not an object")
        return items[index]

    def buffer(self, index: int, where: str) -> bytes:
        spec = self.item("buffers", index, where)
        if index not in self.buffers:
            where = f"buffer {index}"
            uri = self.member(spec, "uri", str, where, "")
            length = self.count(spec, "byteLength", where, minimum=1)
            if not uri:
                if self.binary is None:
                    raise self.error(f"{where} has no uri and there is no GLB BIN chunk")
                data = self.binary
            elif uri.startswith("data:"):
                header, _, payload = uri.partition(",")
                if not header.endswith(";base64"):
                    raise self.error(f"{where}: only base64 data URIs are read")
                try:
                    data = base64.b64decode(payload, validate=True)
                except (binascii.Error, ValueError) as exc:
                    raise self.error(f"{where}: the data URI is not whole base64 ({exc})") \
                        from None
            elif self.load_uri is None:
                raise self.error(f"{where} names the file {uri!r}, which cannot be read "
                                 "from here")
            else:
                data = self._load(unquote(uri), where)
            if len(data) < length:
                raise self.error(f"{where} has {len(data)} bytes; byteLength says {length}")
            self.buffers[index] = data
        return self.buffers[index]

    def _load(self, uri: str, where: str) -> bytes:
        """The bytes of the file a buffer's relative ``uri`` names, errors placed here."""
        assert self.load_uri is not None
        try:
            if "\0" in uri:
                raise InputError(f"{uri!r} holds a NUL character")
            return self.load_uri(uri)
        except InputError as exc:
            raise self.error(f"{where}: {exc}") from None
        except (OSError, ValueError) as exc:
            raise self.error(f"{where}: the file {uri[:80]!r} cannot be read ({exc})") from None

    def _meshopt(self, view_index: int, spec: Any, name: str) -> bytes:
        """The bytes of a buffer view that ``EXT_meshopt_compression`` compresses, decoded
        (and cached): ``count`` items of ``byteStride`` bytes."""
        if view_index in self._decoded:
            return self._decoded[view_index]
        where = f"{name} EXT_meshopt_compression"
        if not isinstance(spec, dict):
            raise self.error(f"{where} is not an object")
        source = self.buffer(spec.get("buffer"), where)
        start = self.count(spec, "byteOffset", where, 0)
        length = self.count(spec, "byteLength", where, minimum=1)
        stride = self.count(spec, "byteStride", where, minimum=1)
        count = self.count(spec, "count", where, minimum=1)
        mode = self.member(spec, "mode", str, where)
        filter_ = self.member(spec, "filter", str, where, "NONE")
        if start + length > len(source):
            raise self.error(f"{where}: {length} bytes at {start} run past the end of its "
                             f"buffer ({len(source)} bytes)")
        if count * stride > MAX_FILE_KEYS * 12:
            raise self.error(f"{where}: {count:,} items of {stride} bytes, past the limit of "
                             f"{MAX_FILE_KEYS * 12:,} bytes a view may decode to")
        if mode not in _MESHOPT_MODES or filter_ not in _MESHOPT_FILTERS:
            raise self.error(f"{where}: mode {_shown(mode)} / filter {_shown(filter_)}; expected "
                             f"a mode of {', '.join(_MESHOPT_MODES)} and a filter of "
                             f"{', '.join(_MESHOPT_FILTERS)}")
        meshopt = require("meshoptimizer", "reading glTF buffers compressed by "
                          "EXT_meshopt_compression (gltfpack)")
        encoded = source[start: start + length]
        try:
            if mode == "ATTRIBUTES":
                raw = meshopt.decode_vertex_buffer(count, stride, encoded).reshape(-1)
                raw = raw.view(np.uint8)
            else:
                decode = (meshopt.decode_index_buffer if mode == "TRIANGLES"
                          else meshopt.decode_index_sequence)
                # written as ``stride``-byte indices into the start of a uint32 array
                raw = decode(count, stride, encoded).view(np.uint8)[: count * stride]
            if filter_ != "NONE":
                raw = getattr(meshopt, _MESHOPT_FILTERS[filter_])(raw, count, stride)
        except (ValueError, RuntimeError) as exc:
            raise self.error(f"{where}: cannot be decoded ({exc})") from None
        self._decoded[view_index] = raw.tobytes()
        return self._decoded[view_index]

    def _view(self, view_index: Any, offset: int, dtype: np.dtype, count: int, width: int,
              where: str) -> np.ndarray:
        view = self.item("bufferViews", view_index, where)
        name = f"bufferView {view_index}"
        extensions = view.get("extensions")
        compressed = (extensions.get("EXT_meshopt_compression")
                      if isinstance(extensions, dict) else None)
        if compressed is not None:
            data, view_offset = self._meshopt(view_index, compressed, name), 0
        else:
            data = self.buffer(view.get("buffer"), name)
            view_offset = self.count(view, "byteOffset", name, 0)
        view_length = self.count(view, "byteLength", name, minimum=1)
        item = dtype.itemsize * width
        stride = self.count(view, "byteStride", name, item, minimum=item)
        start = view_offset + offset
        end = start + stride * (count - 1) + item if count else start
        if end > view_offset + view_length or end > len(data):
            raise self.error(f"{where}: {count} items of {item} bytes from byte {offset} run "
                             f"past the end of {name} ({view_length} bytes at {view_offset} "
                             f"in a buffer of {len(data)})")
        return np.ndarray((count, width), dtype, buffer=data, offset=start,
                          strides=(stride, dtype.itemsize)).copy()

    def accessor(self, index: Any, where: str) -> np.ndarray:
        """An accessor's data as float64 (count, width), normalized integers scaled."""
        spec = self.item("accessors", index, where)
        where = f"accessor {index}"
        kind = spec.get("componentType")
        shape = spec.get("type")
        if (type(kind) is not int or kind not in COMPONENT_TYPES
                or not isinstance(shape, str) or shape not in _WIDTHS):
            raise self.error(f"{where}: componentType {_shown(kind)} / type "
                             f"{_shown(shape)} is not one glTF defines")
        code, divisor = COMPONENT_TYPES[kind]
        dtype, width = np.dtype(code), _WIDTHS[shape]
        count = self.count(spec, "count", where, minimum=1)
        if count * width > MAX_FILE_KEYS * 3:
            raise self.error(f"{where}: {count:,} items of {width}, past the limit of "
                             f"{MAX_FILE_KEYS * 3:,} values an accessor may hold")
        if "bufferView" in spec:
            values = self._view(spec["bufferView"], self.count(spec, "byteOffset", where, 0),
                                dtype, count, width, where)
        else:
            values = np.zeros((count, width), dtype)
        if "sparse" in spec:
            self._sparse(self.member(spec, "sparse", dict, where), values, dtype, where)
        result = values.astype(np.float64)
        if spec.get("normalized") is True and divisor:
            result = np.maximum(result / divisor, -1.0)
        bad = np.flatnonzero(~np.isfinite(result.reshape(-1)))
        if bad.size:
            raise self.error(f"{where}: item {bad[0] // width} is not a finite number "
                             f"({result.reshape(-1)[bad[0]]})")
        return result

    def _sparse(self, sparse: dict[str, Any], values: np.ndarray, dtype: np.dtype,
                where: str) -> None:
        """Substitute an accessor's sparse values into ``values`` (spec 3.6.2.3)."""
        where = f"{where} sparse"
        count = self.count(sparse, "count", where, minimum=1)
        if count > values.shape[0]:
            raise self.error(f"{where}: count {count} is past the accessor's "
                             f"{values.shape[0]} items")
        indices = self.member(sparse, "indices", dict, where)
        kind = indices.get("componentType")
        if type(kind) is not int or kind not in _INDEX_TYPES:
            raise self.error(f"{where} indices: componentType {_shown(kind)}; "
                             f"expected one of {', '.join(map(str, _INDEX_TYPES))}")
        at = self._view(indices.get("bufferView"), self.count(indices, "byteOffset", where, 0),
                        np.dtype(COMPONENT_TYPES[kind][0]), count, 1,
                        f"{where} indices")[:, 0]
        if at.max() >= values.shape[0]:
            raise self.error(f"{where}: index {at.max()} is past count {values.shape[0]}")
        substitutes = self.member(sparse, "values", dict, where)
        values[at] = self._view(substitutes.get("bufferView"),
                                self.count(substitutes, "byteOffset", where, 0), dtype, count,
                                values.shape[1], f"{where} values")


def _named(names: object, count: int) -> bool:
    """Whether ``names`` gives a name to each of ``count`` targets: that many non-empty strings."""
    return (isinstance(names, list) and len(names) == count
            and all(isinstance(n, str) and n for n in names))


def _usable(names: object, count: int) -> bool:
    return _named(names, count) and len(set(names)) == count


def _accessor_names(doc: GltfDocument, targets: list[Any]) -> list[Any]:
    """Each morph target's name from its accessors (POSITION's first), None where unnamed."""
    accessors = doc.items("accessors")
    names = []
    for target in targets:
        attributes = target if isinstance(target, dict) else {}
        order = sorted(attributes, key=lambda a: a != "POSITION")
        found = [accessors[attributes[a]].get("name") for a in order
                 if isinstance(attributes[a], int) and 0 <= attributes[a] < len(accessors)
                 and isinstance(accessors[attributes[a]], dict)]
        names.append(next((n for n in found if n), None))
    return names


def _extras_names(owner: dict[str, Any]) -> Any:
    extras = owner.get("extras")
    return extras.get("targetNames") if isinstance(extras, dict) else None


def mesh_target_names(doc: GltfDocument, mesh_index: Any, where: str
                      ) -> tuple[list[str], bool]:
    """A mesh's morph-target names from where exporters put them: ``mesh.extras
    .targetNames``, the targets' accessor names, ``primitive.extras.targetNames``, in that
    order; ``target<i>`` when none names every target once. Also whether some place gave
    a name for each target but one name twice (which a head refuses)."""
    mesh = doc.item("meshes", mesh_index, where)
    name = f"mesh {mesh_index}"
    primitives = doc.member(mesh, "primitives", list, name, [{}]) or [{}]
    primitive = primitives[0]
    if not isinstance(primitive, dict):
        raise doc.error(f"{name}: primitive 0 is not an object")
    targets = doc.member(primitive, "targets", list, f"{name} primitive 0", [])
    count = len(targets) if targets else len(doc.member(mesh, "weights", list, name, []))
    if count > MAX_TARGETS:
        raise doc.error(f"{name}: {count:,} morph targets, past the limit of {MAX_TARGETS:,}")
    candidates = (_extras_names(mesh), _accessor_names(doc, targets),
                  _extras_names(primitive))
    names = next((c for c in candidates if _usable(c, count)),
                 [f"target{i}" for i in range(count)])
    repeated = any(_named(c, count) and len(set(c)) < count for c in candidates)
    return [str(n) for n in names], repeated


def _target_names(doc: GltfDocument, node_index: Any, where: str) -> tuple[str, list[str]]:
    """The node's name and its mesh's morph-target names (:func:`mesh_target_names`)."""
    node = doc.item("nodes", node_index, where)
    if "mesh" not in node:
        raise doc.error(f"{where}: node {node_index} animates weights but has no mesh")
    names, _ = mesh_target_names(doc, node["mesh"], f"node {node_index}")
    node_name = node.get("name")
    return (node_name if isinstance(node_name, str) else f"node{node_index}", names)


def _choose(doc: GltfDocument, animations: list[Any], animation: int | str | None) -> int:
    """The index of the animation named or indexed (the first when None)."""
    if animation is None:
        return 0
    named = [i for i, a in enumerate(animations)
             if isinstance(a, dict) and a.get("name") == animation]
    if named:
        return named[0]
    text = str(animation).strip()
    if text.isdecimal() and len(text) < 10 and int(text) < len(animations):
        return int(text)
    listed = ", ".join(f"#{i} {a.get('name', '(unnamed)') if isinstance(a, dict) else '?'!r}"
                       for i, a in enumerate(animations))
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
    doc = GltfDocument(data, str(source), load_uri)
    animations = doc.items("animations")
    if not animations:
        raise doc.error("holds no animations")
    chosen = _choose(doc, animations, animation)
    spec = doc.item("animations", chosen, "animation")
    title = spec.get("name", chosen)
    label = f"{doc.source}: animation {title!r}"
    where = f"animation {chosen}"
    channels = doc.member(spec, "channels", list, where, [])
    samplers = doc.member(spec, "samplers", list, where, [])
    found: list[tuple[str, str, Curve]] = []
    nodes_seen: set[int] = set()
    keys = 0
    for c, channel in enumerate(channels):
        if not isinstance(channel, dict):
            raise doc.error(f"{where}: channel {c} is not an object")
        target = doc.member(channel, "target", dict, f"channel {c}")
        if target.get("path") != "weights":
            continue
        node_index = target.get("node")
        node_name, names = _target_names(doc, node_index, f"channel {c}")
        if node_index in nodes_seen:
            raise doc.error(f"channel {c}: node {node_index}'s weights are animated twice")
        nodes_seen.add(node_index)
        sampler_index = channel.get("sampler")
        if (isinstance(sampler_index, bool) or not isinstance(sampler_index, int)
                or not 0 <= sampler_index < len(samplers)
                or not isinstance(samplers[sampler_index], dict)):
            raise doc.error(f"channel {c}: sampler {_shown(sampler_index)} does not "
                            "exist")
        sampler = samplers[sampler_index]
        mode = sampler.get("interpolation", "LINEAR")
        if mode not in INTERPOLATIONS:
            raise doc.error(f"sampler {sampler_index}: unknown interpolation "
                            f"{_shown(mode)}; expected one of {', '.join(INTERPOLATIONS)}")
        times = doc.accessor(sampler.get("input"), f"sampler {sampler_index} input")
        if times.shape[1] != 1 or times.shape[0] > MAX_KEYS:
            raise doc.error(f"sampler {sampler_index} input: {times.shape[0]:,} times of "
                            f"{times.shape[1]} values; expected one value per key and at "
                            f"most {MAX_KEYS:,} keys")
        keys += times.shape[0] * len(names)
        if keys > MAX_FILE_KEYS:
            raise doc.error(f"channel {c}: more than {MAX_FILE_KEYS:,} keys in all, past the "
                            "limit a file may hold")
        output = doc.accessor(sampler.get("output"), f"sampler {sampler_index} output")
        curves = _curves_of(times[:, 0], output, mode, names,
                            f"{label} sampler {sampler_index}")
        found += [(node_name, name, curve) for name, curve in curves.items()]
    if not found:
        raise doc.error(f"animation {title!r} animates no morph weights")
    names = [name for _, name, _ in found]
    return {name if names.count(name) == 1 else f"{node}.{name}": curve
            for node, name, curve in found}
