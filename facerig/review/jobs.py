"""The review verbs from files: read and check every input, then render.

``facerig turntable`` and ``facerig review`` each call one function here; every input (mesh,
rig and its maps, curves, frame range, methods, environment, output template) is read and
checked before the first frame is drawn, so bad input leaves no output behind.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from facerig.errors import InputError
from facerig.maps.blend import resolve
from facerig.review.environment import load_environment
from facerig.review.lights import STUDIO, LightRig, environment_rig
from facerig.review.meshes import load_mesh
from facerig.review.page import COMPARED_METHODS, Review, write_review
from facerig.review.turntable import Turntable, check_output, pick_frames, render_turntable

__all__ = ["DEFAULT_COUNT", "run_turntable", "run_review"]

#: Turntable frames when neither a count nor a frame range is given: one turn in 2 s at 24 fps.
DEFAULT_COUNT = 48

Path_ = str | os.PathLike


def _stack_and_table(rig_path: Path_, curves_path: Path_, frames: str | None,
                     count: int | None, fps: float):
    from facerig.curves.timing import parse_frame_range
    from facerig.engine import LayerStack
    from facerig.rig import load_rig
    from facerig.rig.weights import curve_frames, load_curves, rig_weights

    source = str(curves_path)
    rig = load_rig(rig_path)
    curves = load_curves(curves_path, fps)
    span = parse_frame_range(frames) if frames else curve_frames(curves, fps, source=source)
    table = rig_weights(rig, curves, fps, frames=pick_frames(span, count), source=source)
    channels = ("normal", "albedo") if "albedo" in rig.base else ("normal",)
    return LayerStack.from_rig(rig, channels=channels), table


def _fixed_maps(paths: Sequence[Path_], convention: str) -> tuple[np.ndarray, np.ndarray | None]:
    from facerig.io.images import read_image
    from facerig.io.mapfiles import read_normals
    from facerig.maps.colour import srgb_to_linear

    if not 1 <= len(paths) <= 2:
        raise InputError(f"--maps takes a normal map and optionally an albedo, not {len(paths)} files")
    normal = read_normals(paths[0], convention=convention)
    albedo = None
    if len(paths) == 2:
        albedo = srgb_to_linear(read_image(paths[1])[..., :3])  # decoded once, here
        if albedo.shape[:2] != normal.shape[:2]:
            # different sizes are fine on the GPU, but usually a wrong pair of files
            raise InputError(f"{paths[1]}: is {albedo.shape[1]}x{albedo.shape[0]} but the "
                             f"normal map {paths[0]} is {normal.shape[1]}x{normal.shape[0]}")
    return normal, albedo


def _lights(environment: Path_ | None, rotate: float, fixed_to: str) -> LightRig:
    """The studio rig, or the environment file's light alone, fixed to ``fixed_to``."""
    if not np.isfinite(rotate):
        raise InputError(f"--env-rotate {rotate}: expected a finite number of degrees")
    if environment is None:
        if rotate:
            raise InputError("--env-rotate turns an environment: give one with --env FILE")
        return replace(STUDIO, fixed_to=fixed_to)
    return environment_rig(load_environment(environment, rotate=rotate), fixed_to=fixed_to)


def run_turntable(
    output: Path_,
    *,
    mesh: Path_ | None = None,
    rig: Path_ | None = None,
    curves: Path_ | None = None,
    frames: str | None = None,
    maps: Sequence[Path_] = (),
    convention: str = "gl",
    count: int | None = None,
    fps: float = 24.0,
    methods: Sequence[str] = (),
    split: bool = False,
    environment: Path_ | None = None,
    environment_rotate: float = 0.0,
    lights_fixed_to: str = "camera",
    **options: Any,
) -> Turntable:
    """A turntable of a rig driven by curves (``count`` frames spread over ``frames`` or
    the curves' span), or of fixed ``maps`` (normal, optional albedo) over ``count`` frames,
    under the studio lights or a lat-long HDR ``environment`` turned ``environment_rotate``
    degrees about +Y, fixed to the camera or the head. ``options`` (turn, size, frame, view,
    progress) are :func:`render_turntable`'s."""
    check_output(output)
    options["lights"] = _lights(environment, environment_rotate, lights_fixed_to)
    if bool(maps) == bool(rig or curves):
        raise InputError("give --rig and --curves, or --maps NORMAL [ALBEDO], not both")
    if (rig is None) != (curves is None):
        raise InputError("--rig and --curves go together")
    if maps and (methods or split):
        raise InputError("--compare and --split need a rig: fixed maps have no layers")
    methods = [resolve(name) for name in methods]
    surface = load_mesh(mesh)
    if maps:
        normal, albedo = _fixed_maps(maps, convention)
        return render_turntable(output, mesh=surface, normal=normal, albedo=albedo,
                                count=DEFAULT_COUNT if count is None else count, fps=fps,
                                **options)
    if count is None and not frames:
        count = DEFAULT_COUNT
    stack, table = _stack_and_table(rig, curves, frames, count, fps)
    return render_turntable(output, mesh=surface, stack=stack, table=table, methods=methods,
                            split=split, fps=fps, **options)


def run_review(
    folder: Path_,
    *,
    rig: Path_,
    curves: Path_,
    mesh: Path_ | None = None,
    frames: str | None = None,
    count: int = DEFAULT_COUNT,
    size: int = 512,
    frame: str = "face",
    methods: Sequence[str] = COMPARED_METHODS,
    bake_frame: int | None = None,
    fps: float = 24.0,
    swing: float | None = None,
    environment: Path_ | None = None,
    environment_rotate: float = 0.0,
    lights_fixed_to: str = "camera",
    progress: Callable[[str], None] | None = None,
) -> Review:
    """The review page of a take (every frame of ``frames``, or the curves' span) in
    ``folder``, lit as :func:`run_turntable` lights it."""
    lights = _lights(environment, environment_rotate, lights_fixed_to)
    methods = [resolve(name) for name in methods]
    surface = load_mesh(mesh)
    stack, table = _stack_and_table(rig, curves, frames, None, fps)
    return write_review(folder, rig=stack.rig, table=table, take=str(curves), stack=stack,
                          mesh=surface, count=count, size=size, frame=frame, methods=methods,
                          bake_frame=bake_frame, fps=fps, swing=swing, lights=lights,
                          progress=progress)

