"""The README's picture of heads that perform: the same frames of the bundled take, each
with the head held still (``--static``) beside the head moving with the take, on the
bundled head and, where it is given, on the ICT-FaceKit head (its ``FaceXModel`` folder).

The frames are where the take's jaw, smile and blinks peak; both heads wear the bundled
rig's maps (the ICT head's face UVs are not the bundled head's, so its wrinkles fall
elsewhere: the picture is about the motion).

    .venv/bin/python tools/make_performing_figure.py [--ict FaceXModel] [-o docs/performing.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from facerig.io.bundled import BUNDLED_RIG, BUNDLED_TAKE
from facerig.io.images import write_image
from facerig.review.contactsheet import labelled
from facerig.review.frames import Shot, Take, TakeSource
from facerig.review.jobs import HeadSpec
from facerig.review.sinks import Kept
from facerig.review.turntable import play
from facerig.rig import load_rig
from facerig.rig.weights import curve_frames, load_curves, rig_weights

FPS = 24.0
#: The channels whose peak frames the picture shows, each with the frame's caption.
PEAKS = (("JawOpen", "jaw open"), ("MouthSmileLeft", "smile"), ("EyeBlinkLeft", "blink"))


def peak_frames(curves) -> list[int]:
    """The take's frame where each channel of :data:`PEAKS` is highest."""
    span = curve_frames(curves, FPS)
    return [int(span[np.argmax(curves[name].evaluate(span / FPS))]) for name, _ in PEAKS]


def row(head: HeadSpec, take: Take, size: int, name: str) -> np.ndarray:
    """Each frame of ``take`` still beside moving, labelled."""
    shot = Shot(size=size, turn=0.0)
    renders = {}
    for static in (True, False):
        kept = Kept()
        spec = HeadSpec(head.path, static=static)
        play(TakeSource(take), [kept], mesh=spec.motion(take, print), shot=shot)
        renders[static] = kept.images
    panels = []
    for (_, caption), frame, still, moving in zip(PEAKS, take.table.frames, renders[True],
                                                   renders[False]):
        panels += [labelled(still, f"{name}, {caption} ({frame}): still"),
                   labelled(moving, f"{name}, {caption}: moving")]
    return np.concatenate(panels, axis=1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ict", type=Path, help="ICT-FaceKit's FaceXModel folder")
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/performing.png"))
    args = parser.parse_args()
    rig, curves = load_rig(BUNDLED_RIG), load_curves(BUNDLED_TAKE, FPS)
    frames = np.array(peak_frames(curves))
    take = Take.from_rig(rig, rig_weights(rig, curves, FPS, frames=frames), BUNDLED_TAKE.name,
                         FPS, curves)
    rows = [row(HeadSpec(), take, args.size, "bundled")]
    if args.ict is not None:
        rows.append(row(HeadSpec(args.ict), take, args.size, "ICT"))
    written = write_image(args.output, np.concatenate(rows, axis=0), bits=8, colorspace="sRGB")
    print(f"{written}: frames {', '.join(str(f) for f in frames)}, {len(rows)} heads")


if __name__ == "__main__":
    main()
