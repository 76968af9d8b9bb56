"""The ``facerig`` command: parses arguments and calls the library; holds no maths."""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from collections.abc import Sequence

from facerig import __version__
from facerig.cli import autorig, batch, blender, demo, gamekit, heads, maps, paper, review, rig
from facerig.errors import FacerigError
from facerig.io.files import inputs_kept, staged

__all__ = ["main", "build_parser"]

# Each module adds its verbs with register(subparsers); adding a group is one line here.
COMMAND_GROUPS = (maps, paper, rig, heads, batch, review, demo, gamekit, blender, autorig)


class _Parser(argparse.ArgumentParser):
    """Argument errors read as every other error, ``facerig ERROR: <verb>: ...`` (exit 2),
    with the usage line after it: the verb's, for an argument the verb does not know too
    (argparse leaves those to the top level, whose usage says nothing of the verb)."""

    def parse_known_args(self, args: Sequence[str] | None = None,
                         namespace: argparse.Namespace | None = None
                         ) -> tuple[argparse.Namespace, list[str]]:
        namespace, extras = super().parse_known_args(args, namespace)
        if extras and " " in self.prog:  # a verb's parser
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return namespace, extras

    def error(self, message: str) -> None:
        verb = self.prog.split()[-1] if " " in self.prog else "usage"
        sys.stderr.write(f"facerig ERROR: {verb}: {message}\n")
        self.print_usage(sys.stderr)
        raise SystemExit(2)


class _Terminated(KeyboardInterrupt):
    """SIGTERM (render farms, ``timeout``) ends a verb as Ctrl-C does: cleaned up."""


def _terminate(signum: int, frame: object) -> None:
    raise _Terminated()


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="facerig", description="Expression-driven facial wrinkle animation.")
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
    # a verb's outputs land together or not at all, unless it writes as it goes (a bake)
    is_staged = getattr(args, "staged", True)
    outputs = staged() if is_staged else contextlib.nullcontext()
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        with outputs, inputs_kept():  # no verb writes over a file it reads
            args.func(args)
    except FacerigError as exc:
        print(f"facerig ERROR: {args.verb}: {exc}", file=sys.stderr)
        return exc.exit_code
    except (RecursionError, MemoryError) as exc:  # a reader met an input past every limit
        print(f"facerig ERROR: {args.verb}: an input is too large or too deeply nested to "
              f"read ({type(exc).__name__})", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        what = "terminated" if isinstance(exc, _Terminated) else "interrupted"
        kept = "nothing was written" if is_staged else "the files it finished are kept"
        print(f"facerig ERROR: {args.verb}: {what}; {kept}", file=sys.stderr)
        return 128 + (signal.SIGTERM if isinstance(exc, _Terminated) else signal.SIGINT)
    finally:
        signal.signal(signal.SIGTERM, previous)
    return 0
