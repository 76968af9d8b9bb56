"""A griffe extension for the API reference: the docstrings' Sphinx roles as code.

facerig's docstrings name other objects the Sphinx way, ``:func:`~facerig.maps.normals.
to_hemisphere``` or ``:data:`MAX_KEYS```; Markdown would show the role's name before the
code. This extension rewrites each role as the code it names (``~`` keeps the last part
of the dotted name, as Sphinx shows it). mkdocs.yml loads it for mkdocstrings.
"""

from __future__ import annotations

import re

import griffe

_ROLE = re.compile(r":(?:func|class|data|mod|meth|attr|exc|obj|const):`(~?)([^`]+)`")


def _as_code(match: re.Match[str]) -> str:
    short, name = match.groups()
    return f"`{name.rsplit('.', 1)[-1] if short else name}`"


def convert(text: str) -> str:
    """``text`` with every Sphinx cross-reference role written as inline code."""
    return _ROLE.sub(_as_code, text)


class SphinxRoles(griffe.Extension):
    """Rewrite the roles in every docstring griffe loads."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: object) -> None:
        if obj.docstring is not None:
            obj.docstring.value = convert(obj.docstring.value)
