"""The ``facerig`` command: parses arguments and calls the library; holds no maths."""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence

from facerig import __version__
from facerig.cli import batch, demo, gamekit, maps, paper, review, rig
from facerig.errors import FacerigError

__all__ = ["main", "build_parser"]

# Each module adds its verbs with register(subparsers); adding a group is one line here.
COMMAND_GROUPS = (maps, paper, rig, batch, review, demo, gamekit)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="facerig", description="Expression-driven facial wrinkle animation."
    )
    parser.add_argument("--version", action="version", version=f"facerig {__version__}")
    subparsers = parser.add_subparsers(dest="verb", metavar="VERB", required=True)
    for group in COMMAND_GROUPS:
        group.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        try:
            return _run(argv)
        finally:
            sys.stdout.flush()  # a closed pipe shows here rather than at exit
    except BrokenPipeError:
        # The reader went away (`facerig validate rig.yaml | head -1`): stop quietly, with
        # the status of a process ended by SIGPIPE, as Unix tools do.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 128 + signal.SIGPIPE


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.func(args)
    except FacerigError as exc:
        print(f"facerig ERROR: {args.verb}: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print(f"facerig ERROR: {args.verb}: interrupted", file=sys.stderr)
        return 1
    return 0
