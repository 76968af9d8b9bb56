"""The exceptions facerig raises, each carrying the exit code the CLI uses, and the way
messages place a problem (``FILE:LINE:COLUMN``) and suggest a name.

Optional backends (Dask, pyrender and OpenGL, etcpak) fail one way: :func:`require`
imports one inside the function that needs it and raises :class:`MissingBackend`, which
names the feature, the module and the install command, only when the feature is used
(trimesh's ``exceptions.ExceptionWrapper`` does the same).
"""

from __future__ import annotations

import difflib
import importlib
from collections.abc import Iterable
from types import ModuleType

__all__ = ["FacerigError", "InputError", "MissingBackend", "INSTALL_HINTS", "require",
           "located", "did_you_mean"]

#: The command that installs each optional backend, by top-level module name.
INSTALL_HINTS = {
    "distributed": "pip install 'facerig[farm]'",
    "dask": "pip install 'facerig[farm]'",
    "etcpak": "pip install etcpak",
    "pyrender": "pip install pyrender",
    "OpenGL": "sudo apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libxrender1",
    "chromium": "sudo apt-get install -y chromium",
}


class FacerigError(Exception):
    """A failure that is not the user's input (exit code 1)."""

    exit_code = 1


class InputError(FacerigError, ValueError):
    """Bad input: a missing or malformed file, an unknown name, a value out of range (exit code 2).

    The message names what was wrong (the file, the line, the value) and what was expected.
    """

    exit_code = 2


class MissingBackend(FacerigError):
    """A feature's optional backend is not installed or cannot start (exit code 1: the
    machine lacks it, the user's input is fine). The message names the feature, the
    module, why it failed and the command that installs it."""

    def __init__(self, feature: str, module: str, reason: object = None, *,
                 hint: str | None = None) -> None:
        self.feature, self.module = feature, module
        self.hint = hint or INSTALL_HINTS.get(module.split(".")[0], f"pip install {module}")
        why = f" ({reason})" if reason else ""
        super().__init__(f"{feature} needs {module}, which is not available{why}; "
                         f"install it with `{self.hint}`")


def require(module: str, feature: str, *, hint: str | None = None) -> ModuleType:
    """``module`` imported, or :class:`MissingBackend` for ``feature`` naming it and the
    install ``hint`` (by default the one :data:`INSTALL_HINTS` holds for it).

    A shared library the module loads that is missing (OpenGL's) counts as missing too.
    """
    try:
        return importlib.import_module(module)
    except (ImportError, OSError) as exc:
        raise MissingBackend(feature, module, exc, hint=hint) from exc


def located(source: object, line: int | None = None, column: int | None = None) -> str:
    """Where a problem is, as every message in facerig writes it: ``FILE:LINE:COLUMN``,
    with the line and column left off when unknown (the compiler convention editors read)."""
    where = str(source)
    if line:
        where += f":{line}"
        if column:
            where += f":{column}"
    return where


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """A ``; did you mean X?`` hint for an unknown name (any case), or an empty string."""
    pool = {c.lower(): c for c in candidates}
    close = difflib.get_close_matches(name.lower(), list(pool), n=1, cutoff=0.6)
    return f"; did you mean {pool[close[0]]!r}?" if close else ""
