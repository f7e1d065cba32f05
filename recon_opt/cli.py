"""The ``recon-opt`` command line's entry point: signals first, then the commands.

SIGINT and SIGTERM are handled before anything heavy is imported: until a command starts
its work they end the program at once (status 130); from then on they only set a stop flag,
which every solve and mission asks: the command stops within a second or two, prints what it
has, writes no half file, and exits with 130.  The commands are in :mod:`recon_opt.commands`.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Sequence

from recon_opt.solver.interrupt import signals_set

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 2 bad input, 130 interrupted).

    Examples
    --------
    >>> main(["survey", "--n", "2"])
    2
    """
    stop, working = threading.Event(), threading.Event()
    with signals_set(stop, working=working):
        from recon_opt.commands import run

        return run(argv, stop, working)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
