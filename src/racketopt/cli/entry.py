"""The entry point of the ``racketopt`` command: arguments in, one line per problem, exit codes out.

Exit codes (:mod:`racketopt.errors`): 0 success, 2 bad input (config or arguments),
3 the solver did not succeed, 1 anything unexpected.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

from ..version import __version__
from ..errors import (BAD_INPUT_ERRORS, EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK, EXIT_SOLVER, EXIT_UNEXPECTED,
                      IntegrationError, error_line)
from ..simulation.interrupts import interruptible
from .commands import COMMANDS


class _Parser(argparse.ArgumentParser):
    """argparse with bad arguments reported as one line (exit code 2)."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"racketopt: error: {message} (see racketopt --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of all subcommands (from :data:`~racketopt.cli.commands.COMMANDS`)."""
    parser = _Parser(
        prog="racketopt", description="Tennis-racket design by optimisation of the racket-ball impact model.")
    parser.add_argument("--version", action="version", version=f"racketopt {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)
    for command in COMMANDS:
        p = sub.add_parser(command.name, help=command.help)
        command.setup(p)
        p.set_defaults(func=command.handler)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``racketopt`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings():
            if not os.environ.get("RACKETOPT_DEBUG"):  # numpy's and matplotlib's notes are not the run's result
                warnings.simplefilter("ignore", RuntimeWarning)
                warnings.filterwarnings("ignore", category=UserWarning, module="matplotlib")
            with interruptible():  # a Ctrl-C lost in compiled code stops the run at its next compiled call
                return args.func(args)
    except BAD_INPUT_ERRORS as exc:
        print(f"racketopt: error: {error_line(str(exc))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except IntegrationError as exc:  # the files of the run, where it has any, say so too
        print(f"racketopt: failed: {error_line(str(exc))}", file=sys.stderr)
        return EXIT_SOLVER
    except KeyboardInterrupt as exc:  # racketopt.errors.Interrupted says what it kept
        kept = getattr(exc, "message", "")
        print(f"racketopt: interrupted{': ' + error_line(kept) if kept else ''}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader went away (``racketopt spec ... | head``): nothing to tell it
        sys.stdout = open(os.devnull, "w")  # no second error when Python flushes stdout at exit
        return EXIT_OK
    except Exception as exc:  # anything unexpected: one line, the traceback on request
        if os.environ.get("RACKETOPT_DEBUG"):
            raise
        print(f"racketopt: unexpected error: {type(exc).__name__}: {error_line(str(exc))} "
              f"(set RACKETOPT_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_UNEXPECTED


def run() -> None:
    """The console script: :func:`main`'s exit code as the process's.

    After Ctrl-C, once the run has said what it kept, the interpreter's exit hooks still shut down
    a worker pool the interrupt cut short; ``concurrent.futures`` can then report its wake-up pipe
    closed under it ("Exception ignored in: <module 'threading'>", a traceback). That report is
    about the teardown, not the run: it is dropped, and the hooks still run (the pool's processes
    and semaphores are cleaned up).
    """
    try:
        code = main()
    except KeyboardInterrupt:  # before the command began (its arguments were being read)
        print("racketopt: interrupted", file=sys.stderr)
        code = EXIT_INTERRUPTED
    if code == EXIT_INTERRUPTED:
        sys.unraisablehook = lambda _unraisable: None
    sys.exit(code)


if __name__ == "__main__":
    run()
