"""The review page: written by the real CLI, opened from file:// in real headless Chromium."""

from __future__ import annotations

import os
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote

import numpy as np
import pytest

from facerig.cli import main
from facerig.io.bundled import BUNDLED_RIG, BUNDLED_TAKE
from facerig.io.images import read_image
from facerig.review.browser import check_page, find_chromium

needs_chromium = pytest.mark.skipif(
    find_chromium() is None,
    reason="no Chromium: /usr/bin/chromium is absent (./run.sh test installs Debian's chromium)")


class Links(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.links += [value for name, value in attrs
                       if name in ("src", "href", "data-gif") and value]


@pytest.fixture(scope="module")
def page(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("review") / "review"
    code = main(["review", "--rig", str(BUNDLED_RIG), "--curves", str(BUNDLED_TAKE),
                 "--count", "3", "--size", "96", "--compare", "compound,average",
                 "-o", str(folder), "--quiet"])
    assert code == 0
    return folder / "index.html"


def test_the_folder_holds_everything_the_page_links(page):
    parser = Links()
    parser.feed(page.read_text())
    assert len(parser.links) >= 8
    for link in parser.links:
        assert not link.startswith(("/", "file:", "http")), link
        target = (page.parent / unquote(link)).resolve()
        assert page.parent.resolve() in target.parents and target.stat().st_size > 0, link


def test_a_moved_folder_still_works(page, tmp_path):
    moved = shutil.copytree(page.parent, tmp_path / "elsewhere")
    parser = Links()
    parser.feed((moved / "index.html").read_text())
    assert all((moved / unquote(link)).is_file() for link in parser.links)


@needs_chromium
def test_chromium_loads_every_image_and_the_video(page):
    report = check_page(page)
    assert report.errors == []
    assert len(report.images) >= 6 and all(ok for _, ok in report.images), report.images
    assert len(report.videos) == 1 and report.videos[0][1], report.videos
    assert report.videos[0][0].endswith(".mp4")  # the MP4 played, not the GIF fallback
    shot = Path(page.parent.parent / "shot.png")
    shot.write_bytes(report.screenshot)
    pixels = read_image(shot)[..., :3]
    assert pixels.shape[1] >= 1200 and pixels.shape[0] > 900  # 1280 less a scroll bar
    # not blank: many distinct colours, and much of it differs from the background
    assert len(np.unique(np.rint(pixels[::4, ::4] * 255).reshape(-1, 3), axis=0)) > 500
    assert (np.abs(pixels - pixels[0, 0]).max(axis=-1) > 0.1).mean() > 0.1


@needs_chromium
def test_the_checker_sees_a_broken_image_and_a_console_error(page, tmp_path):
    broken = shutil.copytree(page.parent, tmp_path / "broken")
    os.remove(next((broken / "baked").glob("albedo.*.png")))
    index = broken / "index.html"
    index.write_text(index.read_text().replace("</body>", "<script>console.error('x')</script></body>"))
    report = check_page(index)
    assert not report.ok
    assert [src for src, ok in report.images if not ok][0].endswith(".png")
    assert any(error.startswith("console: x") for error in report.errors)


@needs_chromium
def test_a_video_that_cannot_play_gives_way_to_the_gif(page, tmp_path):
    copy = shutil.copytree(page.parent, tmp_path / "nocodec")
    movie = next((copy / "turntable").glob("*.mp4"))
    movie.write_bytes(b"\0" * 4096)  # not a video any decoder reads
    report = check_page(copy / "index.html")
    assert report.videos == []
    gifs = [ok for src, ok in report.images if src.endswith(".gif")]
    assert gifs == [True], report.images


def test_a_frame_outside_the_take_is_refused_before_anything_is_written(tmp_path, capsys):
    folder = tmp_path / "review"
    code = main(["review", "--rig", str(BUNDLED_RIG), "--curves", str(BUNDLED_TAKE),
                 "--bake-frame", "99999", "-o", str(folder), "--quiet"])
    assert code == 2
    assert re.search(r"frame 99999 is not in the take's frames 0\.\.\d+$", capsys.readouterr().err)
    assert not folder.exists()


def test_an_environment_lights_the_turntable_and_the_method_strip(page, tmp_path):
    from facerig.io.images import write_image

    sky = np.zeros((32, 64, 3), np.float32)
    sky[:, 40:56] = 4.0  # bright on the camera's left only (the map's right half)
    env = write_image(tmp_path / "left.exr", sky, bits="32")
    folder = tmp_path / "lit"
    code = main(["review", "--rig", str(BUNDLED_RIG), "--curves", str(BUNDLED_TAKE),
                 "--count", "3", "--size", "96", "--compare", "compound,average",
                 "--env", str(env), "-o", str(folder), "--quiet"])
    assert code == 0
    studio = {p.name: read_image(p) for p in page.parent.glob("compare.*.png")}
    lit = {p.name: read_image(p) for p in folder.glob("compare.*.png")}
    assert studio.keys() == lit.keys() and len(lit) == 1
    (name, strip), = lit.items()
    assert strip.shape == studio[name].shape and np.abs(strip - studio[name]).mean() > 0.02
    frame = read_image(folder / "turntable" / "turntable.0001.png")
    half = frame.shape[1] // 2
    assert frame[:, :half].mean() > frame[:, half:].mean()  # lit from the camera's left
