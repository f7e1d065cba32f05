"""Which code ran: the package version and, from a git checkout, its commit.

A study's store may be filled over days in which the code changes while the package version
does not; each row records the code that produced it, so that a report can say when a store
mixes code.
"""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

from recon_opt import __version__

__all__ = ["code_version"]


@functools.cache
def code_version() -> str:
    """``<version>+g<commit>`` (``.dirty`` when the package's files differ from that commit) from
    a git checkout, else the package version alone.

    Examples
    --------
    >>> from recon_opt import __version__
    >>> code_version().startswith(__version__)
    True
    """
    here = Path(__file__).resolve().parent

    def git(*args: str) -> str:
        done = subprocess.run(
            ["git", "-C", str(here), *args], capture_output=True, text=True, timeout=10
        )
        if done.returncode:
            raise OSError(done.stderr.strip())
        return done.stdout.strip()

    try:
        commit = git("rev-parse", "--short=12", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no", "--", str(here))
    except (OSError, subprocess.SubprocessError):
        return __version__
    return f"{__version__}+g{commit}" + (".dirty" if dirty else "")
