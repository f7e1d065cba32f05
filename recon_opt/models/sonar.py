"""The side-scan sonar's range: how far each side of its track a vehicle observes."""

from __future__ import annotations

import math

from recon_opt.models.errors import ReconInputError

__all__ = ["DEFAULT_SONAR_RANGE_M", "check_sonar_range", "predated_sonar_range"]

DEFAULT_SONAR_RANGE_M = 50.0
"""Metres each side of the track, a swath of 100 m (the paper's sonar, §3): with 100 m cells a
leg observes exactly the cells its track touches."""


def check_sonar_range(
    range_m: object, side_m: float | None = None, name: str = "sonar range"
) -> float:
    """A sonar range in metres, checked.

    Parameters
    ----------
    range_m
        The range: a finite number > 0.
    side_m
        The side of the area it is to fly over, if the range was given by a user: its swath
        (twice the range) must then be no wider than the area.  None: not checked (a wider
        swath observes the whole width, which does no harm).
    name
        What the range is called in the error (an option, a field).

    Returns
    -------
    float
        The range.

    Raises
    ------
    ReconInputError
        Naming ``name`` and the value.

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
    if side_m is not None and 2 * range_m > side_m:
        raise ReconInputError(
            f"{name} must be at most {side_m / 2:g} m (a swath no wider than the "
            f"{side_m:g} m area), got {range_m!r}"
        )
    return float(range_m)


def predated_sonar_range(cell_m: float) -> float:
    """The range a mission flown before the sonar's range was a setting observed with, on
    cells of side ``cell_m``: every leg observed the cells its track touches, which a range
    of at most half a cell does.

    Examples
    --------
    >>> predated_sonar_range(100.0), predated_sonar_range(40.0)
    (50.0, 20.0)
    """
    return min(DEFAULT_SONAR_RANGE_M, cell_m / 2)
