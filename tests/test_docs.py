"""The manual builds with warnings as errors, and the README's links into it resolve.

``mkdocs build --strict`` fails on a broken link or anchor, a page left out of the
navigation, a cross-reference to an object that no longer exists and an API page naming
a module that is gone, so a rename that the manual does not follow fails here.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path
from urllib.parse import unquote

import pytest

#: The repository: the folder above this file that holds mkdocs.yml, wherever the suite puts it.
ROOT = next(p for p in Path(__file__).resolve().parents if (p / "mkdocs.yml").is_file())
README = ROOT / "README.md"
DOCS = ROOT / "docs"

#: ``[text](target)`` links and ``![alt](target)`` images, outside code.
_LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
_FENCE = re.compile(r"^```.*?^```", re.MULTILINE | re.DOTALL)
_CODE = re.compile(r"`[^`\n]*`")
_HEADING = re.compile(r"^#{1,6} +(.+?) *$", re.MULTILINE)


def _mkdocs() -> list[str]:
    pytest.importorskip("mkdocs", reason="the documentation tools come with the test extra")
    pytest.importorskip("mkdocstrings_handlers.python")
    return [sys.executable, "-m", "mkdocs"]


def _slug(heading: str) -> str:
    """The anchor MkDocs gives a heading (Python-Markdown's toc slugify)."""
    text = _CODE.sub(lambda m: m.group(0)[1:-1], heading)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"[^\w\s-]", "", text).strip().lower()
    return re.sub(r"[-\s]+", "-", text)


def _anchors(page: Path) -> set[str]:
    text = _FENCE.sub("", page.read_text(encoding="utf-8"))
    return {_slug(h) for h in _HEADING.findall(text)}


def _links(markdown: str) -> list[str]:
    text = _FENCE.sub("", markdown)
    text = _CODE.sub("", text)
    return _LINK.findall(text)


def test_manual_builds_strict(tmp_path):
    site = tmp_path / "site"
    result = subprocess.run(
        [*_mkdocs(), "build", "--strict", "--config-file", str(ROOT / "mkdocs.yml"),
         "--site-dir", str(site)],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr[-4000:]
    for page in ("index.html", "conventions.html", "api/engine.html"):
        assert (site / page).is_file(), page
    # the API reference is generated from the docstrings, not left empty
    assert 'id="facerig.engine.LayerStack"' in (site / "api" / "engine.html").read_text()


def test_every_stage_has_an_api_page():
    """Each subpackage (and top-level module) of facerig has its page, and no page names
    one that is gone: a stage added or renamed shows in the API reference."""
    package = ROOT / "facerig"
    stages = {p.stem for p in package.glob("*.py") if not p.name.startswith("_")}
    stages |= {p.name for p in package.iterdir() if (p / "__init__.py").is_file()}
    pages = {p.stem: p.read_text(encoding="utf-8") for p in (DOCS / "api").glob("*.md")}
    pages.pop("index", None)
    assert set(pages) == stages
    for name, text in pages.items():
        assert f"::: facerig.{name}" in text, name


#: A dotted name of facerig in the text (``facerig.maps.blend.blend_stack``), and the names
#: a Python example imports (``from facerig.engine import Compositor, LayerStack``).
_DOTTED = re.compile(r"\bfacerig(?:\.[A-Za-z_]\w*)+")
_FROM = re.compile(r"^from (facerig[\w.]*) import ([\w, ]+)", re.MULTILINE)
_STAGE_DOTTED = re.compile(r"`([a-z]+(?:\.[A-Za-z_]\w*)+)`")
_STAGES = {p.name for p in (ROOT / "facerig").iterdir() if (p / "__init__.py").is_file()}
_STAGES |= {p.stem for p in (ROOT / "facerig").glob("*.py") if not p.stem.startswith("_")}
#: Endings that make ``demo.csv`` a file, not a name.
_FILE_TYPES = {"anim", "csv", "yaml", "yml", "json", "gltf", "glb", "png", "exr", "tif",
               "tiff", "tga", "obj", "ply", "py", "md", "mp4", "gif", "hlsl", "glsl",
               "gdshader", "dds", "html", "txt"}


def _named_in_text() -> set[tuple[str, str]]:
    found = set()
    for page in [README, *sorted(DOCS.rglob("*.md"))]:
        text = page.read_text(encoding="utf-8")
        where = page.relative_to(ROOT).as_posix()
        found |= {(m.group(0), where) for m in _DOTTED.finditer(text)}
        # a name written from its stage on (`io.files.TEXT_LIMIT`, in the limits table)
        found |= {(f"facerig.{m.group(1)}", where) for m in _STAGE_DOTTED.finditer(text)
                  if m.group(1).split(".")[0] in _STAGES
                  and m.group(1).rsplit(".", 1)[-1] not in _FILE_TYPES}
        for m in _FROM.finditer(text):
            found |= {(f"{m.group(1)}.{n.strip()}", where) for n in m.group(2).split(",")}
    return found


def test_every_object_the_manual_names_exists():
    """A module, function or class the README or a page names in its text or in an
    example (not only in an API cross-reference) exists under that name."""
    griffe = pytest.importorskip("griffe")
    package = griffe.load("facerig", search_paths=[str(ROOT)], allow_inspection=False)
    missing = []
    for name, where in sorted(_named_in_text()):
        node = package
        try:
            for part in name.split(".")[1:]:
                node = node.members[part]
        except (KeyError, griffe.AliasResolutionError, griffe.CyclicAliasError):
            missing.append(f"{where}: {name}")
    assert not missing, "names that facerig no longer has:\n" + "\n".join(missing)


#: A repository path written in code (``tests/integration/test_layering.py``, ``maps/head.obj``); one with
#: a pattern in it (``maps/layers/<layer>_normal.png``, ``####``) is a template, not a path.
_PATH = re.compile(r"`((?:facerig|tests|tools|configs|maps|docs)/[^`\s]*)`")
_TEST_FILE = re.compile(r"`(test_\w+\.py)`")


def test_every_file_the_manual_names_exists():
    missing = []
    for page in [README, *sorted(DOCS.rglob("*.md"))]:
        for path in _PATH.findall(page.read_text(encoding="utf-8")):
            if not any(c in path for c in "{}<>*#") and not (ROOT / path).exists():
                missing.append(f"{page.relative_to(ROOT).as_posix()}: {path}")
        # a test file named alone (`test_blend.py`) is somewhere under tests/
        for name in _TEST_FILE.findall(page.read_text(encoding="utf-8")):
            if not any((ROOT / "tests").rglob(name)):
                missing.append(f"{page.relative_to(ROOT).as_posix()}: {name}")
    assert not missing, "files the manual names that are not there:\n" + "\n".join(missing)


#: A citation of a section of the conventions in the code: ``docs/conventions.md, "Weights"``
#: or ``docs/conventions.md ("Normal maps", "Blend methods")``, over line breaks.
_CITATION = re.compile(r'docs/conventions\.md[^"\n]{0,12}?((?:"[^"]+"(?:,\s*)?)+)')


def test_sections_the_code_cites_exist():
    sections = {_slug(h) for h in _HEADING.findall((DOCS / "conventions.md").read_text())}
    missing = []
    for folder in ("facerig", "tests", "tools"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            # one line of text: comment and docstring line breaks removed
            text = re.sub(r"\n\s*(?:#:?\s*)?", " ", path.read_text(encoding="utf-8"))
            for cited in _CITATION.findall(text):
                missing += [f"{path.relative_to(ROOT)}: {name!r}"
                            for name in re.findall(r'"([^"]+)"', cited)
                            if _slug(name) not in sections]
    assert not missing, "sections of docs/conventions.md that do not exist:\n" + \
        "\n".join(missing)


def test_the_settings_the_manual_lists_are_the_commands(capsys):
    """The block of docs/gamekit.md marked as ``facerig presets --settings`` is what that
    command prints: the settings live in one list, and the manual copies its output."""
    from facerig.cli import main

    text = (DOCS / "gamekit.md").read_text(encoding="utf-8")
    marker = "<!-- facerig presets --settings"
    assert marker in text
    block = re.search(r"```\n(.*?)\n```", text[text.index(marker):], re.DOTALL).group(1)
    assert main(["presets", "--settings"]) == 0
    assert block == capsys.readouterr().out.rstrip("\n")


def test_every_method_and_mode_has_its_row():
    """The method and mode tables of the manual name every record of the registries, and
    no other."""
    from facerig.maps.blend import METHODS
    from facerig.maps.modes import MODES

    def rows(page: str, heading: str) -> set[str]:
        text = (DOCS / page).read_text(encoding="utf-8")
        section = text[text.index(heading):]
        section = section[:section.find("\n#", 1) if "\n#" in section[1:] else None]
        return set(re.findall(r"^\| `(\w+)`", section, re.MULTILINE))

    assert rows("conventions.md", "## Blend methods") == set(METHODS)
    assert rows("blend-methods.md", "## `facerig methods`") == set(METHODS)
    assert rows("conventions.md", "## Colour modes and linear light") == set(MODES)


def test_readme_links_resolve():
    text = README.read_text(encoding="utf-8")
    broken = []
    into_docs = 0
    for target in _links(text):
        if re.match(r"^[a-z]+:", target):  # http:, https:, mailto:
            continue
        path, _, anchor = target.partition("#")
        if not path:
            if anchor and _slug(unquote(anchor)) not in _anchors(README):
                broken.append(target)
            continue
        file = (ROOT / unquote(path)).resolve()
        if not file.exists():
            broken.append(target)
            continue
        if file.is_relative_to(DOCS):
            into_docs += 1
        if anchor and file.suffix == ".md" and anchor not in _anchors(file):
            broken.append(target)
    assert not broken, f"README links that do not resolve: {broken}"
    assert into_docs, "the README links into no page of the manual"


@pytest.mark.parametrize("heading", ["`facerig blend`", "Curve semantics (Maya's)",
                                     "`facerig testmaps`, `facerig compare`, `facerig demo`",
                                     "Game assets: `facerig prepare`", "Two commands"])
def test_slug_is_the_one_mkdocs_makes(heading):
    toc = pytest.importorskip("markdown.extensions.toc")
    rendered = heading.replace("`", "")
    assert _slug(heading) == toc.slugify(rendered, "-")


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_images_the_readme_shows_are_tracked():
    """A picture the README shows must be in the repository, not only on this disk."""
    shown = [t for t in _links(README.read_text(encoding="utf-8"))
             if t.startswith("docs/") and t.rsplit(".", 1)[-1] in ("png", "gif", "jpg")]
    listed = subprocess.run(["git", "ls-files", "--", *shown], cwd=ROOT, capture_output=True,
                            text=True)
    if listed.returncode != 0:
        pytest.skip("not a git checkout")
    assert sorted(listed.stdout.split()) == sorted(set(shown))
