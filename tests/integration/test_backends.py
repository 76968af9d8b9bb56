"""Optional backends fail one way, in every stage that uses one: :class:`MissingBackend`
(exit 1) names the feature, the module and the install command, and only when the feature
is used. A backend is made absent for real: a child process puts None in ``sys.modules``
for it, so its import fails as it would on a machine without it. The error itself:
test_errors.py."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from support.bake import write_rig
from support.gamekit import make_config


def _absent(modules: tuple[str, ...], code: str) -> subprocess.CompletedProcess:
    """Run ``code`` in a fresh interpreter in which ``modules`` cannot be imported."""
    hide = "".join(f"sys.modules[{name!r}] = None; " for name in modules)
    return subprocess.run([sys.executable, "-c", f"import sys; {hide}{code}"],
                          capture_output=True, text=True, timeout=300)


def test_bake_without_dask_fails_with_the_hint_and_writes_nothing(tmp_path: Path) -> None:
    rig, keys = write_rig(tmp_path, size=8)
    out = tmp_path / "out"
    out.mkdir()
    argv = [str(rig), str(keys), "-o", str(out / "f.####.png"), "--frames", "1-3", "-q"]
    done = subprocess.run([sys.executable, "-m", "facerig", "bake", *argv],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    run = _absent(("dask", "distributed"), "from facerig.cli import main; "
                  f"sys.exit(main(['bake', *{argv!r}, '--dask', 'local']))")
    assert run.returncode == 1, run.stderr
    assert run.stderr.strip() == (
        "facerig ERROR: bake: bake --dask needs distributed, which is not available (import "
        "of distributed halted; None in sys.modules); install it with "
        "`pip install 'facerig[farm]'`")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_dds_without_etcpak_fails_when_written_not_when_imported(tmp_path: Path) -> None:
    run = _absent(("etcpak",), "import numpy as np; from facerig.gamekit import dds; "
                  "print('imported'); dds.compress(np.zeros((4, 4, 3)), 'bc1')")
    assert run.stdout == "imported\n"
    assert "facerig.errors.MissingBackend: DDS output needs etcpak, which is not available" \
           in run.stderr
    assert run.stderr.rstrip().endswith("install it with `pip install etcpak`")


def _prepare_without_etcpak(config: Path) -> subprocess.CompletedProcess:
    return _absent(("etcpak",), "from facerig.cli import main; "
                   f"sys.exit(main(['prepare', {str(config)!r}, '--quiet']))")


def test_prepare_of_bc5_normals_needs_no_etcpak(tmp_path: Path) -> None:
    """BC5 is facerig's own encoder (gamekit/bc4.py): a config whose DDS are only normals
    is prepared on a machine without etcpak."""
    run = _prepare_without_etcpak(make_config(tmp_path, "dds: [normal]\n"))
    assert run.returncode == 0, run.stderr
    written = sorted(p.name for p in (tmp_path / "out").glob("*.dds"))
    assert written == ["tiny_base_normal.dds", "tiny_brow_layer.dds", "tiny_brow_normal.dds",
                       "tiny_cheek_layer.dds", "tiny_cheek_normal.dds"]
    for name in written:
        raw = (tmp_path / "out" / name).read_bytes()
        assert raw[:4] == b"DDS " and raw[84:88] == b"ATI2", name


@pytest.mark.parametrize("kinds", ["[normal, colour]", "{mask: bc7}"])
def test_prepare_of_etcpak_formats_without_it_fails_with_the_hint_and_writes_nothing(
        tmp_path: Path, kinds: str) -> None:
    run = _prepare_without_etcpak(make_config(tmp_path, f"dds: {kinds}\n"))
    assert run.returncode == 1, run.stderr
    assert "DDS output needs etcpak, which is not available" in run.stderr
    assert run.stderr.rstrip().endswith("install it with `pip install etcpak`")
    assert not (tmp_path / "out").exists()


def test_the_cli_imports_no_optional_backend() -> None:
    run = _absent((), "import facerig.cli; facerig.cli.build_parser(); "
                  "print(sorted(m for m in ('dask', 'distributed', 'etcpak', 'pyrender', "
                  "'OpenGL') if m in sys.modules))")
    assert run.stdout == "[]\n", run.stderr
