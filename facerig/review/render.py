"""Rendering a textured head with pyrender, headless (EGL), for review pictures.

The mesh's UVs carry an albedo (sRGB) and, optionally, a tangent-space normal map in
facerig's OpenGL convention, which is glTF's, so pyrender's shader reads it as it is.
Views turn around the vertical axis like a turntable and are framed orthographically.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
import trimesh

from facerig.errors import FacerigError, InputError
from facerig.maps.normals import encode

__all__ = ["BACKGROUND", "render_views"]

BACKGROUND = (0.12, 0.12, 0.12)
_INSTALL_HINT = (
    "headless OpenGL is not available ({reason}); install it with "
    "`apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libxrender1` "
    "or run ./run.sh setup"
)


def _pyrender():
    """Import pyrender on the EGL platform (it must be chosen before the first import)."""
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    try:
        import pyrender
    except (ImportError, OSError) as exc:
        raise FacerigError(_INSTALL_HINT.format(reason=exc)) from exc
    return pyrender


def _texture(pyrender, image: np.ndarray, channels: str):
    pixels = np.clip(np.asarray(image, dtype=np.float32), 0.0, 1.0)
    return pyrender.Texture(source=np.rint(pixels * 255).astype(np.uint8),
                            source_channels=channels)


def _orbit(yaw_deg: float, centre: np.ndarray, distance: float) -> np.ndarray:
    """A camera pose on a circle about the vertical axis, looking at ``centre``."""
    yaw = np.radians(yaw_deg)
    pose = np.eye(4)
    pose[:3, :3] = [[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]]
    pose[:3, 3] = centre + distance * np.array([np.sin(yaw), 0.0, np.cos(yaw)])
    return pose


def render_views(
    mesh: trimesh.Trimesh,
    albedo: np.ndarray,
    *,
    normals: np.ndarray | None = None,
    yaws: Sequence[float] = (0.0,),
    size: int = 512,
    margin: float = 1.05,
) -> list[np.ndarray]:
    """Render ``mesh`` from each yaw (degrees about +Y, 0 looks from +Z); HxWx3 in 0..1.

    ``albedo`` is HxWx3 sRGB 0..1; ``normals`` unit tangent-space normals (HxWx3) or None
    for the mesh's own shading. The view spans, times ``margin``, the sphere about the
    centre of the mesh's bounds that holds every vertex.
    """
    if mesh.visual is None or getattr(mesh.visual, "uv", None) is None:
        raise InputError("the mesh has no UV coordinates to map its textures with")
    pyrender = _pyrender()
    material = pyrender.MetallicRoughnessMaterial(
        baseColorTexture=_texture(pyrender, albedo, "RGB"),
        normalTexture=None if normals is None else _texture(pyrender, encode(normals), "RGB"),
        metallicFactor=0.0,
        roughnessFactor=0.65,
    )
    scene = pyrender.Scene(bg_color=[*BACKGROUND, 1.0], ambient_light=[0.08, 0.08, 0.08])
    scene.add(pyrender.Mesh.from_trimesh(mesh, material=material, smooth=True))
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    centre = vertices.min(axis=0) / 2 + vertices.max(axis=0) / 2
    radius = float(np.linalg.norm(vertices - centre, axis=1).max()) * margin
    camera = scene.add(pyrender.OrthographicCamera(xmag=radius, ymag=radius,
                                                   znear=radius * 0.1, zfar=radius * 5))
    key = scene.add(pyrender.DirectionalLight(intensity=3.5))
    fill = scene.add(pyrender.DirectionalLight(intensity=1.0))
    try:
        renderer = pyrender.OffscreenRenderer(size, size)
    except Exception as exc:  # EGL reports missing drivers with assorted exception types
        raise FacerigError(_INSTALL_HINT.format(reason=exc)) from exc
    views = []
    try:
        for yaw in yaws:
            pose = _orbit(yaw, centre, radius * 2.5)
            scene.set_pose(camera, pose)
            # key light from the camera's upper left, fill from its right
            scene.set_pose(key, pose @ _aim(np.array([-0.5, 0.6, 1.0])))
            scene.set_pose(fill, pose @ _aim(np.array([0.8, -0.1, 1.0])))
            colour, _ = renderer.render(scene)
            views.append(colour.astype(np.float32) / 255.0)
    finally:
        renderer.delete()
    return views


def _aim(towards_light: np.ndarray) -> np.ndarray:
    """A pose whose -Z (pyrender's light direction) points away from ``towards_light``."""
    z = towards_light / np.linalg.norm(towards_light)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    return pose
