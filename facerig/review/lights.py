"""Lights for review renders, fixed to the camera (a turntable turns the head, not the lights).

Directions point towards the light in view space: +X right, +Y up, +Z towards the viewer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Light", "LightRig", "STUDIO", "MAX_LIGHTS", "single_light"]

MAX_LIGHTS = 4


@dataclass(frozen=True)
class Light:
    """A directional light: where it comes from, its linear RGB colour times intensity."""

    towards: tuple[float, float, float]
    colour: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0

    def direction(self) -> np.ndarray:
        v = np.asarray(self.towards, dtype=np.float64)
        return v / np.linalg.norm(v)

    def radiance(self) -> np.ndarray:
        return np.asarray(self.colour, dtype=np.float64) * self.intensity


@dataclass(frozen=True)
class LightRig:
    """Up to :data:`MAX_LIGHTS` lights, a uniform ambient term and a Blinn-Phong highlight."""

    lights: tuple[Light, ...]
    ambient: float = 0.0
    specular: float = 0.0
    shininess: float = 32.0

    def __post_init__(self) -> None:
        if not 0 < len(self.lights) <= MAX_LIGHTS:
            raise ValueError(f"a light rig holds 1 to {MAX_LIGHTS} lights, not {len(self.lights)}")


#: Key, fill and rim. The key rakes across the face from the upper left (about 65 degrees
#: off the view axis), so creases running across it or down it cast their relief; the fill
#: lifts the shadow side; the rim, from behind, separates the head from the background.
STUDIO = LightRig(
    lights=(
        Light((-0.80, 0.50, 0.33), (1.0, 0.97, 0.92), 2.6),
        Light((0.75, -0.05, 0.66), (0.85, 0.9, 1.0), 0.45),
        Light((0.35, 0.55, -0.75), (1.0, 1.0, 1.0), 0.9),
    ),
    ambient=0.06,
    specular=0.12,
    shininess=24.0,
)


def single_light(towards: tuple[float, float, float], intensity: float = 1.0) -> LightRig:
    """One white light, no ambient, no highlight: a render that is the Lambert term."""
    return LightRig((Light(towards, intensity=intensity),))
