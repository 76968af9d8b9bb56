"""Lights for review renders: directional lights and, optionally, an HDR environment
(:mod:`facerig.review.environment`), fixed to the camera (a turntable turns the head, not
the lights) or to the head (they turn with it).

Directions point towards the light in view space at yaw 0: +X right, +Y up, +Z towards the
viewer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.review.environment import Environment
from facerig.review.framing import yaw_rotation

__all__ = ["Light", "LightRig", "STUDIO", "MAX_LIGHTS", "FIXED_TO", "single_light",
           "environment_rig"]

MAX_LIGHTS = 4
#: What a rig's lights stay fixed to while a turntable turns the head.
FIXED_TO = ("camera", "head")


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
    """Up to :data:`MAX_LIGHTS` lights, a uniform ambient term and a Blinn-Phong highlight,
    plus an optional environment's diffuse light (a rig with one needs no lights), all
    fixed to the camera or to the head (``fixed_to``)."""

    lights: tuple[Light, ...]
    ambient: float = 0.0
    specular: float = 0.0
    shininess: float = 32.0
    environment: Environment | None = None
    fixed_to: str = "camera"

    def __post_init__(self) -> None:
        least = 0 if self.environment is not None else 1
        if not least <= len(self.lights) <= MAX_LIGHTS:
            raise ValueError(f"a light rig holds {least} to {MAX_LIGHTS} lights, "
                             f"not {len(self.lights)}")
        if self.fixed_to not in FIXED_TO:
            raise ValueError(f"lights are fixed to one of {', '.join(FIXED_TO)}, "
                             f"not {self.fixed_to!r}")

    def in_view(self, yaw: float) -> tuple[np.ndarray, np.ndarray | None]:
        """The lights' unit directions (Nx3) and the environment's matrices (or None) in
        view space while the head is turned ``yaw`` degrees."""
        towards = np.array([light.direction() for light in self.lights]).reshape(-1, 3)
        environment = self.environment
        if self.fixed_to == "head":
            turn = yaw_rotation(yaw)
            towards = towards @ turn.T
            environment = environment.turned(turn) if environment is not None else None
        return towards, None if environment is None else environment.matrices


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


def environment_rig(environment: Environment, *, fixed_to: str = "camera") -> LightRig:
    """The environment alone: it replaces the studio's key, fill, rim and ambient. The key
    goes too: the review is of the wrinkles under the studio's own light, whose key is in
    the map (order 2 keeps its direction); a camera-fixed key on top would outshine it from
    a direction the environment does not have. No highlight: the environment is diffuse."""
    return LightRig((), environment=environment, fixed_to=fixed_to)
