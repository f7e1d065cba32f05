"""The ``recon-opt`` command line's entry point: signals first, then the commands.

SIGINT and SIGTERM are handled before anything heavy is imported: until a command starts
its work they end the program at once (status 130); from then on they only set a stop flag,
which every solve and mission asks: the command stops within a second or two, prints what it
has, writes no half file, and exits with 130.  Once the command has finished, the program
(:func:`entry`) ignores them while it flushes its output and exits with the command's status.
The commands are in :mod:`recon_opt.cli.commands`.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Sequence

from recon_opt.solver.interrupt import signals_set

__all__ = ["EARLY_STOP_NOTE", "entry", "main"]

EARLY_STOP_NOTE = b"recon-opt: interrupted before the command started: nothing was done\n"
"""What the program says when a signal ends it before its command started its work."""


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 2 bad input, 130 interrupted).

    Examples
    --------
    >>> main(["survey", "--n", "2"])
    2
    """
    stop, working = threading.Event(), threading.Event()
    with signals_set(stop, working=working, early_note=EARLY_STOP_NOTE):
        from recon_opt.cli.commands import run

        return run(argv, stop, working)


def entry() -> None:
    """The program (``recon-opt``, ``python -m recon_opt``): :func:`main` on ``sys.argv``.

    SIGINT and SIGTERM are ignored outside :func:`main`, whose handlers come back to that when
    it returns: a signal that comes after the command has finished, while the interpreter
    flushes the output and shuts down, does not kill the program by the signal (status −2);
    the program exits with the command's status.
    """
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_IGN)
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    entry()
