"""Rendezvous rounds and surfacing windows."""

from __future__ import annotations

import pytest

from recon_opt.fleet.rendezvous import next_window, rendezvous_problem
from recon_opt.mission.loop import run_phase1
from recon_opt.models import EndRule
from recon_opt.solver.objectives import check_plan
from recon_opt.solver.orienteering import solve
from recon_opt.world.seabed import random_seabed


# ------------------------------------------------------------- rendezvous rounds
def test_a_rendezvous_round_ends_at_the_rendezvous_within_every_budget() -> None:
    """Two vehicles from the start to a cell that is no waypoint (appended, covering
    nothing): the optimum is a feasible team plan ending there; one budget and the start
    as the end: a closed tour."""
    inst = run_phase1(random_seabed(n=12, seed=4)).instance
    end = (0, 0)
    assert end not in [w.cell for w in inst.nodes]
    problem, cells = rendezvous_problem(inst, end, [3500.0, 3000.0])
    assert problem.n_nodes == inst.n_waypoints + 2
    assert cells[-1] == end
    assert all(v.end is EndRule.FIXED and v.end_node == len(cells) - 1 for v in problem.vehicles)
    r = solve(problem, method="auto", time_limit=5)
    check_plan(problem, r.paths)
    assert all(cells[p[-1]] == end for p in r.paths)
    closed, _ = rendezvous_problem(inst, inst.start.cell, [800.0])
    assert closed.end is EndRule.CLOSED
    assert closed.n_vehicles == 1


@pytest.mark.parametrize(
    ("now", "needs", "lead", "window"),
    [
        (0.0, [100.0], 0.0, (0.0, 300.0)),
        (1700.0, [100.0], 0.0, (1800.0, 2100.0)),
        (1700.0, [450.0], 0.0, (3600.0, 3900.0)),
        (1700.0, [100.0], 900.0, (3600.0, 3900.0)),
        (100.0, [500.0, 4000.0], 0.0, (5400.0, 5700.0)),
    ],
)
def test_next_window(now: float, needs: list[float], lead: float, window: tuple) -> None:  # type: ignore[type-arg]
    assert next_window(now, needs, 1800.0, 300.0, lead) == window
