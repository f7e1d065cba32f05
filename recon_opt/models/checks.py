"""Checks of single values shared by the validated objects: each raises a
:class:`ReconInputError` naming the field and the value."""

from __future__ import annotations

import math

from recon_opt.models.errors import ReconInputError

__all__ = ["check_positive", "check_seed"]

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
