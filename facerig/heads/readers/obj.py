"""Wavefront OBJ heads: one mesh, or a folder of OBJ files sharing the neutral's topology
vertex for vertex (the ICT-FaceKit layout: ``generic_neutral_mesh.obj`` and one
``<shape>.obj`` per expression), each shape's file named for it.

Read with numpy, since a film head's set is dozens of files of tens of thousands of
vertices: ``v`` and ``vt`` records are parsed as blocks, and a shape's faces are compared
with the neutral's as text first (the common case, one file written after another by the
same exporter), as numbers only where the text differs. Polygons are triangulated as
fans from their first corner (OBJ polygons are convex, counter-clockwise seen from
outside), each ``usemtl`` material is kept, and a vertex is split into render vertices
where its corners take different UVs. Shape deltas are stored where they are not exactly 0.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from facerig.errors import InputError, located
from facerig.heads.head import Head, Shapes
from facerig.heads.limits import MAX_SHAPES, MAX_VERTICES, check_delta_budget
from facerig.heads.names import check_distinct
from facerig.io.files import read_bytes

__all__ = ["NEUTRAL_NAMES", "read_obj", "read_obj_folder"]

#: The neutral of a folder, by file name, where none is given.
NEUTRAL_NAMES = ("generic_neutral_mesh.obj", "neutral.obj")
_DEFAULT_MATERIAL = "default"
_PLURALS = {"vertex": "vertices", "UV": "UVs"}


@dataclass(frozen=True)
class _Polygons:
    """An OBJ's faces as written: each polygon's corners (vertex and UV indices, 0-based,
    UV -1 where none), the line it is on, and its material."""

    counts: np.ndarray  # P corners per polygon
    vertex: np.ndarray  # sum(counts) vertex indices
    uv: np.ndarray  # sum(counts) UV indices, -1 where the corner has none
    lines: np.ndarray  # P line numbers
    material: np.ndarray  # P material indices
    materials: tuple[str, ...]


def _is_record(line: bytes, kind: bytes) -> bool:
    return line[: len(kind) + 1] in (kind + b" ", kind + b"\t")


def _record_numbers(data: bytes, kind: bytes) -> list[int]:
    """The line number of each ``kind`` record (``v``, ``vt``), in order."""
    return [number for number, line in enumerate(data.split(b"\n"), 1)
            if _is_record(line, kind)]


def _record_lines(data: bytes, kind: bytes) -> list[bytes]:
    """Each ``kind`` record's line. The usual file writes each kind in one run of lines,
    taken as one block; any other is picked line by line."""
    marker = b"\n" + kind + b" "
    at_start = data.startswith(kind + b" ")
    first = 0 if at_start else data.find(marker) + 1
    if first == 0 and not at_start:
        return [line for line in data.split(b"\n") if _is_record(line, kind)]
    end = data.find(b"\n", data.rfind(marker) + 1)
    block = data[first: len(data) if end < 0 else end]
    if block.count(b"\n") != block.count(marker) or b"\n" + kind + b"\t" in data:
        return [line for line in data.split(b"\n") if _is_record(line, kind)]
    return block.split(b"\n")


def _is_number(text: bytes) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _bad_row(lines: list[bytes], width: int) -> int | None:
    """The first record line that is not at least ``width`` numbers after its kind."""
    for row, line in enumerate(lines):
        fields = line.split(b"#")[0].split()[1: width + 1]
        if len(fields) < width or not all(_is_number(f) for f in fields):
            return row
    return None


def _numbers(lines: list[bytes], width: int, data: bytes, kind: bytes, source: str,
             records: np.ndarray | None = None) -> np.ndarray:
    """The first ``width`` numbers of each record line, Nx``width`` float64 (extra ones,
    OBJ's w or a vertex colour, are left); a bad or short record is named by its line.
    ``records`` are the lines' record indices where they are not all the records."""
    if not lines:
        return np.zeros((0, width))
    try:
        return np.loadtxt(io.BytesIO(b"\n".join(lines)), dtype=np.float64,
                          usecols=range(1, width + 1), comments="#", ndmin=2)
    except ValueError:
        row = _bad_row(lines, width)
        line, text = None, ""
        if row is not None:
            record = row if records is None else int(records[row])
            line = _record_numbers(data, kind)[record]
            text = f" ({lines[row][:60].decode('utf-8', errors='replace')!r})"
        raise InputError(f"{located(source, line)}: a {kind.decode()} record that is not "
                         f"{width} numbers{text}") from None


def _check_finite(values: np.ndarray, data: bytes, kind: bytes, what: str, source: str,
                  records: np.ndarray | None = None) -> None:
    bad = np.flatnonzero(~np.isfinite(values).all(axis=1))
    if bad.size:
        record = int(bad[0] if records is None else records[bad[0]])
        shown = ", ".join(f"{value:g}" for value in values[bad[0]])
        raise InputError(f"{located(source, _record_numbers(data, kind)[record])}: the {what} "
                         f"of vertex {record} is not finite ({shown}; {bad.size} of "
                         f"{len(values)} are not); a mesh's positions and UVs are finite "
                         f"numbers")


def _corner_numbers(texts: list[bytes]) -> tuple[np.ndarray, np.ndarray]:
    """Each corner's vertex and UV number as written (UV 0: none), from the face lines'
    text after ``f``: all at once where every corner has one form (``v/vt``, ``v/vt/vn``,
    ``v``, ``v//vn``), else corner by corner."""
    joined = b" ".join(texts)
    tokens = joined.split()
    if tokens and b"#" not in joined:
        slashes, double = tokens[0].count(b"/"), b"//" in tokens[0]
        if (joined.count(b"/") == slashes * len(tokens)
                and joined.count(b"//") == (len(tokens) if double else 0)):
            values = np.array(joined.replace(b"/", b" ").split(), dtype=np.int64)
            if values.size == len(tokens) * (slashes + 1 - double):
                values = values.reshape(len(tokens), -1)
                uv = values[:, 1] if slashes and not double else np.zeros(len(tokens), np.int64)
                return values[:, 0], uv
    vertex, uv = [], []
    for text in texts:
        for corner in text.split(b"#")[0].split():
            parts = corner.split(b"/")
            vertex.append(int(parts[0]))
            uv.append(int(parts[1]) if len(parts) > 1 and parts[1] else 0)
    return np.array(vertex, np.int64), np.array(uv, np.int64)


def _resolve(numbers: np.ndarray, seen: np.ndarray, count: int, face_lines: np.ndarray,
             corner_face: np.ndarray, what: str, source: str, optional: bool = False
             ) -> np.ndarray:
    """OBJ's 1-based indices (negative: back from the ``seen`` records written before the
    face) as 0-based ones, each within ``count``; -1 where ``optional`` and absent."""
    index = np.where(numbers > 0, numbers - 1, seen + numbers)
    absent = (numbers == 0) if optional else np.zeros(len(numbers), bool)
    bad = np.flatnonzero(~absent & ((index < 0) | (index >= count)))
    if bad.size:
        corner = bad[0]
        raise InputError(f"{located(source, face_lines[corner_face[corner]])}: {what} index "
                         f"{numbers[corner]} is past the {count:,} {_PLURALS[what]} the file "
                         f"has")
    return np.where(absent, -1, index)


def _polygons(data: bytes, vertex_count: int, uv_count: int, source: str) -> _Polygons:
    """The faces and materials of an OBJ file, in file order."""
    texts: list[bytes] = []
    lines: list[int] = []
    seen: list[tuple[int, int]] = []
    material: list[int] = []
    materials: dict[str, int] = {}
    current, vertices, uvs = -1, 0, 0
    for number, line in enumerate(data.split(b"\n"), 1):
        head = line[:2]
        if head in (b"v ", b"v\t"):
            vertices += 1
        elif head == b"vt":
            uvs += 1
        elif head in (b"f ", b"f\t"):
            if current < 0:
                current = materials.setdefault(_DEFAULT_MATERIAL, len(materials))
            texts.append(line[2:])
            lines.append(number)
            seen.append((vertices, uvs))
            material.append(current)
        elif head == b"us" and line.startswith(b"usemtl"):
            name = line[6:].strip().decode("utf-8", errors="replace") or _DEFAULT_MATERIAL
            current = materials.setdefault(name, len(materials))
    if not texts:
        raise InputError(f"{source}: holds no faces")
    face_lines = np.array(lines, np.int64)
    counts = np.array([len(text.split(b"#")[0].split()) for text in texts], np.int64)
    short = np.flatnonzero(counts < 3)
    if short.size:
        raise InputError(f"{located(source, face_lines[short[0]])}: a face of "
                         f"{counts[short[0]]} corners; a face has at least 3")
    try:
        vertex, uv = _corner_numbers(texts)
    except ValueError as exc:
        raise InputError(f"{source}: a face corner that is not whole numbers ({exc})") from None
    corner_face = np.repeat(np.arange(len(counts)), counts)
    written = np.array(seen, np.int64)[corner_face]
    return _Polygons(
        counts,
        _resolve(vertex, written[:, 0], vertex_count, face_lines, corner_face, "vertex", source),
        _resolve(uv, written[:, 1], uv_count, face_lines, corner_face, "UV", source, True),
        face_lines, np.array(material, np.int32), tuple(materials))


def _triangles(polygons: _Polygons) -> tuple[np.ndarray, np.ndarray]:
    """Fan triangles as corner indices (Tx3 into the corner arrays) and each one's polygon."""
    first = np.concatenate([[0], np.cumsum(polygons.counts)[:-1]])
    per = polygons.counts - 2
    polygon = np.repeat(np.arange(len(per)), per)
    step = np.arange(per.sum()) - np.repeat(np.cumsum(per) - per, per)
    base = first[polygon]
    return np.column_stack([base, base + step + 1, base + step + 2]), polygon


def _size_checked(values: np.ndarray, source: str) -> np.ndarray:
    if len(values) > MAX_VERTICES:
        raise InputError(f"{source}: {len(values):,} vertices, past the limit of "
                         f"{MAX_VERTICES:,} a head may have")
    return values


def _face_section(data: bytes) -> bytes:
    """The text from the first face line on: equal in two files, equal faces."""
    at = 0 if data.startswith(b"f ") else data.find(b"\nf ")
    return data[at:] if at >= 0 else b""


@dataclass(frozen=True)
class _Neutral:
    """What each shape of a folder is checked against: the neutral's file, its ``v``
    records as written, their values, and its faces."""

    path: Path
    data: bytes
    lines: np.ndarray
    positions: np.ndarray
    polygons: _Polygons


def _read_neutral(path: Path) -> tuple[Head, _Neutral]:
    source = str(path)
    data = read_bytes(path, "OBJ file")
    lines = _record_lines(data, b"v")
    positions = _size_checked(_numbers(lines, 3, data, b"v", source), source)
    if not len(positions):
        raise InputError(f"{source}: holds no vertices (v records)")
    uv = _numbers(_record_lines(data, b"vt"), 2, data, b"vt", source)
    _check_finite(positions, data, b"v", "position", source)
    _check_finite(uv, data, b"vt", "UV", source)
    polygons = _polygons(data, len(positions), len(uv), source)
    missing = np.flatnonzero(polygons.uv < 0)
    if missing.size:
        polygon = np.searchsorted(np.cumsum(polygons.counts), missing[0], side="right")
        raise InputError(f"{located(source, polygons.lines[polygon])}: a face corner without "
                         f"UV coordinates, so the normal and albedo maps cannot be placed on "
                         f"it; export the mesh with UVs (OBJ vt)")
    corners, polygon = _triangles(polygons)
    keys = polygons.vertex * len(uv) + polygons.uv
    unique, inverse = np.unique(keys, return_inverse=True)
    head = Head(
        positions=positions.astype(np.float32),
        faces=inverse.reshape(-1)[corners].astype(np.uint32),
        vertex_source=(unique // len(uv)).astype(np.int32),
        uv=uv[unique % len(uv)].astype(np.float32),
        face_material=polygons.material[polygon],
        materials=polygons.materials,
        shapes=Shapes.none(),
        source=source,
    )
    return head, _Neutral(path, data, np.array(lines), positions, polygons)


def read_obj(path: str | os.PathLike) -> Head:
    """One OBJ file as a head without shapes."""
    return _read_neutral(Path(path))[0]


def _check_faces(data: bytes, source: str, vertex_count: int, neutral: _Neutral) -> None:
    """Refuse a shape whose faces are not the neutral's, naming the first that differs."""
    if _face_section(data) == _face_section(neutral.data):
        return
    theirs = _polygons(data, vertex_count, len(_record_lines(data, b"vt")), source)
    ours = neutral.polygons
    if len(theirs.counts) != len(ours.counts):
        raise InputError(f"{source}: {len(theirs.counts):,} faces, where the neutral "
                         f"{neutral.path} has {len(ours.counts):,}; a shape has the "
                         f"neutral's faces")
    if not np.array_equal(theirs.counts, ours.counts):
        face = int(np.flatnonzero(theirs.counts != ours.counts)[0])
    elif not np.array_equal(theirs.vertex, ours.vertex):
        corner = np.flatnonzero(theirs.vertex != ours.vertex)[0]
        face = int(np.searchsorted(np.cumsum(ours.counts), corner, side="right"))
    else:
        return
    raise InputError(
        f"{located(source, theirs.lines[face])}: face {face + 1} joins other vertices than "
        f"face {face + 1} of the neutral ({located(neutral.path, ours.lines[face])}); a shape "
        f"has the neutral's faces")


def _shape_delta(path: Path, neutral: _Neutral) -> tuple[np.ndarray, np.ndarray]:
    """A shape file's moved vertices (int32) and their offsets from the neutral (Kx3
    float64), its topology checked. A record written as the neutral's is not moved, so
    only the others are parsed."""
    source = str(path)
    data = read_bytes(path, "OBJ file")
    lines = _record_lines(data, b"v")
    if len(lines) != len(neutral.positions):
        raise InputError(f"{source}: {len(lines):,} vertices, where the neutral "
                         f"{neutral.path} has {len(neutral.positions):,}; a shape has the "
                         f"neutral's vertices, one for one")
    _check_faces(data, source, len(lines), neutral)
    changed = np.flatnonzero(np.array(lines) != neutral.lines)
    values = _numbers([lines[i] for i in changed], 3, data, b"v", source, changed)
    _check_finite(values, data, b"v", "position", source, changed)
    delta = values - neutral.positions[changed]
    moved = np.any(delta != 0, axis=1)
    return changed[moved].astype(np.int32), delta[moved]


def _neutral_of(folder: Path, files: list[Path], neutral: str | None) -> Path:
    if neutral is not None:
        chosen = [f for f in files if f.name == neutral or f.stem == neutral]
        if not chosen:
            raise InputError(f"{folder}: no OBJ file {neutral!r} to be the neutral (it has "
                             f"{', '.join(f.name for f in files[:8])}"
                             f"{', ...' if len(files) > 8 else ''})")
        return chosen[0]
    for name in NEUTRAL_NAMES:
        if (folder / name) in files:
            return folder / name
    raise InputError(f"{folder}: none of its OBJ files is named {' or '.join(NEUTRAL_NAMES)}; "
                     f"say which file is the neutral")


def read_obj_folder(folder: str | os.PathLike, *, neutral: str | None = None) -> Head:
    """A folder of OBJ files: the neutral (``neutral``, a file name or stem; by default
    one of :data:`NEUTRAL_NAMES`) and one shape per other ``.obj``, named by its stem."""
    folder = Path(folder)
    files = sorted(p for p in folder.iterdir() if p.suffix.lower() == ".obj" and not p.is_dir())
    if not files:
        raise InputError(f"{folder}: a folder without OBJ files; a head folder holds the "
                         f"neutral and one OBJ per shape")
    neutral_path = _neutral_of(folder, files, neutral)
    shape_files = [f for f in files if f != neutral_path]
    if len(shape_files) > MAX_SHAPES:
        raise InputError(f"{folder}: {len(shape_files):,} shapes, past the limit of "
                         f"{MAX_SHAPES:,}")
    check_distinct([path.stem for path in shape_files], str(folder),
                   [path.name for path in shape_files])
    head, reference = _read_neutral(neutral_path)
    names, indices, deltas = [], [], []
    stored = 0
    for path in shape_files:
        moved, delta = _shape_delta(path, reference)
        stored = check_delta_budget(stored + len(moved), str(folder))
        names.append(path.stem)
        indices.append(moved)
        deltas.append(delta.astype(np.float32))
    return Head(head.positions, head.faces, head.vertex_source, head.uv, head.face_material,
                head.materials, Shapes(tuple(names), tuple(indices), tuple(deltas)),
                str(folder))
