"""How much memory a planning round takes, and refusing, before allocating, what will not fit.

A round's memory is dominated by two quadratic terms, measured on the machine of the
README's studies (peak resident memory of ``recon-opt survey`` at n = 60–130, flat 0.3
and 0.7; the fitted constants hold within 15 %):

- the intersection arrays of the hypotheses of each gap between anchor layers:
  :data:`BYTES_PER_HYPOTHESIS_PAIR` per pair of hypotheses of one gap (``m²`` for
  ``m = a_left · a_right`` hypotheses);
- the instance and its solver model: :data:`BYTES_PER_WAYPOINT_PAIR` per pair of waypoints
  (distances, candidate arcs, pricing).

The waypoints are unknown cells, so their number is bounded before they are computed.  The
largest sizes that ran here: a 130 × 130 round (flat 0.7, 15,438 waypoints) in 5.8 GB, a
160 × 160 one (flat 0.5) in 11 GB; with about 20 GB available, grids above about 170 × 170
are refused (their unknown cells alone bound the round above that).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from recon_opt.models import ReconInputError

__all__ = [
    "BYTES_PER_HYPOTHESIS_PAIR",
    "BYTES_PER_WAYPOINT_PAIR",
    "available_bytes",
    "check_hypotheses_fit",
    "check_problem_fits",
    "check_waypoints_fit",
]

BYTES_PER_HYPOTHESIS_PAIR = 40
"""Bytes per pair of hypotheses of one gap while their intersections are computed."""
BYTES_PER_WAYPOINT_PAIR = 25
"""Bytes per pair of waypoints of a round (3.1 times its distance matrix)."""
_BASE_BYTES = 150e6
"""The interpreter, numpy, SciPy and HiGHS before any round."""


def available_bytes() -> float:
    """Memory a round may use: what the system reports available (``MemAvailable``), or the
    physical memory where that is not reported."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


_LARGEST_ROUNDS = (
    "the largest rounds that ran here were 130 x 130 (flat 0.7) in 5.8 GB and 160 x 160 "
    "(flat 0.5) in 11 GB"
)


def _refuse_beyond(needed: float, what: str, hint: str = _LARGEST_ROUNDS) -> None:
    limit = available_bytes()
    if needed > limit:
        raise ReconInputError(
            f"{what} needs about {needed / 1e9:,.1f} GB of memory, more than the "
            f"{limit / 1e9:.1f} GB available; {hint}"
        )


def check_hypotheses_fit(per_gap: Sequence[float], n: int) -> None:
    """Refuse a round on an ``n × n`` grid with ``per_gap`` hypotheses in each gap between
    survey columns, if their intersection arrays would not fit."""
    pairs = sum(float(m) ** 2 for m in per_gap)
    if len(set(per_gap)) == 1:
        counts = f"about {per_gap[0]:,.0f} hypotheses in each of its {len(per_gap)} gaps"
    else:
        counts = ", ".join(f"{m:,.0f}" for m in per_gap) + " hypotheses in its gaps"
    _refuse_beyond(
        _BASE_BYTES + BYTES_PER_HYPOTHESIS_PAIR * pairs, f"a {n} x {n} round with {counts}"
    )


def check_waypoints_fit(at_most: int) -> None:
    """Refuse a round of up to ``at_most`` waypoints (its unknown cells, of which the
    waypoints are a part: known before they are computed) that would not fit."""
    _refuse_beyond(
        _BASE_BYTES + BYTES_PER_WAYPOINT_PAIR * float(at_most) ** 2,
        f"a round of up to {at_most:,} waypoints (its unknown cells)",
    )


def check_problem_fits(nodes: int, what: str) -> None:
    """Refuse an orienteering problem of ``nodes`` nodes (a benchmark file's points, counted
    before their distances are computed) whose distances and solver model would not fit;
    ``what`` names it in the message."""
    _refuse_beyond(
        _BASE_BYTES + BYTES_PER_WAYPOINT_PAIR * float(nodes) ** 2,
        f"{what} of {nodes:,} points",
        "its distances and solver model grow with the square of the points",
    )
