"""A review renderer: one GL context, one mesh, its maps (and, for a head that moves, its
vertices) replaced frame by frame.

Maps reach the GPU as 32-bit float textures: a 16-bit or float normal map keeps every
level (pyrender's own textures are cut to 8 bits), and albedo arrives linear, decoded from
sRGB once by whoever read it. Normal maps are unit OpenGL-convention normals (+Y towards
row 0, which is +v); the GPU interpolates and the pixel shader renormalises. Triangles a
:class:`~facerig.review.paint.Paint` marks plain are drawn after the mapped ones, one draw
per colour, without the maps.
"""

from __future__ import annotations

import ctypes

import numpy as np

from facerig.errors import FacerigError, InputError
from facerig.gl import GLContext, link_program
from facerig.review.framing import Framing, yaw_rotation
from facerig.review.glsl import FRAGMENT, MODES, VERTEX
from facerig.review.lights import MAX_LIGHTS, STUDIO, LightRig
from facerig.review.paint import Paint
from facerig.heads.surface import SurfaceMesh

__all__ = ["BACKGROUND", "MAX_SIZE", "VIEWS", "Renderer"]

BACKGROUND = (0.12, 0.12, 0.12)
MAX_SIZE = 8192
#: ``shaded``: lit; ``normals``: the normal map as colour; ``wireframe``: lit with edges.
VIEWS = ("shaded", "normals", "wireframe")
_EDGE_COLOUR = (0.95, 0.75, 0.2, 0.4)  # drawn blended over the surface
_FLOATS_PER_VERTEX = 12  # position 3, normal 3, tangent 4, uv 2


def _check_size(size: int | tuple[int, int]) -> tuple[int, int]:
    width, height = (size, size) if isinstance(size, int) else size
    if not (0 < width <= MAX_SIZE and 0 < height <= MAX_SIZE):
        raise InputError(f"render size {width}x{height} is outside 1..{MAX_SIZE} pixels a side")
    return int(width), int(height)


def _check_map(name: str, image: np.ndarray) -> np.ndarray:
    image = np.asarray(image, dtype=np.float32)
    if image.ndim != 3 or image.shape[2] < 3:
        raise InputError(f"the {name} map must be HxWx3, not of shape {image.shape}")
    if max(image.shape[:2]) > MAX_SIZE:
        raise InputError(f"the {name} map is {image.shape[1]}x{image.shape[0]}: the most is "
                         f"{MAX_SIZE} a side")
    # rows run top down in images and bottom up in GL textures (v = 0 at the bottom)
    return np.ascontiguousarray(image[::-1, :, :3])


def _interleaved(mesh: SurfaceMesh) -> np.ndarray:
    return np.ascontiguousarray(np.column_stack(
        [mesh.positions, mesh.normals, mesh.tangents, mesh.uv]).astype(np.float32))


def _groups(count: int, paint: Paint | None) -> tuple[np.ndarray | None, list]:
    """The triangles to draw in order (None: all, as given) and the draws: ``(first,
    count, colour)``, colour None for the mapped triangles."""
    if paint is None or not paint.plain:
        return None, [(0, count, None)]
    if len(paint.mapped) != count:
        raise InputError(f"a paint of {len(paint.mapped)} triangles for a mesh of {count}")
    colours, group = np.unique(paint.colours, axis=0, return_inverse=True)
    group = np.where(paint.mapped, -1, group.reshape(-1))
    order = np.flatnonzero(paint.shown)
    order = order[np.argsort(group[order], kind="stable")]
    draws, first = [], 0
    for value in np.unique(group[order]):
        size = int((group[order] == value).sum())
        draws.append((first, size, None if value < 0 else tuple(colours[value])))
        first += size
    return order, draws


class Renderer:
    """Draws one :class:`SurfaceMesh` at ``size`` pixels into a multisampled float target
    (``samples`` per pixel, 0 for none); ``paint`` says which triangles wear the maps
    (default: all of them).

    Use as a context manager (or call :meth:`close`): it holds a GL context and its objects.
    """

    def __init__(
        self,
        mesh: SurfaceMesh,
        size: int | tuple[int, int],
        *,
        lights: LightRig = STUDIO,
        background: tuple[float, float, float] = BACKGROUND,
        samples: int = 4,
        paint: Paint | None = None,
    ) -> None:
        self.width, self.height = _check_size(size)
        self.lights = lights
        self.background = background
        self.samples = int(samples)  # multisampling: 4 doubles the cost of 0 on a CPU
        self._context = GLContext()
        gl = self._gl = self._context.gl
        self._program = link_program(gl, VERTEX, FRAGMENT)
        self._vertices = len(mesh.positions)
        self._order, self._draws = _groups(len(mesh.faces), paint)
        self._indices = 3 * sum(count for _, count, _ in self._draws)
        self._buffers, self._vao = self._upload_mesh(mesh)
        self._surface = mesh  # the surface in the vertex buffer
        self._textures = {name: self._new_texture() for name in ("normal", "albedo")}
        self._framebuffers, self._renderbuffers = self._make_targets()
        self.set_maps(normal=np.array([[[0.0, 0.0, 1.0]]]), albedo=np.ones((1, 1, 3)))

    # -- set-up ---------------------------------------------------------------------------
    def _upload_mesh(self, mesh: SurfaceMesh) -> tuple[list[int], int]:
        gl = self._gl
        interleaved = _interleaved(mesh)
        vao = gl.glGenVertexArrays(1)
        gl.glBindVertexArray(vao)
        vertex_buffer, index_buffer = gl.glGenBuffers(2)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, vertex_buffer)
        gl.glBufferData(gl.GL_ARRAY_BUFFER, interleaved.nbytes, interleaved, gl.GL_DYNAMIC_DRAW)
        stride = _FLOATS_PER_VERTEX * 4
        offset = 0
        for location, width in enumerate((3, 3, 4, 2)):
            gl.glEnableVertexAttribArray(location)
            gl.glVertexAttribPointer(location, width, gl.GL_FLOAT, gl.GL_FALSE, stride,
                                     ctypes.c_void_p(offset))
            offset += width * 4
        faces = mesh.faces if self._order is None else mesh.faces[self._order]
        indices = np.ascontiguousarray(faces, dtype=np.uint32)
        gl.glBindBuffer(gl.GL_ELEMENT_ARRAY_BUFFER, index_buffer)
        gl.glBufferData(gl.GL_ELEMENT_ARRAY_BUFFER, indices.nbytes, indices, gl.GL_STATIC_DRAW)
        gl.glBindVertexArray(0)
        return [int(vertex_buffer), int(index_buffer)], vao

    def _new_texture(self) -> int:
        gl = self._gl
        texture = gl.glGenTextures(1)
        gl.glBindTexture(gl.GL_TEXTURE_2D, texture)
        gl.glTexParameteri(gl.GL_TEXTURE_2D, gl.GL_TEXTURE_MIN_FILTER, gl.GL_LINEAR_MIPMAP_LINEAR)
        gl.glTexParameteri(gl.GL_TEXTURE_2D, gl.GL_TEXTURE_MAG_FILTER, gl.GL_LINEAR)
        gl.glTexParameteri(gl.GL_TEXTURE_2D, gl.GL_TEXTURE_WRAP_S, gl.GL_REPEAT)
        gl.glTexParameteri(gl.GL_TEXTURE_2D, gl.GL_TEXTURE_WRAP_T, gl.GL_CLAMP_TO_EDGE)
        return texture

    def _make_targets(self) -> tuple[list[int], list[int]]:
        """A multisampled float colour + depth target, and a plain float one to resolve to."""
        gl = self._gl
        framebuffers = [int(f) for f in gl.glGenFramebuffers(2)]
        colour, depth, resolved = (int(r) for r in gl.glGenRenderbuffers(3))
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffers[0])
        for buffer, kind, attachment in ((colour, gl.GL_RGBA32F, gl.GL_COLOR_ATTACHMENT0),
                                         (depth, gl.GL_DEPTH_COMPONENT24, gl.GL_DEPTH_ATTACHMENT)):
            gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, buffer)
            gl.glRenderbufferStorageMultisample(gl.GL_RENDERBUFFER, self.samples, kind,
                                                self.width, self.height)
            gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, attachment, gl.GL_RENDERBUFFER, buffer)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffers[1])
        gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, resolved)
        gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, gl.GL_RGBA32F, self.width, self.height)
        gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, gl.GL_COLOR_ATTACHMENT0,
                                     gl.GL_RENDERBUFFER, resolved)
        for framebuffer in framebuffers:
            gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffer)
            status = gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER)
            if status != gl.GL_FRAMEBUFFER_COMPLETE:
                raise FacerigError(f"the GL driver cannot make a {self.width}x{self.height} "
                                   f"float render target (status {status:#x})")
        return framebuffers, [colour, depth, resolved]

    # -- per frame ------------------------------------------------------------------------
    def set_surface(self, mesh: SurfaceMesh) -> None:
        """Replace every vertex's position, normal, tangent and UV (a frame of a head that
        moves): the same vertices and triangles, so the buffer is rewritten in place; the
        surface already there costs nothing."""
        if mesh is self._surface:
            return
        if len(mesh.positions) != self._vertices:
            raise InputError(f"a surface of {len(mesh.positions)} vertices for a renderer "
                             f"of {self._vertices}")
        gl = self._gl
        self._context.make_current()
        interleaved = _interleaved(mesh)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self._buffers[0])
        gl.glBufferSubData(gl.GL_ARRAY_BUFFER, 0, interleaved.nbytes, interleaved)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, 0)
        self._surface = mesh

    def set_maps(self, *, normal: np.ndarray | None = None, albedo: np.ndarray | None = None
                 ) -> None:
        """Replace the normal map (unit OpenGL normals) and/or the albedo (linear RGB)."""
        gl = self._gl
        self._context.make_current()
        for name, image in (("normal", normal), ("albedo", albedo)):
            if image is None:
                continue
            pixels = _check_map(name, image)
            gl.glBindTexture(gl.GL_TEXTURE_2D, self._textures[name])
            gl.glPixelStorei(gl.GL_UNPACK_ALIGNMENT, 4)
            gl.glTexImage2D(gl.GL_TEXTURE_2D, 0, gl.GL_RGB32F, pixels.shape[1], pixels.shape[0],
                            0, gl.GL_RGB, gl.GL_FLOAT, pixels)
            gl.glGenerateMipmap(gl.GL_TEXTURE_2D)
        gl.glBindTexture(gl.GL_TEXTURE_2D, 0)

    def _uniforms(self, framing: Framing, yaw: float) -> None:
        gl, program = self._gl, self._program
        model_view = np.eye(4)
        model_view[:3, :3] = yaw_rotation(yaw)
        # about the vertical axis through the framing centre, the camera 2 radii out on +Z
        model_view[:3, 3] = -model_view[:3, :3] @ framing.centre - [0, 0, 2 * framing.radius]
        aspect = self.width / self.height
        near, far = framing.radius * 0.5, framing.radius * 3.5
        projection = np.diag([1 / (framing.half * aspect), 1 / framing.half,
                              -2 / (far - near), 1.0])
        projection[2, 3] = -(far + near) / (far - near)
        location = lambda name: gl.glGetUniformLocation(program, name)  # noqa: E731
        gl.glUniformMatrix4fv(location("u_model_view"), 1, gl.GL_TRUE,
                              model_view.astype(np.float32))
        gl.glUniformMatrix4fv(location("u_projection"), 1, gl.GL_TRUE,
                              projection.astype(np.float32))
        rig = self.lights
        count = len(rig.lights)
        towards = np.zeros((MAX_LIGHTS, 3), np.float32)
        radiance = np.zeros((MAX_LIGHTS, 3), np.float32)
        towards[:count], environment = rig.in_view(yaw)
        radiance[:count] = np.reshape([light.radiance() for light in rig.lights], (-1, 3))
        gl.glUniform1i(location("u_light_count"), count)
        gl.glUniform3fv(location("u_light_towards"), MAX_LIGHTS, towards)
        gl.glUniform3fv(location("u_light_radiance"), MAX_LIGHTS, radiance)
        gl.glUniform1i(location("u_has_environment"), int(environment is not None))
        if environment is not None:
            gl.glUniformMatrix4fv(location("u_environment"), 3, gl.GL_TRUE,
                                  np.ascontiguousarray(environment, np.float32))
        gl.glUniform1f(location("u_ambient"), rig.ambient)
        gl.glUniform1f(location("u_specular"), rig.specular)
        gl.glUniform1f(location("u_shininess"), rig.shininess)
        gl.glUniform4f(location("u_flat_colour"), *_EDGE_COLOUR)
        gl.glUniform1i(location("u_normal_map"), 0)
        gl.glUniform1i(location("u_albedo_map"), 1)
        gl.glUniform1i(location("u_plain"), 0)

    def render(self, framing: Framing, *, yaw: float = 0.0, view: str = "shaded") -> np.ndarray:
        """The mesh turned ``yaw`` degrees (right-handed about +Y), HxWx3 float32 sRGB 0..1."""
        if view not in VIEWS:
            raise InputError(f"unknown view {view!r}; expected one of {', '.join(VIEWS)}")
        gl = self._gl
        self._context.make_current()
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._framebuffers[0])
        gl.glViewport(0, 0, self.width, self.height)
        gl.glClearColor(*self.background, 1.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glEnable(gl.GL_MULTISAMPLE)
        gl.glUseProgram(self._program)
        self._uniforms(framing, yaw)
        for unit, name in enumerate(("normal", "albedo")):
            gl.glActiveTexture(gl.GL_TEXTURE0 + unit)
            gl.glBindTexture(gl.GL_TEXTURE_2D, self._textures[name])
        gl.glBindVertexArray(self._vao)
        mode = gl.glGetUniformLocation(self._program, "u_mode")
        gl.glUniform1i(mode, MODES["normals" if view == "normals" else "shaded"])
        if view == "wireframe":  # the surface pushed back a little so its edges draw over it
            gl.glEnable(gl.GL_POLYGON_OFFSET_FILL)
            gl.glPolygonOffset(1.0, 1.0)
        self._draw_surface()
        if view == "wireframe":
            gl.glDisable(gl.GL_POLYGON_OFFSET_FILL)
            gl.glDepthFunc(gl.GL_LEQUAL)
            gl.glPolygonMode(gl.GL_FRONT_AND_BACK, gl.GL_LINE)
            gl.glUniform1i(mode, MODES["flat"])
            gl.glEnable(gl.GL_BLEND)
            gl.glBlendFunc(gl.GL_SRC_ALPHA, gl.GL_ONE_MINUS_SRC_ALPHA)
            gl.glDrawElements(gl.GL_TRIANGLES, self._indices, gl.GL_UNSIGNED_INT, None)
            gl.glDisable(gl.GL_BLEND)
            gl.glPolygonMode(gl.GL_FRONT_AND_BACK, gl.GL_FILL)
            gl.glDepthFunc(gl.GL_LESS)
        gl.glBindVertexArray(0)
        return self._read()

    def _draw_surface(self) -> None:
        """The mapped triangles, then each plain colour's."""
        gl = self._gl
        plain = gl.glGetUniformLocation(self._program, "u_plain")
        colour = gl.glGetUniformLocation(self._program, "u_plain_colour")
        for first, count, rgb in self._draws:
            if rgb is not None:
                gl.glUniform1i(plain, 1)
                gl.glUniform3f(colour, *rgb)
            gl.glDrawElements(gl.GL_TRIANGLES, count * 3, gl.GL_UNSIGNED_INT,
                              ctypes.c_void_p(first * 3 * 4))
        gl.glUniform1i(plain, 0)

    def _read(self) -> np.ndarray:
        gl = self._gl
        gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self._framebuffers[0])
        gl.glBindFramebuffer(gl.GL_DRAW_FRAMEBUFFER, self._framebuffers[1])
        gl.glBlitFramebuffer(0, 0, self.width, self.height, 0, 0, self.width, self.height,
                             gl.GL_COLOR_BUFFER_BIT, gl.GL_NEAREST)
        gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self._framebuffers[1])
        gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 4)
        pixels = np.empty((self.height, self.width, 4), np.float32)
        gl.glReadPixels(0, 0, self.width, self.height, gl.GL_RGBA, gl.GL_FLOAT, pixels)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
        return np.ascontiguousarray(np.clip(pixels[::-1, :, :3], 0.0, 1.0))

    # -- lifetime -------------------------------------------------------------------------
    def close(self) -> None:
        if self._context is None:
            return
        gl = self._gl
        self._context.make_current()
        gl.glDeleteTextures(list(self._textures.values()))
        gl.glDeleteBuffers(len(self._buffers), self._buffers)
        gl.glDeleteVertexArrays(1, [self._vao])
        gl.glDeleteRenderbuffers(len(self._renderbuffers), self._renderbuffers)
        gl.glDeleteFramebuffers(len(self._framebuffers), self._framebuffers)
        gl.glDeleteProgram(self._program)
        self._context.close()
        self._context = None

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()
