"""Option values that list names: ``--shapes a,b``, ``--face-materials M_Face,M_Lips``."""

from __future__ import annotations

__all__ = ["comma_list"]


def comma_list(text: str) -> list[str]:
    """An option's ``A,B,C`` as its names, blanks dropped (an argparse ``type``)."""
    return [name.strip() for name in text.split(",") if name.strip()]
