"""Write the sample performances under configs/performances/ (deterministic).

One ten-second performance, neutral -> surprise -> frown -> smile -> squint -> disgust ->
neutral, three ways:

* ``demo.anim``: Maya keys on ``blendShape1`` at the expression beats (auto tangents;
  spline on the jaw and eyes), ARKit camelCase attributes, at 24 fps;
* ``demo.csv``: the same keys as a Live Link Face take in the layout the app writes today:
  count 61 (the 52 blendshapes and the 9 head and eye rotations, normalised -1..1),
  samples at the phone's 59.94 Hz against 60 fps timecode (so the sub-frame fraction
  creeps ``.001`` a row, ``10:00:00:00.000``, ``10:00:00:01.001``, ...), and a quarter
  second of lost tracking (``TIMECODE,0`` rows) in the squint's hold; plus what a
  capture adds: blinks, small jitter, gaze;
* ``demo_52.csv``: the same performance in the older 52-column form (count 52, no
  rotations, one sample per 60 fps frame);
* ``demo_facs.yaml``: keyframes of a similar performance in FACS action units.

Usage: ``python tools/make_performances.py [--out configs/performances]``
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from facerig.curves.readers.anim import write_anim
from facerig.curves.curve import Curve
from facerig.io.files import ensure_folder, write_text
from facerig.curves.readers.keyframes import format_keyframes
from facerig.curves.readers.livelink import BLENDSHAPE_COLUMNS, format_livelink
from facerig.curves.names import livelink_name

FPS_ANIM, FPS_TIMECODE, SECONDS = 24.0, 60.0, 10.0
SAMPLE_RATE = 60000 / 1001           # the phone's capture rate against 60 fps timecode
TAKE_START = 10 * 3600.0             # the take's timecode starts at 10:00:00:00
DROPOUT = (6.2, 6.45)                # seconds of lost tracking, inside the squint's hold
SEED = 20260314

# The expressions, as ARKit weights (only the shapes that move).
ARKIT_POSES: dict[str, dict[str, float]] = {
    "neutral": {},
    "surprise": {"browInnerUp": 0.9, "browOuterUpLeft": 0.85, "browOuterUpRight": 0.8,
                 "eyeWideLeft": 0.7, "eyeWideRight": 0.68, "jawOpen": 0.45,
                 "mouthFunnel": 0.15},
    "frown": {"browDownLeft": 0.85, "browDownRight": 0.8, "noseSneerLeft": 0.2,
              "noseSneerRight": 0.18, "mouthFrownLeft": 0.6, "mouthFrownRight": 0.55,
              "mouthPressLeft": 0.3, "mouthPressRight": 0.3, "eyeSquintLeft": 0.2,
              "eyeSquintRight": 0.2, "mouthShrugLower": 0.35},
    "smile": {"mouthSmileLeft": 0.85, "mouthSmileRight": 0.8, "cheekSquintLeft": 0.5,
              "cheekSquintRight": 0.45, "eyeSquintLeft": 0.35, "eyeSquintRight": 0.3,
              "mouthDimpleLeft": 0.2, "mouthDimpleRight": 0.2, "jawOpen": 0.1},
    "squint": {"eyeSquintLeft": 0.8, "eyeSquintRight": 0.75, "cheekSquintLeft": 0.4,
               "cheekSquintRight": 0.35, "browDownLeft": 0.25, "browDownRight": 0.25},
    "disgust": {"noseSneerLeft": 0.75, "noseSneerRight": 0.7, "mouthUpperUpLeft": 0.6,
                "mouthUpperUpRight": 0.55, "browDownLeft": 0.4, "browDownRight": 0.35,
                "cheekSquintLeft": 0.3, "cheekSquintRight": 0.3, "mouthFrownLeft": 0.2,
                "mouthFrownRight": 0.2},
}

# The same expressions in FACS action units (_L / _R where the sides differ).
FACS_POSES: dict[str, dict[str, float]] = {
    "neutral": {},
    "surprise": {"AU1": 0.9, "AU2_L": 0.85, "AU2_R": 0.8, "AU5_L": 0.7, "AU5_R": 0.68,
                 "AU26": 0.45, "AU22": 0.15},
    "frown": {"AU4_L": 0.85, "AU4_R": 0.8, "AU9": 0.2, "AU15_L": 0.6, "AU15_R": 0.55,
              "AU17": 0.4, "AU20": 0.25, "AU7_L": 0.2, "AU7_R": 0.2},
    "smile": {"AU6_L": 0.5, "AU6_R": 0.45, "AU12_L": 0.85, "AU12_R": 0.8, "AU7_L": 0.3,
              "AU7_R": 0.25, "AU26": 0.1},
    "squint": {"AU7_L": 0.8, "AU7_R": 0.75, "AU6_L": 0.4, "AU6_R": 0.35, "AU4_L": 0.25,
               "AU4_R": 0.25, "AU18": 0.4},
    "disgust": {"AU9_L": 0.75, "AU9_R": 0.7, "AU10_L": 0.6, "AU10_R": 0.55, "AU4_L": 0.4,
                "AU4_R": 0.35, "AU15_L": 0.2, "AU15_R": 0.2, "AU17": 0.3},
}

# Beats in seconds (whole frames at 24 and 60 fps): each expression rises, holds, moves on.
BEATS: tuple[tuple[float, str], ...] = (
    (0.0, "neutral"), (0.75, "neutral"),
    (1.5, "surprise"), (2.25, "surprise"),
    (3.0, "frown"), (3.75, "frown"),
    (4.5, "smile"), (5.25, "smile"),
    (6.0, "squint"), (6.75, "squint"),
    (7.5, "disgust"), (8.25, "disgust"),
    (9.25, "neutral"), (10.0, "neutral"),
)
SPLINE_CHANNELS = ("jawOpen", "eyeWideLeft", "eyeWideRight")


def beat_curves(poses: dict[str, dict[str, float]],
                spline: tuple[str, ...] = ()) -> dict[str, Curve]:
    """One curve per channel a pose moves, keyed at every beat."""
    channels = list(dict.fromkeys(c for pose in poses.values() for c in pose))
    times = [t for t, _ in BEATS]
    curves = {}
    for channel in channels:
        values = [poses[pose].get(channel, 0.0) for _, pose in BEATS]
        kind = "spline" if channel in spline else "auto"
        curves[channel] = Curve(times, values, in_types=kind, out_types=kind, name=channel)
    return curves


def capture(curves: dict[str, Curve], rate: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Live Link Face columns sampled at ``rate``: the keyed performance plus blinks,
    jitter, gaze, head and eye rotations."""
    rng = np.random.default_rng(SEED)
    t = np.arange(math.ceil(SECONDS * rate) + 1) / rate  # on to 10 s at least
    columns: dict[str, np.ndarray] = {}
    for name, curve in curves.items():
        jitter = rng.normal(0.0, 0.01, t.size)
        columns[livelink_name(name)] = np.clip(curve.evaluate(t) + jitter, 0.0, 1.0)
    blink = sum(np.exp(-(((t - at) / 0.06) ** 2)) for at in (0.4, 3.35, 6.4, 9.6))
    for side in ("Left", "Right"):
        columns[f"EyeBlink{side}"] = np.clip(blink + rng.normal(0, 0.005, t.size), 0, 1)
    look = 0.25 * np.sin(2 * np.pi * t / 4.0)
    columns["EyeLookOutLeft"] = np.clip(look, 0, 1)
    columns["EyeLookInRight"] = np.clip(look, 0, 1)
    columns["EyeLookInLeft"] = np.clip(-look, 0, 1)
    columns["EyeLookOutRight"] = np.clip(-look, 0, 1)
    head = {"HeadYaw": 0.12 * np.sin(2 * np.pi * t / 6.0),
            "HeadPitch": 0.06 * np.sin(2 * np.pi * t / 3.7 + 0.5),
            "HeadRoll": 0.03 * np.sin(2 * np.pi * t / 5.1 + 1.0)}
    eyes = {f"{side}Eye{axis}": 0.4 * value for side in ("Left", "Right")
            for axis, value in (("Yaw", look), ("Pitch", 0.1 * np.sin(t)), ("Roll", 0 * t))}
    columns.update(head)
    columns.update(eyes)
    return t, columns


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("configs/performances"))
    args = parser.parse_args()
    ensure_folder(args.out)
    arkit = beat_curves(ARKIT_POSES, SPLINE_CHANNELS)
    write_anim(args.out / "demo.anim", arkit, fps=FPS_ANIM, node="blendShape1")
    t, columns = capture(arkit, SAMPLE_RATE)
    lost = (t > DROPOUT[0]) & (t < DROPOUT[1])
    write_text(args.out / "demo.csv", format_livelink(
        t[~lost], {name: values[~lost] for name, values in columns.items()},
        fps=FPS_TIMECODE, start=TAKE_START, dropouts=t[lost]))
    t, columns = capture(arkit, FPS_TIMECODE)
    shapes = {name: values for name, values in columns.items() if name in BLENDSHAPE_COLUMNS}
    write_text(args.out / "demo_52.csv", format_livelink(t, shapes, fps=FPS_TIMECODE,
                                                         start=TAKE_START, rotations=False))
    facs = beat_curves(FACS_POSES)
    write_text(args.out / "demo_facs.yaml", format_keyframes(facs, fps=FPS_ANIM))
    for name in ("demo.anim", "demo.csv", "demo_52.csv", "demo_facs.yaml"):
        print(args.out / name)


if __name__ == "__main__":
    main()
