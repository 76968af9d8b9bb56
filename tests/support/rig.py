"""Rigs written in a test: :func:`rig_of` parses dedented YAML as a rig file would be."""

from __future__ import annotations

import textwrap
from pathlib import Path

from facerig.rig import Rig, parse_rig


def rig_of(text: str, path: str | Path = "rig.yaml") -> Rig:
    return parse_rig(textwrap.dedent(text).lstrip("\n"), path)
