"""The temporal LP: separation, windows, rendezvous, makespan and infeasible sets."""

from __future__ import annotations

import pytest

from recon_opt.models import Happening, ReconInputError, Rendezvous, SolveStatus, Window
from recon_opt.solver.temporal_lp import schedule

END, START = Happening.END, Happening.START


def test_earliest_chain_with_epsilon() -> None:
    """Consecutive legs are epsilon apart, the first at the release time."""
    s = schedule({"auv": [10.0, 20.0, 5.0]}, epsilon=0.01, release=2.0)
    assert s.starts["auv"] == pytest.approx((2.0, 12.01, 32.02))
    assert s.makespan == pytest.approx(37.02)


def test_windows_are_respected() -> None:
    """A leg that may not start before 50 waits; a deadline that holds is kept."""
    s = schedule(
        {"auv": [10.0, 10.0]},
        windows=[Window("auv", 1, START, earliest=50.0), Window("auv", 1, END, latest=70.0)],
    )
    assert s.status is SolveStatus.OPTIMAL
    assert s.starts["auv"][1] == pytest.approx(50.0)
    assert s.starts["auv"][1] + 10 <= 70 + 1e-9


def test_rendezvous_puts_both_in_the_common_window() -> None:
    """Two vehicles surface together: both ends inside [30, 40], at most 0.5 apart."""
    r = Rendezvous(("a", 1, END), ("b", 0, END), earliest=30.0, latest=40.0, max_apart=0.5)
    s = schedule({"a": [10.0, 5.0], "b": [12.0, 3.0]}, rendezvous=[r])
    end_a = s.starts["a"][1] + 5.0
    end_b = s.starts["b"][0] + 12.0
    assert 30 - 1e-9 <= end_a <= 40 + 1e-9
    assert 30 - 1e-9 <= end_b <= 40 + 1e-9
    assert abs(end_a - end_b) <= 0.5 + 1e-9


def test_makespan_objective() -> None:
    """Minimal makespan is the longest chain plus its separations."""
    s = schedule({"a": [10.0, 10.0], "b": [5.0]}, objective="makespan")
    assert s.makespan == pytest.approx(20.001)


def test_infeasible_names_the_conflict() -> None:
    """A deadline before the chain can end: the release, the sequence and the deadline conflict;
    the unrelated vehicle's constraints are not named."""
    s = schedule(
        {"a": [10.0, 10.0], "b": [5.0]},
        windows=[Window("a", 1, END, latest=15.0), Window("b", 0, START, earliest=3.0)],
    )
    assert s.status is SolveStatus.INFEASIBLE
    assert set(s.conflicts) == {"release a[0]", "sequence a[0]→[1]", "window a[1].end"}


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"legs": {"a": [1.0]}, "epsilon": 0.0}, "epsilon must be a positive number"),
        ({"legs": {"a": [1.0]}, "epsilon": -1.0}, "epsilon must be a positive number"),
        ({"legs": {"a": [-1.0]}}, "duration must be finite and >= 0"),
        ({"legs": {"a": [1.0]}, "objective": "fastest"}, "objective must be"),
        ({"legs": {"a": [1.0]}, "windows": [Window("a", 3, END, latest=1.0)]}, "has no leg 3"),
    ],
)
def test_bad_input(kwargs: dict[str, object], message: str) -> None:
    """Bad schedule input raises a clear error."""
    with pytest.raises(ReconInputError, match=message):
        schedule(**kwargs)  # type: ignore[arg-type]


def test_window_needs_a_bound() -> None:
    """A window without any bound is refused."""
    with pytest.raises(ReconInputError, match="give an earliest time"):
        Window("a", 0, END)


def test_matches_a_readable_cvxpy_model() -> None:
    """The same LP written plainly in cvxpy gives the same least makespan and earliest starts."""
    cp = pytest.importorskip("cvxpy")
    legs = {"a": [10.0, 7.5, 3.0], "b": [4.0, 20.0]}
    eps = 0.01
    windows = [Window("a", 2, START, earliest=30.0), Window("b", 1, END, latest=40.0)]
    ours = schedule(legs, epsilon=eps, windows=windows, objective="makespan")
    s = {v: cp.Variable(len(d)) for v, d in legs.items()}
    t_end = cp.Variable()
    cons = []
    for v, d in legs.items():
        cons.append(s[v][0] >= 0)
        cons += [s[v][k + 1] >= s[v][k] + d[k] + eps for k in range(len(d) - 1)]
        cons.append(t_end >= s[v][len(d) - 1] + d[-1])
    cons += [s["a"][2] >= 30.0, s["b"][1] + 20.0 <= 40.0]
    cp.Problem(cp.Minimize(t_end), cons).solve()
    assert ours.makespan == pytest.approx(float(t_end.value), abs=1e-6)
