"""Option values that list things: names (``--shapes a,b``, ``--face-materials
M_Face,M_Lips``) and settings of a parameter set (``--folds spacing=16,depth=0.7``)."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import fields
from typing import Any, TypeVar

from facerig.errors import InputError

__all__ = ["comma_list", "settings_of"]

P = TypeVar("P")


def comma_list(text: str) -> list[str]:
    """An option's ``A,B,C`` as its names, blanks dropped (an argparse ``type``)."""
    return [name.strip() for name in text.split(",") if name.strip()]


def settings_of(params: type[P]) -> Callable[[str], P]:
    """An argparse ``type``: ``NAME=VALUE,...`` as an instance of the dataclass ``params``,
    each VALUE a number of its field's kind (whole where the default is), the rest at
    their defaults; an unknown name, a bad value or one ``params`` refuses is an argument
    error naming it."""
    defaults = {item.name: item.default for item in fields(params)}
    example = "{}={}".format(*next(iter(defaults.items())))

    def parse(text: str) -> P:
        values: dict[str, Any] = {}
        for item in comma_list(text):
            name, equals, value = (part.strip() for part in item.partition("="))
            if not equals:
                raise argparse.ArgumentTypeError(f"{item!r}: expected NAME=VALUE, e.g. {example}")
            if name not in defaults:
                raise argparse.ArgumentTypeError(f"no setting {name!r}; expected one of "
                                                 f"{', '.join(defaults)}")
            whole = isinstance(defaults[name], int)
            try:
                values[name] = int(value) if whole else float(value)
            except ValueError:
                raise argparse.ArgumentTypeError(
                    f"{name}={value}: expected a {'whole number' if whole else 'number'}"
                ) from None
        try:
            return params(**values)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse
