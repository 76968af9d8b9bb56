"""A deforming head as a sequence of mesh files, one per frame (``facerig deform``)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.heads.frames import ShapeTable
from facerig.heads.head import Head, deform
from facerig.heads.meshfiles import check_mesh_path, mesh_writer
from facerig.io.files import check_writable, ensure_folder
from facerig.io.sequences import SequencePath

__all__ = ["check_sequence", "check_deformable", "write_sequence"]


def check_sequence(sequence: SequencePath, *, mkdir: bool = False) -> None:
    """Refuse a frame template no mesh writer has, or whose folder takes no file, before
    anything is read; ``mkdir`` makes a missing folder (removed again if the verb fails)."""
    check_mesh_path(sequence.template)
    folder = sequence.path(0).parent
    if mkdir:
        ensure_folder(folder)
    elif not folder.is_dir():
        raise InputError(f"{sequence.template}: the output folder {folder} does not exist "
                         f"(--mkdir makes it)")
    check_writable(folder)


def check_deformable(head: Head) -> None:
    """Refuse a head without blendshapes where they are needed."""
    if not len(head.shapes):
        raise InputError(f"{head.source}: the head has no blendshapes to deform it by; give "
                         f"a folder of OBJ files (a neutral and one per shape) or a glTF "
                         f"file with morph targets")


def write_sequence(head: Head, table: ShapeTable, sequence: SequencePath, *,
                   progress: bool = False) -> list[Path]:
    """Write each frame of ``table`` as ``head`` deformed by that frame's weights."""
    check_deformable(head)
    if table.weights.shape[1] != len(head.shapes):
        raise InputError(f"{head.source}: {table.weights.shape[1]} shape weights a frame for "
                         f"{len(head.shapes)} shapes")
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(table.frames), unit="frame", desc="deform", file=sys.stderr,
                   dynamic_ncols=True)
    write = mesh_writer(sequence.template, head)
    written = []
    try:
        for frame, weights in zip(table.frames, table.weights):
            written.append(write(sequence.path(int(frame)), deform(head, np.asarray(weights))))
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return written
