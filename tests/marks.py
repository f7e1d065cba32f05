"""Parameters of a long parametrisation: a few run in the fast lane, the rest are ``slow``.

``pytest -m "not slow"`` runs the first ``keep`` values of each such list; the whole suite runs
them all.  The test IDs are the values' own, with or without the mark.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import pytest


def fast_first(values: Iterable[Any], keep: int) -> list[Any]:
    """``values`` as parameters, all but the first ``keep`` marked slow (a tuple is the
    parameters of several argument names)."""
    out = []
    for i, value in enumerate(values):
        args = value if isinstance(value, tuple) else (value,)
        out.append(pytest.param(*args, marks=() if i < keep else pytest.mark.slow))
    return out


def fast_where(values: Iterable[tuple[Any, ...]], fast: Any) -> list[Any]:
    """``values`` as parameters, those for which ``fast(*value)`` is false marked slow."""
    return [pytest.param(*v, marks=() if fast(*v) else pytest.mark.slow) for v in values]
