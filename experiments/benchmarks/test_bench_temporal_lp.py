"""Micro-benchmark: the temporal LP on fleet-size schedules, our direct HiGHS model against
the same LP written in cvxpy and solved on HiGHS through it (the choice recorded in the README).

Fleet-size: K = 2, 3, 4 vehicles of 25 legs each, a surfacing window on every fifth leg end,
and a rendezvous of every vehicle with the first at each of those, earliest schedule.

Run: ``python -m pytest experiments/benchmarks/test_bench_temporal_lp.py --benchmark-enable``.
"""

from __future__ import annotations

import numpy as np
import pytest

from recon_opt.models.schedule import Happening, Rendezvous, Window
from recon_opt.solver.temporal_lp import schedule

LEGS = 25
EPS = 0.001


def fleet(k: int) -> tuple[dict[str, list[float]], list[Window], list[Rendezvous]]:
    rng = np.random.default_rng(k)
    legs = {f"auv{v}": rng.uniform(100, 1500, LEGS).tolist() for v in range(k)}
    windows, meets = [], []
    for leg in range(4, LEGS, 5):
        horizon = 1600.0 * (leg + 1)
        for v in legs:
            windows.append(Window(v, leg, Happening.END, latest=horizon, name=f"{v} w{leg}"))
        for v in list(legs)[1:]:
            meets.append(
                Rendezvous(("auv0", leg, Happening.END), (v, leg, Happening.END), latest=horizon)
            )
    return legs, windows, meets


def cvxpy_schedule(legs, windows, meets):  # type: ignore[no-untyped-def]
    """The same earliest-start LP in cvxpy, solved on HiGHS through cvxpy."""
    import cvxpy as cp

    s = {v: cp.Variable(len(d)) for v, d in legs.items()}

    def time_of(v: str, leg: int, hap: Happening):  # type: ignore[no-untyped-def]
        return s[v][leg] + (legs[v][leg] if hap is Happening.END else 0.0)

    cons = []
    for v, d in legs.items():
        cons.append(s[v][0] >= 0)
        cons += [s[v][k + 1] >= s[v][k] + d[k] + EPS for k in range(len(d) - 1)]
    for w in windows:
        cons.append(time_of(w.vehicle, w.leg, w.happening) <= w.latest)
    for r in meets:
        cons += [time_of(*r.a) <= r.latest, time_of(*r.b) <= r.latest]
    objective = cp.Minimize(sum(cp.sum(x) for x in s.values()))
    problem = cp.Problem(objective, cons)
    problem.solve(solver=cp.HIGHS)
    return problem.value


@pytest.mark.parametrize("k", [2, 3, 4])
def test_direct_highs(benchmark, k: int) -> None:  # type: ignore[no-untyped-def]
    """Our model, built row by row on HiGHS."""
    legs, windows, meets = fleet(k)
    result = benchmark(schedule, legs, EPS, windows, meets)
    assert result.status.value == "OPTIMAL"


@pytest.mark.parametrize("k", [2, 3, 4])
def test_cvxpy_on_highs(benchmark, k: int) -> None:  # type: ignore[no-untyped-def]
    """The readable cvxpy model: the same optimum, through cvxpy's canonicalisation."""
    pytest.importorskip("cvxpy")
    legs, windows, meets = fleet(k)
    ours = schedule(legs, EPS, windows, meets)
    value = benchmark(cvxpy_schedule, legs, windows, meets)
    assert value == pytest.approx(sum(sum(v) for v in ours.starts.values()), rel=1e-6)
