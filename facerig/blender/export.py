"""``facerig blender``: a rig as a folder Blender opens: the base's maps as they are, the
layers' maps and masks as few textures (:mod:`facerig.blender.textures`), the head and the
take where given, and the script (:mod:`facerig.blender.inside`) with the rig baked into
it as JSON; a .blend made by running that script in Blender, when asked.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from facerig.blender.drivers import SCALE, rig_drivers
from facerig.blender.material import group_program
from facerig.blender.nodes import Inexpressible, Program, Value, translate
from facerig.blender.textures import Texture, pack_textures
from facerig.curves.curve import Curve
from facerig.curves.names import apple_raw_name, livelink_name
from facerig.errors import FacerigError, InputError, MissingBackend
from facerig.heads.names import match_shapes
from facerig.io.files import atomic_target, ensure_folder, read_bytes, staged, unstaged, write_text
from facerig.io.images import write_image
from facerig.maps.blend import METHODS
from facerig.rig.schema import Rig

__all__ = ["BlenderExport", "READABLE", "HEADS", "inexpressible_methods", "spellings",
           "plan_blender", "script_text", "find_blender", "write_blender"]

#: The image files Blender reads, by suffix.
READABLE = (".png", ".tif", ".tiff", ".exr", ".tga", ".jpg", ".jpeg", ".bmp", ".hdr", ".webp")
#: The head files Blender imports with their shapes: glTF.
HEADS = (".glb", ".gltf")


def inexpressible_methods() -> dict[str, str]:
    """Each blend method the node graph cannot build, with why."""
    found = {}
    b, a = Value("b", 3), Value("a", 3)
    for name, method in METHODS.items():
        if method.shader is None:
            found[name] = "it has no shader form"
            continue
        try:
            translate(method.shader, Program(), {"b": b, "a": a})
        except Inexpressible as exc:
            found[name] = str(exc)
    return found


def spellings(name: str) -> list[str]:
    """The shape key names (lower case) that stand for input ``name``."""
    return list(dict.fromkeys(s.lower() for s in (name, livelink_name(name),
                                                  apple_raw_name(name))))


@dataclass
class BlenderExport:
    """What the folder holds: the script's JSON, each file copied in (source, name) and
    each texture made (:mod:`facerig.blender.textures`)."""

    rig: Rig
    payload: dict
    copies: list[tuple[Path, str]] = field(default_factory=list)
    made: list[Texture] = field(default_factory=list)

    @property
    def script_name(self) -> str:
        return f"facerig_{self.rig.name}.py"


def _take(rig: Rig, curves: Mapping[str, Curve], source: str, fps: float, shapes: list[str],
          inputs: dict[str, dict]) -> dict:
    """The take's keys: every head shape's weight per frame, then each rig input the head
    has no shape for, on the clock :func:`facerig.rig.weights.rig_weights` samples."""
    from facerig.heads.frames import shape_weights
    from facerig.rig.weights import curve_frames

    frames = curve_frames(curves, fps, source=source)
    table = shape_weights(shapes, curves, fps, frames, rig=rig, source=source)
    keys = {shape: {"spellings": [shape.lower()], "values": table.weights[:, s].tolist()}
            for s, shape in enumerate(shapes)}
    for name, curve in curves.items():
        key = rig.canonical(name)
        if key in inputs and not any(shape.lower() in inputs[key]["spellings"]
                                     for shape in shapes):
            values = np.asarray(curve.evaluate(frames / fps), np.float64)
            keys[key] = {"spellings": inputs[key]["spellings"], "values": values.tolist()}
    return {"fps": fps, "start": int(frames[0]), "keys": keys}


def plan_blender(rig: Rig, *, head: str | os.PathLike | None = None,
                 take: Mapping[str, Curve] | None = None, source: str = "the take",
                 fps: float = 24.0) -> BlenderExport:
    """Everything the folder will hold for ``rig``, its maps checked, nothing written;
    ``take`` the curves (read from ``source``) to key at ``fps``."""
    from facerig.engine import LayerStack

    if rig.tiles:
        raise InputError(f"{rig.path}: its maps are UDIM tiles ({', '.join(map(str, rig.tiles))});"
                         f" the Blender export reads one map per channel")
    missing = inexpressible_methods()
    if rig.method in missing:
        raise InputError(f"{rig.path}: blend method {rig.method!r} has no node graph "
                         f"({missing[rig.method]}); methods with one: "
                         f"{', '.join(m for m in METHODS if m not in missing)}")
    LayerStack.from_rig(rig)  # every map read and checked, as bake reads them
    for kind, asset in rig.base.items():
        if asset.path.suffix.lower() not in READABLE:
            raise InputError(f"{asset.path}: the base {kind} map is a {asset.path.suffix} "
                             f"file, which Blender does not read; write it as one of "
                             f"{', '.join(READABLE)}")
    packed = pack_textures(rig)
    program = group_program(packed.plan)
    shapes: list[str] = []
    copies = [(t.source, t.file) for t in packed.textures if t.source is not None]
    if head is not None:
        from facerig.heads import load_head

        head = Path(head)
        if head.suffix.lower() not in HEADS:
            raise InputError(f"{head}: Blender imports a head's shapes from glTF "
                             f"({', '.join(HEADS)}), not {head.suffix or 'a folder'}")
        shapes = list(load_head(head).shapes.names)
        copies.append((head, f"maps/{head.name}"))  # beside the maps its textures may name
    inputs = {name: {"range": list(rig.input_range(name)), "spellings": spellings(name)}
              for name in rig.inputs}
    match = match_shapes(shapes, rig.inputs, overridden=rig.shapes, custom=rig.custom_inputs)
    for shape, driver in zip(match.shapes, match.drivers):
        if driver is not None:
            inputs[driver]["spellings"].insert(0, shape.lower())
    payload = {
        "rig": rig.name, "method": rig.method,
        "images": [{"file": t.file, "data": t.data} for t in packed.textures],
        "layers": [layer.name for layer in rig.layers],
        "program": program, "inputs": inputs,
        "drivers": [{"name": d.name, "expression": d.expression, "variables": d.variables}
                    for d in rig_drivers(rig)],
        "driver_scale": SCALE,
        "head": copies[-1][1] if head is not None else None,
        "take": None if take is None else _take(rig, take, source, fps, shapes, inputs),
        "inexpressible": missing,
    }
    return BlenderExport(rig, payload, copies, [t for t in packed.textures if t.pixels is not None])


def script_text(export: BlenderExport) -> str:
    """The Blender script with the rig filled in."""
    from importlib.resources import files

    template = files("facerig.blender").joinpath("inside.py").read_text(encoding="utf-8")
    filled = f"RIG = json.loads({json.dumps(json.dumps(export.payload, separators=(',', ':')))})"
    return template.replace("RIG = None  # filled in by facerig blender", filled, 1)


def find_blender(given: str | None = None) -> list[str]:
    """The command that runs a script in Blender: ``given``, else $FACERIG_BLENDER, else
    ``blender`` on the PATH, else the Python of a ``.venv-blender`` beside the running
    venv (where ``./run.sh setup-blender`` puts bpy); a Python with the bpy module runs
    the script itself."""
    beside = Path(sys.prefix).parent / ".venv-blender" / "bin" / "python"
    path = (given or os.environ.get("FACERIG_BLENDER") or shutil.which("blender")
            or (str(beside) if beside.is_file() else None))
    hint = ("./run.sh setup-blender, or pip install bpy==5.0.1 in a venv of its own "
            "(numpy<2) and give --blender its python")
    if not path:
        raise MissingBackend("facerig blender --blend", "bpy",
                             f"no blender on the PATH and no {beside}", hint=hint)
    if shutil.which(path) is None:
        raise MissingBackend("facerig blender --blend", "bpy",
                             f"{path} (--blender or $FACERIG_BLENDER) is not a program", hint=hint)
    if "python" in Path(path).name:
        return [path]
    return [path, "--background", "--factory-startup", "--python"]


def write_blender(export: BlenderExport, folder: str | os.PathLike, *, blend: bool = False,
                  blender: str | None = None, mkdir: bool = False) -> list[Path]:
    """Write the folder: maps, head, the script, landing together; then, with ``blend``,
    the .blend that Blender makes by running the script (where Blender fails, the folder
    stays without it). Returns the files written."""
    folder = Path(folder)
    if not folder.is_dir() and not mkdir:
        raise InputError(f"{folder}: output folder does not exist (give --mkdir to make it)")
    command = find_blender(blender) if blend else None
    written = []
    with unstaged(), staged():  # the folder lands whole before Blender reads it
        ensure_folder(folder / "maps")
        for source, name in export.copies:
            with atomic_target(folder / name) as tmp:
                tmp.write_bytes(read_bytes(source, "map"))
            written.append(folder / name)
        for texture in export.made:
            written.append(write_image(folder / texture.file, texture.pixels, bits=16,
                                       colorspace="Raw" if texture.data else "sRGB"))
        written.append(write_text(folder / export.script_name, script_text(export)))
    if command is not None:
        target = folder / f"{export.rig.name}.blend"
        with atomic_target(target) as tmp:
            tmp.unlink()  # Blender keeps a file it writes over as .blend1
            run = subprocess.run([*command, str(folder / export.script_name), "--", "--empty",
                                  "--save", str(tmp)], capture_output=True, text=True)
            if run.returncode != 0 or not tmp.is_file():
                tail = (run.stderr or run.stdout).strip().splitlines()[-3:]
                raise FacerigError(f"Blender ({command[0]}) failed writing {target}: "
                                   f"{' | '.join(tail) or f'exit {run.returncode}'}")
        written.append(target)
    return written
