"""Option values that list things (facerig.cli.lists): names, and NAME=VALUE settings of a
parameter set, each bad one an argument error that names it."""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import pytest

from facerig.autorig.folds import FoldParams
from facerig.autorig.regions import RegionParams
from facerig.cli.lists import comma_list, settings_of
from facerig.errors import InputError


@dataclass(frozen=True)
class Knobs:
    width: float = 1.5
    seed: int = 0

    def __post_init__(self) -> None:
        if self.width <= 0:
            raise InputError(f"width must be above 0, not {self.width!r}")


def test_comma_lists_drop_blanks() -> None:
    assert comma_list(" a, b,,c ,") == ["a", "b", "c"]


def test_settings_set_what_they_name_and_keep_the_rest() -> None:
    parse = settings_of(Knobs)
    assert parse("width=2.25") == Knobs(width=2.25)
    assert parse(" seed = 7 , width=3") == Knobs(width=3.0, seed=7)
    assert isinstance(parse("seed=7").seed, int)
    assert parse("") == Knobs()


@pytest.mark.parametrize("text, message", [
    ("depth=2", "no setting 'depth'; expected one of width, seed"),
    ("width", "'width': expected NAME=VALUE, e.g. width=1.5"),
    ("width=wide", "width=wide: expected a number"),
    ("seed=1.5", "seed=1.5: expected a whole number"),
    ("width=-1", "width must be above 0, not -1.0"),
])
def test_bad_settings_are_argument_errors_naming_them(text: str, message: str) -> None:
    with pytest.raises(argparse.ArgumentTypeError, match=f"^{message}$"):
        settings_of(Knobs)(text)


def test_the_autorig_parameter_sets_refuse_what_they_cannot_use() -> None:
    assert settings_of(FoldParams)("spacing=16,depth=0.7") == FoldParams(spacing=16, depth=0.7)
    assert settings_of(RegionParams)("min_mean=0.03") == RegionParams(min_mean=0.03)
    with pytest.raises(argparse.ArgumentTypeError, match="region merge must be a number "
                                                         "from 0 to 1, not 1.5"):
        settings_of(RegionParams)("merge=1.5")
    with pytest.raises(argparse.ArgumentTypeError, match="region edge .0.6. must be below "
                                                         "core .0.5."):
        settings_of(RegionParams)("edge=0.6")
    with pytest.raises(argparse.ArgumentTypeError, match="fold spacing must be"):
        settings_of(FoldParams)("spacing=nan")
