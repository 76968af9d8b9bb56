"""Still views of a textured mesh from several yaws, for asset previews and pose sheets.

The mesh's UVs carry an albedo (sRGB) and, optionally, a tangent-space normal map in
facerig's OpenGL convention. Views are framed orthographically on the sphere that holds the
mesh and drawn by one :class:`~facerig.review.renderer.Renderer` (one GL context for all).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from facerig import heads
from facerig.maps.colour import srgb_to_linear
from facerig.review.framing import sphere_framing
from facerig.review.renderer import BACKGROUND, Renderer

__all__ = ["BACKGROUND", "render_views"]


def render_views(
    mesh,
    albedo: np.ndarray,
    *,
    normals: np.ndarray | None = None,
    yaws: Sequence[float] = (0.0,),
    size: int = 512,
    margin: float = 1.05,
) -> list[np.ndarray]:
    """Render a ``trimesh.Trimesh`` from each camera yaw (degrees about +Y; 0 looks from +Z,
    90 from +X); HxWx3 float32 sRGB 0..1.

    ``albedo`` is HxWx3 sRGB 0..1; ``normals`` unit tangent-space normals (HxWx3) or None
    for the mesh's own shading. The view spans, times ``margin``, the sphere about the
    centre of the mesh's bounds that holds every vertex. Key light from the upper left.
    """
    surface = heads.surface(heads.head_of_trimesh(mesh))
    framing = sphere_framing(surface.positions, margin)
    with Renderer(surface, size) as renderer:
        renderer.set_maps(albedo=srgb_to_linear(np.asarray(albedo, np.float32)[..., :3]),
                          normal=normals)
        # a camera turned by +yaw sees what turning the mesh by -yaw shows
        return [renderer.render(framing, yaw=-float(yaw)) for yaw in yaws]
