"""The review verbs from files: read and check every input, then render.

``facerig turntable`` and ``facerig review`` each call one function here; every input (head,
rig and its maps, curves, frame range, methods, environment, output template) is read and
checked before the first frame is drawn, so bad input leaves no output behind. A head with
shapes moves with the take unless ``static``; one that cannot move says why, once. With no
head given, a rig that names the head it is made for (``head:``) is drawn on it.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from facerig.errors import InputError
from facerig.heads import load_head
from facerig.io.bundled import BUNDLED_HEAD, BUNDLED_HEAD_SHAPES
from facerig.maps.blend import resolve
from facerig.review.environment import load_environment
from facerig.review.frames import FixedSource, Shot, Take, TakeSource, pick_frames
from facerig.review.lights import STUDIO, LightRig, environment_rig
from facerig.review.motion import Motion, take_weights
from facerig.review.page import COMPARED_METHODS, Review, write_review
from facerig.review.turntable import Turntable, check_output, render_turntable
from facerig.rig.schema import Rig
from facerig.rig.weights import Weigh

__all__ = ["DEFAULT_COUNT", "Lighting", "HeadSpec", "run_turntable", "run_review"]

#: Turntable frames when neither a count nor a frame range is given: one turn in 2 s at 24 fps.
DEFAULT_COUNT = 48

Path_ = str | os.PathLike


@dataclass(frozen=True)
class Lighting:
    """The lights as the command line gives them: the studio rig, or a lat-long HDR
    ``environment`` file turned ``rotate`` degrees about +Y; fixed to the camera or the head."""

    environment: Path_ | None = None
    rotate: float = 0.0
    fixed_to: str = "camera"

    def rig(self) -> LightRig:
        """The studio rig, or the environment file's light alone, fixed to ``fixed_to``."""
        if not math.isfinite(self.rotate):
            raise InputError(f"--env-rotate {self.rotate}: expected a finite number of degrees")
        if self.environment is None:
            if self.rotate:
                raise InputError("--env-rotate turns an environment: give one with --env FILE")
            return replace(STUDIO, fixed_to=self.fixed_to)
        return environment_rig(load_environment(self.environment, rotate=self.rotate),
                               fixed_to=self.fixed_to)


@dataclass(frozen=True)
class HeadSpec:
    """The head as the command line gives it: a mesh file or an OBJ folder (when None, the
    rig's own head, :meth:`of_rig`, else the bundled head), held ``static`` or moving with
    the take, the rig's maps on ``face_materials`` (default: the face's)."""

    path: Path_ | None = None
    static: bool = False
    face_materials: Sequence[str] = ()

    def of_rig(self, rig: Rig) -> HeadSpec:
        """This head, or where none is given, the one ``rig`` is made for (its ``head``)."""
        if self.path is not None or rig.head is None:
            return self
        return replace(self, path=rig.head.path)

    def motion(self, take: Take | None, say: Callable[[str], None] | None = None) -> Motion:
        """The head's motion over ``take``'s frames (still without a take or when
        ``static``); why it cannot move goes to ``say``, once. The bundled head moves as
        its GLB (which holds its shapes) and holds still as its OBJ, as it always drew."""
        head, weights, notes = None, None, []
        if take is not None and take.curves is not None and not self.static:
            head = load_head(BUNDLED_HEAD_SHAPES if self.path is None else self.path)
            weights, notes = take_weights(head, take)
        if weights is None and (head is None or self.path is None):  # a given head: read once
            head = load_head(BUNDLED_HEAD if self.path is None else self.path)
        for note in notes if say is not None else ():
            say(f"note: {note}")
        return Motion(head, weights, face_materials=self.face_materials,
                      note="; ".join(notes) if weights is None else "")


def _take(rig_path: Path_, curves_path: Path_, frames: str | None, count: int | None,
          fps: float, weigh: Weigh | None) -> tuple[Rig, Take]:
    from facerig.curves.timing import parse_frame_range
    from facerig.rig import load_rig
    from facerig.rig.weights import curve_frames, load_curves, rig_weights

    source = str(curves_path)
    rig = load_rig(rig_path)
    curves = load_curves(curves_path, fps)
    span = parse_frame_range(frames) if frames else curve_frames(curves, fps, source=source)
    table = (weigh or rig_weights)(rig, curves, fps, frames=pick_frames(span, count),
                                   source=source)
    return rig, Take.from_rig(rig, table, source, fps, curves)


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


def run_turntable(
    output: Path_,
    *,
    head: HeadSpec = HeadSpec(),
    rig: Path_ | None = None,
    curves: Path_ | None = None,
    frames: str | None = None,
    maps: Sequence[Path_] = (),
    convention: str = "gl",
    count: int | None = None,
    fps: float = 24.0,
    methods: Sequence[str] = (),
    split: bool = False,
    shot: Shot = Shot(),
    lighting: Lighting = Lighting(),
    progress: bool = False,
    say: Callable[[str], None] | None = None,
    workers: int = 1,
    dask: str | None = None,
    weigh: Weigh | None = None,
) -> Turntable:
    """A turntable of a rig driven by curves (``count`` frames spread over ``frames`` or
    the curves' span; every blend method of ``methods`` side by side, or neutral beside
    the expression with ``split``), or of fixed ``maps`` (normal, optional albedo) over
    ``count`` frames; on ``head`` (or the rig's own), shot as ``shot`` says, lit as
    ``lighting`` says, drawn on ``workers`` processes or ``dask``
    (:func:`~facerig.review.turntable.frames_of`), a progress bar where ``progress``, notes
    to ``say``. Every input is read and checked
    before the first frame is drawn. ``weigh`` gives the layer weights (default: the rig's
    drivers, :func:`~facerig.rig.weights.rig_weights`)."""
    check_output(output)
    lights = lighting.rig()
    if bool(maps) == bool(rig or curves):
        raise InputError("give --rig and --curves, or --maps NORMAL [ALBEDO], not both")
    if (rig is None) != (curves is None):
        raise InputError("--rig and --curves go together")
    if maps and (methods or split):
        raise InputError("--compare and --split need a rig: fixed maps have no layers")
    methods = [resolve(name) for name in methods]
    take = None
    if maps:
        normal, albedo = _fixed_maps(maps, convention)
        source = FixedSource(normal, albedo, count=DEFAULT_COUNT if count is None else count)
    else:
        if count is None and not frames:
            count = DEFAULT_COUNT
        loaded, take = _take(rig, curves, frames, count, fps, weigh)
        head = head.of_rig(loaded)
        source = TakeSource(take, methods=methods, split=split)
    return render_turntable(output, source, mesh=head.motion(take, say), shot=shot,
                            lights=lights, fps=fps, progress=progress, workers=workers,
                            dask=dask)


def run_review(
    folder: Path_,
    *,
    rig: Path_,
    curves: Path_,
    head: HeadSpec = HeadSpec(),
    frames: str | None = None,
    count: int = DEFAULT_COUNT,
    methods: Sequence[str] = COMPARED_METHODS,
    bake_frame: int | None = None,
    fps: float = 24.0,
    shot: Shot = Shot(),
    lighting: Lighting = Lighting(),
    progress: bool = False,
    say: Callable[[str], None] | None = None,
    workers: int = 1,
    dask: str | None = None,
    weigh: Weigh | None = None,
) -> Review:
    """The review page of a take (every frame of ``frames``, or the curves' span) in
    ``folder``: ``count`` turntable frames on ``head`` (or the rig's own) shot as ``shot``
    says, lit and drawn as :func:`run_turntable` lights and draws them, weighed by
    ``weigh`` as it weighs."""
    lights = lighting.rig()
    methods = [resolve(name) for name in methods]
    loaded, take = _take(rig, curves, frames, None, fps, weigh)
    head = head.of_rig(loaded)
    return write_review(folder, take, mesh=head.motion(take, say), shot=shot, lights=lights,
                        count=count, methods=methods, bake_frame=bake_frame,
                        progress=progress, workers=workers, dask=dask)
