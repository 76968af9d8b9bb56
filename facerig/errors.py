"""The exceptions facerig raises, each carrying the exit code the CLI uses, and the way
messages place a problem (``FILE:LINE:COLUMN``) and suggest a name."""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["FacerigError", "InputError", "located", "did_you_mean"]


class FacerigError(Exception):
    """A failure that is not the user's input (exit code 1)."""

    exit_code = 1


class InputError(FacerigError, ValueError):
    """Bad input: a missing or malformed file, an unknown name, a value out of range (exit code 2).

    The message names what was wrong (the file, the line, the value) and what was expected.
    """

    exit_code = 2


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
