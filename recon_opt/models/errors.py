"""The one exception type for input a user can get wrong."""

from __future__ import annotations

__all__ = ["ReconInputError"]


class ReconInputError(ValueError):
    """Invalid input: a field and the value that is wrong with it.

    It is a :class:`ValueError`, so callers that catch ``ValueError`` keep
    working; the CLI turns it into a one-line message and exit status 2.
    """
