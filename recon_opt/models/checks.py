"""Checks of single values shared by the validated objects: each raises a
:class:`ReconInputError` naming the field and the value."""

from __future__ import annotations

import math
from enum import Enum
from typing import TypeVar

from recon_opt.models.errors import ReconInputError

__all__ = ["check_choice", "check_positive", "check_seed"]

E = TypeVar("E", bound=Enum)

MAX_SEED = 2**63 - 1


def check_seed(seed: object, name: str = "seed") -> int:
    """A seed: a whole number in [0, 2⁶³ − 1].

    Examples
    --------
    >>> check_seed(7)
    7
    >>> check_seed(-1)
    Traceback (most recent call last):
    ...
    recon_opt.models.errors.ReconInputError: seed must be a whole number in [0, 2**63 - 1], got -1
    """
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise ReconInputError(f"{name} must be a whole number in [0, 2**63 - 1], got {seed!r}")
    return seed


def check_positive(value: object, name: str) -> float:
    """A finite number > 0."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ReconInputError(f"{name} must be a finite number > 0, got {value!r}")
    if not (math.isfinite(value) and value > 0):
        raise ReconInputError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def check_choice(kind: type[E], value: object, name: str) -> E:
    """The member of the enum ``kind`` that ``value`` is or names.

    Examples
    --------
    >>> from recon_opt.models import Objective
    >>> check_choice(Objective, "mf", "objective")
    <Objective.MF: 'mf'>
    >>> check_choice(Objective, "time", "objective")
    Traceback (most recent call last):
    ...
    recon_opt.models.errors.ReconInputError: objective must be one of ... got 'time'
    """
    if isinstance(value, kind):
        return value
    try:
        return kind(value)
    except ValueError:
        names = ", ".join(repr(member.value) for member in kind)
        raise ReconInputError(f"{name} must be one of {names}, got {value!r}") from None
