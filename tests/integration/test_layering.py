"""The package layout holds: each stage imports only the stages beneath it, no module-level
import cycles, every stage says what it may import, and start-up stays light."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import facerig

PACKAGE = Path(facerig.__file__).parent
BELOW_ENGINE = {"errors", "maps", "io", "curves", "rig", "engine"}
#: What each stage may import of facerig, besides itself (docs/conventions.md,
#: "Package layout").
ALLOWED: dict[str, set[str]] = {
    "errors": set(),
    "maps": {"errors"},
    "io": {"errors", "maps"},
    "curves": {"errors", "maps", "io"},
    "rig": {"errors", "maps", "io", "curves"},
    "engine": {"errors", "maps", "io", "curves", "rig"},
    "heads": {"errors", "maps", "io", "curves"},
    "gl": {"errors"},
    "workers": {"errors"},
    "batch": BELOW_ENGINE | {"workers", "heads"},
    "review": BELOW_ENGINE | {"gl", "workers", "heads"},
    "gamekit": BELOW_ENGINE | {"gl", "heads"},
    "paper": BELOW_ENGINE | {"gl", "workers", "heads", "batch", "review", "gamekit"},
    "demo": BELOW_ENGINE | {"gl", "workers", "heads", "batch", "review", "gamekit", "paper"},
    "autorig": {"errors", "maps", "io", "curves", "rig", "heads"},
    "blender": BELOW_ENGINE | {"heads"},
}
HEAVY = ("trimesh", "pyrender", "matplotlib", "OpenImageIO", "numba", "dask", "distributed",
         "scipy", "imageio_ffmpeg", "meshoptimizer")


def _modules() -> dict[str, Path]:
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        found[".".join(parts)] = path
    return found


def _imports(path: Path, name: str) -> list[tuple[str, bool]]:
    """The facerig modules ``path`` imports, each with whether it is at module level."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    top = {id(node) for node in tree.body}
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1]
                                + ([base] if base else []))
            targets = [base] + [f"{base}.{alias.name}" for alias in node.names]
        else:
            continue
        for target in targets:
            if target == "facerig" or target.startswith("facerig."):
                found.append((target, id(node) in top))
    return found


def _stage(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _wrong_imports(name: str, path: Path, modules: dict[str, Path]) -> list[str]:
    """The imports of module ``name`` (at ``path``) that its stage may not make."""
    stage = _stage(name)
    if stage in ("", "__main__", "cli"):
        return []
    wrong = []
    for target, _ in _imports(path, name):
        other = _stage(target)
        if other and other != stage and f"facerig.{other}" in modules \
                and other not in ALLOWED[stage] or other == "cli":
            wrong.append(f"{name} imports {target}")
    return wrong


def test_each_stage_imports_only_what_its_docstring_allows():
    modules = _modules()
    assert [w for name, path in modules.items() for w in _wrong_imports(name, path, modules)] == []


def test_nothing_outside_the_cli_imports_it():
    importers = {name for name, path in _modules().items()
                 for target, _ in _imports(path, name) if _stage(target) == "cli"}
    assert {name for name in importers if _stage(name) not in ("cli", "__main__")} == set()


def test_no_module_level_import_cycles():
    modules = _modules()
    graph = {name: {target for target, top in _imports(path, name) if top and target in modules
                    and target != name} for name, path in modules.items()}
    # a package's __init__ importing its own modules is how it re-exports them
    for name in graph:
        graph[name] = {t for t in graph[name] if not t.startswith(name + ".")}
    state: dict[str, int] = {}
    cycles = []

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append(trail[trail.index(nxt):] + [nxt] if nxt in trail else [node, nxt])
            elif nxt not in state:
                visit(nxt, trail + [nxt])
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert cycles == []


def test_every_stage_says_what_it_may_import():
    for stage in ALLOWED:
        if stage == "errors":
            continue
        module = PACKAGE / f"{stage}.py"
        path = module if module.exists() else PACKAGE / stage / "__init__.py"
        doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
        assert "May import" in doc, f"{path.relative_to(PACKAGE.parent)} does not say what it may import"


def test_the_rules_catch_a_wrong_import(tmp_path):
    """The checker itself: a module of maps importing the rig is found."""
    bad = tmp_path / "bad.py"
    bad.write_text("from facerig.rig import load_rig\nfrom facerig.gl import GLContext\n")
    assert _wrong_imports("facerig.maps.bad", bad, _modules()) == [
        "facerig.maps.bad imports facerig.rig", "facerig.maps.bad imports facerig.rig.load_rig",
        "facerig.maps.bad imports facerig.gl", "facerig.maps.bad imports facerig.gl.GLContext"]
    assert _wrong_imports("facerig.review.bad", bad, _modules()) == []


def test_startup_loads_no_heavy_library():
    """``facerig methods`` and ``facerig --help`` import none of the heavy backends."""
    for argv in (["methods"], ["--help"]):
        run = subprocess.run([sys.executable, "-X", "importtime", "-m", "facerig", *argv],
                             capture_output=True, text=True, check=True,
                             env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})
        loaded = {line.split("|")[-1].strip().split(".")[0]
                  for line in run.stderr.splitlines() if line.startswith("import time:")}
        assert sorted(loaded & set(HEAVY)) == [], argv
