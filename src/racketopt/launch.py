"""The ``racketopt`` command's first step: a Ctrl-C while the command loads is one line, exit 130.

:mod:`racketopt.cli.entry` loads CasADi and every layer, which takes a second or two; a Ctrl-C
in that time would otherwise end in Python's traceback. Nothing has been computed or written yet.
"""

import sys

from .errors import EXIT_INTERRUPTED


def run() -> None:
    """Load the command line and run it (:func:`racketopt.cli.entry.run`)."""
    try:
        from .cli.entry import run as run_command
    except KeyboardInterrupt:
        print("racketopt: interrupted (while loading; nothing was run)", file=sys.stderr)
        sys.exit(EXIT_INTERRUPTED)
    run_command()
