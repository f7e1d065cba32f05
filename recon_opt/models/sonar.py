"""The side-scan sonar's range: how far each side of its track a vehicle observes."""

from __future__ import annotations

import math

from recon_opt.models.errors import ReconInputError

__all__ = ["DEFAULT_SONAR_RANGE_M", "check_sonar_range"]

DEFAULT_SONAR_RANGE_M = 50.0
"""Metres each side of the track, a swath of 100 m (the paper's sonar, §3): with 100 m cells
a leg observes exactly the cells its track touches."""


def check_sonar_range(range_m: object, side_m: float, name: str = "sonar range") -> float:
    """A sonar range in metres: finite, > 0, and a swath (twice the range) no wider than the
    area's side ``side_m``.

    Examples
    --------
    >>> check_sonar_range(50, 2000.0)
    50.0
    >>> check_sonar_range(1500.0, 2000.0)
    Traceback (most recent call last):
    ...
    recon_opt.models.errors.ReconInputError: sonar range must be at most 1000 m (a swath ...
    """
    if isinstance(range_m, bool) or not isinstance(range_m, int | float):
        raise ReconInputError(f"{name} must be a finite number of metres > 0, got {range_m!r}")
    if not (math.isfinite(range_m) and range_m > 0):
        raise ReconInputError(f"{name} must be a finite number of metres > 0, got {range_m!r}")
    if 2 * range_m > side_m:
        raise ReconInputError(
            f"{name} must be at most {side_m / 2:g} m (a swath no wider than the "
            f"{side_m:g} m area), got {range_m!r}"
        )
    return float(range_m)
