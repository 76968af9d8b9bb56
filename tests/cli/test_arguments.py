"""Every verb refuses an argument it does not know as it refuses any other: exit 2,
``facerig ERROR: <verb>: unrecognized arguments: ...`` and the verb's own usage line,
before anything runs."""

from __future__ import annotations

import argparse

import pytest

from facerig.cli import build_parser, main


def _verbs() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def _required(verb: argparse.ArgumentParser) -> list[str]:
    """Values for the verb's required arguments, enough to parse (nothing runs)."""
    argv: list[str] = []
    for action in verb._actions:
        if action.required:
            value = str(next(iter(action.choices))) if action.choices else "1"
            argv += [*action.option_strings[:1], value]
    return argv


@pytest.mark.parametrize("name", sorted(_verbs()))
def test_an_unknown_argument_is_refused_by_the_verb(name: str, capsys) -> None:
    verb = _verbs()[name]
    with pytest.raises(SystemExit) as caught:
        main([name, *_required(verb), "--bogus"])
    assert caught.value.code == 2
    err = capsys.readouterr().err
    first, usage = err.split("\n", 1)
    assert first == f"facerig ERROR: {name}: unrecognized arguments: --bogus"
    assert usage.startswith(f"usage: facerig {name} ")
    assert usage == verb.format_usage()


def test_an_unknown_argument_before_the_verb_is_the_top_levels(capsys) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["--bogus", "presets"])
    assert caught.value.code == 2
    assert capsys.readouterr().err.startswith("facerig ERROR: usage: unrecognized arguments: "
                                              "--bogus\nusage: facerig [-h]")
