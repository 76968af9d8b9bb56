"""The exceptions facerig raises for bad input, each carrying the exit code the CLI uses."""

from __future__ import annotations

__all__ = ["FacerigError", "InputError"]


class FacerigError(Exception):
    """A failure that is not the user's input (exit code 1)."""

    exit_code = 1


class InputError(FacerigError, ValueError):
    """Bad input: a missing or malformed file, an unknown name, a value out of range (exit code 2).

    The message names what was wrong (the file, the line, the value) and what was expected.
    """

    exit_code = 2
