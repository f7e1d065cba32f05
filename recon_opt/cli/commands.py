"""The ``recon-opt`` commands: argparse subcommands over the library, no logic of their own.

One module a command (``survey``, ``mission``, ``export`` with ``check``, ``solve``, ``study``);
:func:`recon_opt.cli.main` installs the signal handlers and then calls :func:`run`.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import os
import sys
import threading
from collections.abc import Sequence
from typing import NoReturn

from recon_opt import __version__
from recon_opt.cli import export, mission, solve, study, survey
from recon_opt.cli.shared import INTERRUPTED_EXIT
from recon_opt.formats.extras import MissingExtraError
from recon_opt.models import ReconInputError

__all__ = ["INTERRUPTED_EXIT", "parser", "run"]


class _Parser(argparse.ArgumentParser):
    """argparse's parser with its complaints in one line, as the commands' own errors are
    (the usage is one ``--help`` away)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"recon-opt: error: {message} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    """The command line's parser."""
    p = _Parser(
        prog="recon-opt",
        description="Plan autonomous underwater reconnaissance: find a safe corridor.",
    )
    p.add_argument("--version", action="version", version=f"recon-opt {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for build in (
        survey.add_parser,
        mission.add_parser,
        export.add_export_parser,
        export.add_check_parser,
        solve.add_parser,
        study.add_parser,
    ):
        build(sub)
    return p


def run(
    argv: Sequence[str] | None, stop: threading.Event, working: threading.Event | None = None
) -> int:
    """Parse ``argv`` and run its command; ``stop`` is the flag the signals set, and
    ``working`` is set when the command starts its work (from then on a signal only sets
    ``stop``).

    Returns the exit status: 0 ok, 1 a solve without a path, an invalid plan, a replay
    that differs or an output that could not be written (one line on standard error), 2 bad
    input or a feature whose extra is not installed (one line on standard error), 130
    interrupted, 141 a closed pipe.
    """
    try:
        args = parser().parse_args(argv)
    except SystemExit as exc:  # argparse has printed its message (help, version, a complaint)
        code = int(exc.code or 0)
        return code if _stdout_flushes() else 1
    if stop.is_set():
        return INTERRUPTED_EXIT
    args.stop = stop
    if working is not None:
        working.set()
    try:
        status = int(args.func(args))
        sys.stdout.flush()  # a full disk behind standard output is an error of this command
    except (ReconInputError, MissingExtraError) as exc:
        print(f"recon-opt: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader went away (``| head``): stop quietly, as other command-line tools do
        _stdout_to_devnull()
        return 141  # 128 + SIGPIPE, what a shell reports for such a pipe
    except OSError as exc:  # a full disk, a read-only file system, an output gone away
        if exc.errno not in _OUTPUT_FAULTS:
            raise
        if exc.filename is None:  # outputs' errors name their file: this is standard output's
            _stdout_to_devnull()
            print(
                f"recon-opt: error: cannot write standard output: {_reason(exc)} (what it "
                "holds is incomplete)",
                file=sys.stderr,
            )
        else:
            print(
                f"recon-opt: error: cannot write {str(exc.filename)!r}: {_reason(exc)} (no "
                "output is left half-written)",
                file=sys.stderr,
            )
        return 1
    return status


_OUTPUT_FAULTS = frozenset(
    {
        errno.ENOSPC,
        errno.EDQUOT,
        errno.EFBIG,
        errno.EROFS,
        errno.EIO,
        errno.EACCES,
        errno.EPERM,
        errno.ENOENT,
        errno.ENOTDIR,
        errno.EISDIR,
    }
)
"""What the environment does to an output written after its checks (a disk that fills, a
folder removed or made read-only meanwhile): one line, not a traceback."""


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc) or type(exc).__name__


def _stdout_flushes() -> bool:
    """Whether what is buffered for standard output can be written; if not, standard output
    goes nowhere from here on, so that the interpreter's last flush cannot fail again."""
    try:
        sys.stdout.flush()
    except OSError:
        _stdout_to_devnull()
        return False
    return True


def _stdout_to_devnull() -> None:
    """Standard output from here on goes nowhere, so that the interpreter's last flush of
    what is still buffered for it cannot fail again."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    with contextlib.suppress(OSError, ValueError):  # a stream without a descriptor of its own
        os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)
