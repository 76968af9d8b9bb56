"""HDR environment lighting: the spherical-harmonic projection against hand-derived and
numerically integrated irradiance, real EGL renders of flat quads against it, the map's
orientation, its rotation, and bad files through the real CLI."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from facerig.cli import main
from facerig.io.images import write_image
from facerig.io.mapfiles import write_normals
from facerig.maps.colour import linear_to_srgb
from facerig.maps.normals import normalize
from facerig.review.environment import (
    irradiance,
    irradiance_matrices,
    load_environment,
    radiance_coefficients,
)
from facerig.review.framing import Framing
from facerig.review.lights import environment_rig
from facerig.review.renderer import Renderer
from facerig.heads.surface import tangent_mesh

SIZE = 64
HEIGHT, WIDTH = 32, 64  # the test environments
WHOLE_QUAD = Framing(np.zeros(3), 1.0, 1.5)  # the view spans x, y in -1..1
RNG = np.random.default_rng(7)
NORMALS = normalize(RNG.normal(size=(300, 3)))


def directions() -> tuple[np.ndarray, np.ndarray]:
    """Texel directions written from the documented convention alone (not the module's
    code): row 0 is the zenith (+Y); the centre column lies towards +Z, u grows towards -X;
    and each texel's solid angle."""
    latitude = np.pi / 2 - (np.arange(HEIGHT) + 0.5) / HEIGHT * np.pi
    longitude = ((np.arange(WIDTH) + 0.5) / WIDTH - 0.5) * 2 * np.pi
    lat, lon = np.meshgrid(latitude, longitude, indexing="ij")
    front, left = np.array([0.0, 0.0, 1.0]), np.array([-1.0, 0.0, 0.0])
    horizontal = np.cos(lon)[..., None] * front + np.sin(lon)[..., None] * left
    vectors = np.cos(lat)[..., None] * horizontal + np.sin(lat)[..., None] * [0.0, 1.0, 0.0]
    return vectors, np.cos(lat) * (np.pi / HEIGHT) * (2 * np.pi / WIDTH)


def true_irradiance(image: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """The clamped-cosine integral of the map's red channel, texel by texel."""
    vectors, solid_angle = directions()
    cosines = np.clip(normals @ vectors.reshape(-1, 3).T, 0.0, None)
    return cosines @ (image[..., 0] * solid_angle).ravel()


def patch(row: int, col: int, radiance: float = 50.0) -> np.ndarray:
    """A black map with a bright 2x2 patch whose corner is at ``row``, ``col``."""
    image = np.zeros((HEIGHT, WIDTH, 3), np.float32)
    image[row:row + 2, col:col + 2] = radiance
    return image


def one_sided(side: float = -1.0, bright: float = 0.6, dim: float = 0.02) -> np.ndarray:
    """Bright wherever the direction's x has the sign of ``side``, dim elsewhere."""
    vectors, _ = directions()
    image = np.where(np.sign(vectors[..., 0]) == side, bright, dim)
    return np.repeat(image[..., None], 3, axis=-1).astype(np.float32)


def env_file(tmp_path, image: np.ndarray, name: str = "env.exr"):
    return write_image(tmp_path / name, image, bits="32")


def tilted(towards: tuple[float, float, float], amount: float = 0.6) -> np.ndarray:
    """A 4x4 tangent-space normal map tilted ``amount`` towards ``towards`` (x, y)."""
    normal = normalize(np.array([towards[0] * amount, towards[1] * amount, 1.0]))
    return np.broadcast_to(normal.astype(np.float32), (4, 4, 3)).copy()


def render_quad(environment, normal_map: np.ndarray, *, yaw: float = 0.0,
                fixed_to: str = "camera") -> np.ndarray:
    """The quad x, y in -1..1 facing +Z, u = x, v = y (tangent +X), albedo 1: red channel."""
    positions = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    mesh = tangent_mesh(positions, faces, (positions[:, :2] + 1) / 2)
    with Renderer(mesh, SIZE, lights=environment_rig(environment, fixed_to=fixed_to)) as r:
        r.set_maps(normal=normal_map, albedo=np.ones((4, 4, 3), np.float32))
        return r.render(WHOLE_QUAD, yaw=yaw)[..., 0]


def grey_level(environment, normal: np.ndarray) -> float:
    """The 8-bit level a Lambert surface of albedo 1 with this view-space normal shows."""
    linear = irradiance(environment.matrices, normal[None])[0, 0] / np.pi
    return float(linear_to_srgb(np.float32(min(linear, 1.0))) * 255)


def levels(image: np.ndarray) -> np.ndarray:
    return np.rint(image * 255)


# -- the projection ------------------------------------------------------------------------
def test_a_constant_environment_gives_pi_times_its_radiance_for_every_normal(tmp_path):
    radiance = np.array([0.2, 0.5, 1.5], np.float32)
    path = env_file(tmp_path, np.broadcast_to(radiance, (HEIGHT, WIDTH, 3)))
    environment = load_environment(path)
    # by hand: L00 = L * 4 pi * Y00 = 2 sqrt(pi) L, the other eight vanish, E = c4 L00 = pi L
    coefficients = radiance_coefficients(np.broadcast_to(radiance, (HEIGHT, WIDTH, 3)))
    np.testing.assert_allclose(coefficients[0], 2 * np.sqrt(np.pi) * radiance, rtol=1e-3)
    # (within the midpoint rule's error over the latitudes, 0.1 % of L00 at 32 rows)
    np.testing.assert_allclose(coefficients[1:], 0.0, atol=1e-3 * coefficients[0].max())
    np.testing.assert_allclose(irradiance(environment.matrices, NORMALS),
                               np.pi * np.broadcast_to(radiance, (len(NORMALS), 3)), rtol=2e-3)


@pytest.mark.parametrize("row, col", [(15, 31), (15, 47), (3, 10), (24, 5)],
                         ids=["front", "camera-left", "high-behind", "low-back-right"])
def test_a_small_bright_patch_gives_about_the_clamped_cosine_of_its_direction(row, col):
    image = patch(row, col)
    estimate = irradiance(irradiance_matrices(radiance_coefficients(image)), NORMALS)[:, 0]
    truth = true_irradiance(image, NORMALS)
    peak = truth.max()
    # order 2 truncates the clamped cosine: a point source rings by up to 9.4 % of its peak
    assert np.abs(estimate - truth).max() < 0.1 * peak
    vectors, _ = directions()
    towards = normalize(vectors[row:row + 2, col:col + 2].reshape(-1, 3).mean(axis=0))
    head_on = irradiance(irradiance_matrices(radiance_coefficients(image)), towards[None])[0, 0]
    assert head_on == pytest.approx(true_irradiance(image, towards[None])[0], rel=0.08)
    # the test can fail: the same patch read mirrored left to right is far off
    mirrored = true_irradiance(image[:, ::-1], NORMALS)
    if col not in (31, 32):  # the centre column is its own mirror
        assert np.abs(estimate - mirrored).max() > 0.4 * peak


# -- renders ---------------------------------------------------------------------------------
def test_a_quad_under_a_constant_environment_is_uniformly_its_grey(tmp_path):
    environment = load_environment(env_file(tmp_path, np.full((HEIGHT, WIDTH, 3), 0.5)))
    image = render_quad(environment, tilted((0, 0), 0.0))
    want = np.rint(linear_to_srgb(np.float32(0.5)) * 255)  # albedo 1: E / pi = L
    assert np.abs(levels(image) - want).max() <= 2
    # a tilt changes nothing under light from everywhere
    assert np.abs(levels(render_quad(environment, tilted((1, 1)))) - want).max() <= 2


def test_a_normal_map_tilted_towards_the_bright_side_is_brighter(tmp_path):
    environment = load_environment(env_file(tmp_path, one_sided(-1.0)))  # bright towards -X
    shown = {}
    for name, towards in (("left", (-1, 0)), ("flat", (0, 0)), ("right", (1, 0))):
        image = render_quad(environment, tilted(towards, 0.0 if name == "flat" else 0.6))
        # the GLSL evaluates what numpy does, at the normal-mapped normal
        normal = normalize(np.array([0.6 * towards[0], 0.0, 1.0]))
        assert np.abs(levels(image) - np.rint(grey_level(environment, normal))).max() <= 2, name
        shown[name] = float(np.median(levels(image)))
    assert shown["left"] > shown["flat"] + 15 > shown["right"] + 30, shown


@pytest.mark.parametrize("row, col, lit, unlit", [
    (15, 31, (0, 0), None),        # the map's centre: in front, behind the camera
    (15, 47, (-1, 0), (1, 0)),     # u = 0.75: the camera's left (-X)
    (0, 0, (0, 1), (0, -1)),       # row 0: above (+Y)
], ids=["centre-in-front", "u075-left", "top-up"])
def test_the_maps_orientation_is_as_documented(tmp_path, row, col, lit, unlit):
    image = patch(row, col, 200.0) if row else np.zeros((HEIGHT, WIDTH, 3), np.float32)
    if not row:
        image[:2] = 20.0  # the two top rows: the whole cap round the zenith
    environment = load_environment(env_file(tmp_path, image))
    bright = float(np.median(levels(render_quad(environment, tilted(lit)))))
    assert bright > 150
    if unlit is None:  # the same patch at the map's edge lies behind the head: dark
        behind = load_environment(env_file(tmp_path, np.roll(image, WIDTH // 2, axis=1), "b.exr"))
        assert np.median(levels(render_quad(behind, tilted(lit)))) < bright - 100
    else:
        assert np.median(levels(render_quad(environment, tilted(unlit)))) < bright - 60


def test_rotating_180_moves_the_light_to_the_other_side(tmp_path):
    path = env_file(tmp_path, one_sided(-1.0))
    left, right = tilted((-1, 0)), tilted((1, 0))
    turned = load_environment(path, rotate=180)
    assert np.median(render_quad(turned, right)) > np.median(render_quad(turned, left)) + 0.2
    # the rotation's sense: +90 carries the map's centre (+Z) to +X, a quarter of the map
    # to the left (u = 0.25); 180 is half the map round
    for degrees, shift in ((90, -WIDTH // 4), (180, WIDTH // 2)):
        rolled = load_environment(env_file(tmp_path, np.roll(one_sided(-1.0), shift, axis=1),
                                           f"r{degrees}.exr"))
        np.testing.assert_allclose(load_environment(path, rotate=degrees).matrices,
                                   rolled.matrices, atol=1e-3)


def test_lights_fixed_to_the_head_turn_with_it(tmp_path):
    environment = load_environment(env_file(tmp_path, one_sided(-1.0)))
    flat = tilted((0, 0), 0.0)
    middle = (slice(SIZE // 2 - 4, SIZE // 2 + 4), slice(SIZE // 2 - 4, SIZE // 2 + 4))
    still = render_quad(environment, flat)[middle]
    for fixed_to, same in (("head", True), ("camera", False)):
        turned = render_quad(environment, flat, yaw=-50.0, fixed_to=fixed_to)[middle]
        assert (np.abs(levels(turned) - levels(still)).max() <= 2) == same, fixed_to


# -- through the CLI ---------------------------------------------------------------------------
def test_env_rotate_through_the_cli(tmp_path, capsys):
    positions = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    quad = trimesh.Trimesh(positions, [[0, 1, 2], [0, 2, 3]], process=False)
    quad.visual = trimesh.visual.TextureVisuals(uv=(positions[:, :2] + 1) / 2)
    quad.export(tmp_path / "quad.obj")
    normal = normalize(np.array([-0.6, 0.0, 1.0]))  # tilted towards -X, where the map is bright
    write_normals(tmp_path / "n.png", np.broadcast_to(normal, (8, 8, 3)), bits=16)
    path = env_file(tmp_path, one_sided(-1.0))
    out = tmp_path / "tt" / "t.####.png"
    code = main(["turntable", str(tmp_path / "quad.obj"), "--maps", str(tmp_path / "n.png"),
                 "--env", str(path), "--env-rotate", "180", "--yaw", "0", "--count", "1",
                 "--size", "32", "--frame", "head", "-o", str(out), "--quiet"])
    assert code == 0, capsys.readouterr().err
    from facerig.io.images import read_image

    centre = read_image(out.parent / "t.0001.png")[16, 16, 0] * 255
    grey = 0.45  # the turntable's albedo where none is given

    def level(environment) -> float:
        linear = grey * irradiance(environment.matrices, normal[None])[0, 0] / np.pi
        return float(linear_to_srgb(np.float32(linear)) * 255)

    assert abs(centre - level(load_environment(path, rotate=180))) <= 2
    assert abs(centre - level(load_environment(path))) > 30  # unturned, it would be lit


def _bad_nan(image):
    image[3, 5, 1] = np.nan
    return image


def _bad_negative(image):
    image[7, 9] = -0.5
    return image


@pytest.mark.parametrize("case, expected", [
    ("missing", "does not exist"),
    ("garbage", "cannot be read"),
    ("aspect", "twice as wide"),
    ("nan", "non-finite"),
    ("negative", "negative"),
    ("suffix", "lat-long HDR map"),
])
def test_bad_environments_are_refused_naming_the_file(tmp_path, capsys, case, expected):
    write_normals(tmp_path / "n.png", np.broadcast_to(np.float32([0, 0, 1]), (4, 4, 3)), bits=8)
    path = tmp_path / ("env.png" if case == "suffix" else "env.exr")
    grey = np.full((HEIGHT, WIDTH, 3), 0.5, np.float32)
    if case == "garbage":
        path.write_bytes(b"not an image at all" * 10)
    elif case == "aspect":
        write_image(path, np.full((HEIGHT + 4, WIDTH, 3), 0.5, np.float32), bits="32")
    elif case == "nan":
        write_image(path, _bad_nan(grey), bits="32")
    elif case == "negative":
        write_image(path, _bad_negative(grey), bits="32")
    elif case == "suffix":
        write_image(path, grey, bits=16)
    out = tmp_path / "tt" / "t.####.png"
    code = main(["turntable", "--maps", str(tmp_path / "n.png"), "--env", str(path),
                 "--count", "1", "--size", "16", "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert str(path) in err and expected in err, err
    assert not (tmp_path / "tt").exists()


def test_env_rotate_without_an_environment_is_refused(tmp_path, capsys):
    code = main(["turntable", "--maps", str(tmp_path / "n.png"), "--env-rotate", "90",
                 "-o", str(tmp_path / "tt" / "t.####.png")])
    assert code == 2 and "--env FILE" in capsys.readouterr().err
    assert not (tmp_path / "tt").exists()


def test_an_hdr_file_reads_as_linear_light_like_an_exr(tmp_path):
    import OpenImageIO as oiio

    image = one_sided(-1.0)
    path = tmp_path / "env.hdr"  # Radiance RGBE, written by OpenImageIO itself
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), oiio.ImageSpec(WIDTH, HEIGHT, 3, "float")), oiio.geterror()
    assert out.write_image(image) and out.close()
    np.testing.assert_allclose(load_environment(path).matrices,
                               load_environment(env_file(tmp_path, image)).matrices, atol=1e-2)
