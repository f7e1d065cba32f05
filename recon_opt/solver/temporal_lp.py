"""The temporal LP: start times for ordered legs, with epsilon separation, windows and rendezvous.

Each vehicle flies its legs in order.  The end of a leg and the start of
the next are dependent happenings (the next leg needs the vehicle where
the previous one put it), so PDDL 2.1 semantics require them at least
``epsilon`` apart:  ``s[k+1] ≥ s[k] + d[k] + ε``.  Windows bound single
happenings (a deadline, a surfacing window); a rendezvous puts two
vehicles' happenings inside one common window, optionally close together;
a separation keeps two vehicles' interfering happenings apart in a given
order.  The LP, on HiGHS, finds the earliest schedule (every start as early as
possible) or the one of least makespan.  When it is infeasible, a deletion
filter over the named constraints returns an irreducible infeasible set.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import highspy
import numpy as np

from recon_opt.models import ReconInputError, SolveStatus
from recon_opt.models.schedule import Happening, Rendezvous, Schedule, Separation, Window
from recon_opt.solver.highs import new_highs

__all__ = ["DEFAULT_EPSILON", "schedule"]

DEFAULT_EPSILON = 0.001
"""Default separation of dependent happenings, in time units (VAL's ``-t 0.001``)."""


@dataclass(frozen=True)
class _Row:
    name: str
    coefs: dict[int, float]
    lower: float
    upper: float


def _solve(n_vars: int, rows: list[_Row], costs: np.ndarray) -> tuple[bool, np.ndarray]:
    h = new_highs()
    h.addVars(n_vars, np.full(n_vars, -highspy.kHighsInf), np.full(n_vars, highspy.kHighsInf))
    h.changeColsCost(n_vars, np.arange(n_vars, dtype=np.int32), costs)
    for r in rows:
        idx = np.array(list(r.coefs), dtype=np.int32)
        h.addRow(r.lower, r.upper, idx.size, idx, np.array(list(r.coefs.values())))
    h.run()
    ok = h.getModelStatus() == highspy.HighsModelStatus.kOptimal
    return ok, np.array(h.getSolution().col_value) if ok else np.zeros(n_vars)


def schedule(
    legs: Mapping[str, Sequence[float]],
    epsilon: float = DEFAULT_EPSILON,
    windows: Sequence[Window] = (),
    rendezvous: Sequence[Rendezvous] = (),
    objective: str = "earliest",
    release: float = 0.0,
    separations: Sequence[Separation] = (),
) -> Schedule:
    """Start times for every vehicle's ordered legs.

    Parameters
    ----------
    legs
        Per vehicle name, the durations of its legs in flying order (>= 0).
    epsilon
        Separation of dependent happenings, > 0; default 0.001.
    windows
        Windows on single happenings.
    rendezvous
        Pairs of happenings of two vehicles inside a common window.
    objective
        ``"earliest"`` (default) or ``"makespan"``.
    release
        No leg starts before this time; default 0.
    separations
        Happenings of different vehicles kept apart, in a given order.

    Examples
    --------
    >>> s = schedule({"auv": [100.0, 50.0]})
    >>> s.status.value, s.starts["auv"], round(s.makespan, 3)
    ('OPTIMAL', (0.0, 100.001), 150.001)
    """
    t0 = time.perf_counter()
    if not (isinstance(epsilon, int | float) and math.isfinite(epsilon) and epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {epsilon!r}")
    if objective not in ("earliest", "makespan"):
        raise ReconInputError(f"objective must be 'earliest' or 'makespan', got {objective!r}")
    cols = _Columns(legs)
    rows = [
        *_leg_rows(legs, cols, epsilon, release),
        *_window_rows(windows, cols),
        *_rendezvous_rows(rendezvous, cols),
        *_separation_rows(separations, cols),
    ]
    costs = _costs(objective, cols.makespan)
    ok, x = _solve(cols.makespan + 1, rows, costs)
    if not ok:
        conflicts = _irreducible(cols.makespan + 1, rows, costs)
        return Schedule(
            SolveStatus.INFEASIBLE, conflicts=conflicts, runtime=time.perf_counter() - t0
        )
    starts = {
        v: tuple(round(float(x[cols.index[(v, k)]]), 9) + 0.0 for k in range(len(durs)))
        for v, durs in legs.items()
    }
    durations = {v: tuple(float(d) for d in durs) for v, durs in legs.items()}
    ends = [starts[v][-1] + durations[v][-1] for v in legs if legs[v]]
    return Schedule(
        SolveStatus.OPTIMAL,
        starts,
        durations,
        max(ends, default=0.0),
        runtime=time.perf_counter() - t0,
    )


class _Columns:
    """The LP's columns: one start time per leg, in the order of ``legs``, then the makespan."""

    def __init__(self, legs: Mapping[str, Sequence[float]]):
        self.index: dict[tuple[str, int], int] = {}
        for v, durs in legs.items():
            for k, d in enumerate(durs):
                if not (math.isfinite(d) and d >= 0):
                    raise ReconInputError(
                        f"leg {v}[{k}]: duration must be finite and >= 0, got {d}"
                    )
                self.index[(v, k)] = len(self.index)
        self.makespan = len(self.index)
        """The makespan's column, after every leg's."""
        self.dur = {(v, k): float(d) for v, durs in legs.items() for k, d in enumerate(durs)}

    def col(self, v: str, k: int, what: str) -> int:
        """The column of leg ``k`` of vehicle ``v``, which constraint ``what`` names."""
        if (v, k) not in self.index:
            raise ReconInputError(f"{what}: vehicle {v!r} has no leg {k}")
        return self.index[(v, k)]

    def at(self, v: str, k: int, hap: Happening, what: str) -> tuple[int, float]:
        """Column and offset of a happening's time."""
        return self.col(v, k, what), (self.dur[(v, k)] if hap is Happening.END else 0.0)


def _leg_rows(
    legs: Mapping[str, Sequence[float]], cols: _Columns, epsilon: float, release: float
) -> list[_Row]:
    """Per vehicle: its first leg after the release, each leg ``epsilon`` after the end of
    the one before, and the makespan after the end of its last."""
    inf = highspy.kHighsInf
    index, dur = cols.index, cols.dur
    rows: list[_Row] = []
    for v, durs in legs.items():
        if durs:
            rows.append(_Row(f"release {v}[0]", {index[(v, 0)]: 1.0}, release, inf))
        for k in range(len(durs) - 1):
            rows.append(
                _Row(
                    f"sequence {v}[{k}]→[{k + 1}]",
                    {index[(v, k + 1)]: 1.0, index[(v, k)]: -1.0},
                    dur[(v, k)] + epsilon,
                    inf,
                )
            )
        if durs:
            last = len(durs) - 1
            rows.append(
                _Row(
                    f"makespan ≥ end of {v}",
                    {cols.makespan: 1.0, index[(v, last)]: -1.0},
                    dur[(v, last)],
                    inf,
                )
            )
    return rows


def _within(earliest: float | None, latest: float | None, offset: float) -> tuple[float, float]:
    """The bounds on a start time whose happening, ``offset`` after it, is in a window."""
    inf = highspy.kHighsInf
    lo = -inf if earliest is None else earliest - offset
    hi = inf if latest is None else latest - offset
    return lo, hi


def _window_rows(windows: Sequence[Window], cols: _Columns) -> list[_Row]:
    """A row per window on a single happening."""
    rows = []
    for w in windows:
        c, off = cols.at(w.vehicle, w.leg, w.happening, w.name)
        rows.append(_Row(w.name, {c: 1.0}, *_within(w.earliest, w.latest, off)))
    return rows


def _rendezvous_rows(rendezvous: Sequence[Rendezvous], cols: _Columns) -> list[_Row]:
    """Per rendezvous: each of its happenings in the common window, and at most
    ``max_apart`` between them when given."""
    rows = []
    for r in rendezvous:
        (ca, oa), (cb, ob) = cols.at(*r.a, r.name), cols.at(*r.b, r.name)
        for (vehicle, _, _), c, off in ((r.a, ca, oa), (r.b, cb, ob)):
            bounds = _within(r.earliest, r.latest, off)
            rows.append(_Row(f"{r.name}: {vehicle} in window", {c: 1.0}, *bounds))
        if r.max_apart is not None:
            rows.append(
                _Row(
                    f"{r.name}: at most {r.max_apart} apart",
                    {ca: 1.0, cb: -1.0},
                    ob - oa - r.max_apart,
                    ob - oa + r.max_apart,
                )
            )
    return rows


def _separation_rows(separations: Sequence[Separation], cols: _Columns) -> list[_Row]:
    """A row per separation: its second happening at least its gap after its first."""
    inf = highspy.kHighsInf
    rows = []
    for sep in separations:
        (ca, oa), (cb, ob) = cols.at(*sep.before, sep.name), cols.at(*sep.after, sep.name)
        rows.append(_Row(sep.name, {cb: 1.0, ca: -1.0}, sep.gap + oa - ob, inf))
    return rows


def _costs(objective: str, makespan: int) -> np.ndarray:
    """The LP's costs: every start time (the makespan a tie-break) for the earliest schedule,
    the makespan (the start times a tie-break) for the least makespan."""
    costs = np.zeros(makespan + 1)
    if objective == "earliest":
        costs[:makespan] = 1.0
        costs[makespan] = 1e-9
    else:
        costs[makespan] = 1.0
        costs[:makespan] = 1e-6
    return costs


def _irreducible(n_vars: int, rows: list[_Row], costs: np.ndarray) -> tuple[str, ...]:
    """Deletion filter: drop each constraint whose removal leaves the rest infeasible."""
    keep = list(rows)
    i = 0
    while i < len(keep):
        trial = keep[:i] + keep[i + 1 :]
        ok, _ = _solve(n_vars, trial, np.zeros(n_vars))
        if ok:
            i += 1
        else:
            keep = trial
    return tuple(r.name for r in keep)
