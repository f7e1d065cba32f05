"""The fleet's PDDL (domains recon-fleet and recon-fleet-mf): timed initial literals for the
surfacing window, the own checker's reading of them, separations across vehicles, the mf
rewards of a team in the order of its visits, and ``export --vehicles``."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.fleet.rendezvous import rendezvous_problem
from recon_opt.mission.loop import run_phase1
from recon_opt.models import OrienteeringProblem, ReconInputError
from recon_opt.pddl.check import check_files, check_texts
from recon_opt.pddl.fleet import (
    SURFACE_DURATION,
    expected_fleet_metric,
    fleet_domain_text,
    fleet_metric,
    fleet_plan_text,
    fleet_problem_text,
    fleet_visits,
    write_fleet_export,
)
from recon_opt.solver.objectives import mf_rewards, mf_value
from recon_opt.solver.orienteering import solve
from recon_opt.world.seabed import random_seabed

WINDOW = (3600.0, 3900.0)
PAIR = [("auv1", 1.5), ("auv2", 1.5)]


def _round(seed: int = 0):  # type: ignore[no-untyped-def]
    return run_phase1(random_seabed(n=8, seed=seed)).instance


def _twins(inst) -> tuple[int, int]:  # type: ignore[no-untyped-def]
    """Two waypoints as far from the start, sharing a hypothesis: legs of two vehicles to
    them end at once and touch one hypothesis, so they must be kept ε apart."""
    d = inst.distances
    return next(
        (a, b)
        for a, b in itertools.combinations(range(1, inst.n_waypoints + 1), 2)
        if abs(d[0, a] - d[0, b]) < 1e-9 and set(inst.coverage[a - 1]) & set(inst.coverage[b - 1])
    )


def _check(inst, paths, plan: str | None = None, kind: str = "coverage"):  # type: ignore[no-untyped-def]
    text, _ = fleet_plan_text(inst, paths, PAIR, WINDOW)
    return check_texts(
        fleet_domain_text(kind), fleet_problem_text(inst, PAIR, WINDOW, kind), plan or text, 0.001
    )


def test_a_solved_fleet_round_is_valid_with_our_metric() -> None:
    inst = _round(4)
    budget = 1.5 * (WINDOW[1] - SURFACE_DURATION - 1.0)
    problem, _ = rendezvous_problem(inst, inst.start.cell, [budget, budget])
    paths = solve(problem, method="auto", time_limit=3).paths
    verdict = _check(inst, paths)
    assert verdict.valid, verdict.summary()
    assert verdict.metric == pytest.approx(expected_fleet_metric(inst, paths), abs=1e-4)


def test_legs_of_two_vehicles_that_would_end_at_once_are_kept_apart() -> None:
    inst = _round(0)
    a, b = _twins(inst)
    paths = [(0, a, 0), (0, b, 0)]
    _, sched = fleet_plan_text(inst, paths, PAIR, WINDOW)
    ends = [sched.starts[v][0] + sched.durations[v][0] for v, _ in PAIR]
    assert abs(ends[0] - ends[1]) >= 0.001 - 1e-9
    verdict = _check(inst, paths)
    assert verdict.valid, verdict.summary()
    assert verdict.metric == pytest.approx(expected_fleet_metric(inst, paths), abs=1e-4)


@pytest.mark.parametrize(
    ("when", "reason"),
    [
        ("3500.000000", "at start condition (window-open w1) is false"),
        ("3899.500000", "over all condition (window-open w1) is false"),
    ],
)
def test_a_plan_that_surfaces_outside_its_window_is_rejected(when: str, reason: str) -> None:
    inst = _round(0)
    a, b = _twins(inst)
    text, _ = fleet_plan_text(inst, [(0, a, 0), (0, b, 0)], PAIR, WINDOW)
    moved = "\n".join(
        f"{when}: {line.split(': ', 1)[1]}" if "(surface" in line else line
        for line in text.splitlines()
    )
    verdict = _check(inst, [(0, a, 0), (0, b, 0)], moved)
    assert not verdict.valid
    assert reason in verdict.error


def test_a_window_no_plan_can_make_is_refused() -> None:
    inst = _round(0)
    a, _ = _twins(inst)
    with pytest.raises(ReconInputError, match="cannot surface in the window"):
        fleet_plan_text(inst, [(0, a, 0), (0,)], PAIR, (100.0, 200.0))
    with pytest.raises(ReconInputError, match="must leave and end at 0"):
        fleet_plan_text(inst, [(0, a), (0,)], PAIR, WINDOW)


def test_the_checker_reads_timed_literals() -> None:
    """A fact a timed literal adds later is false before it, true after."""
    domain = """(define (domain d) (:requirements :durative-actions :timed-initial-literals)
      (:predicates (lit) (done))
      (:durative-action go :parameters () :duration (= ?duration 1)
        :condition (at start (lit)) :effect (at end (done))))"""
    problem = "(define (problem p) (:domain d) (:init (at 5 (lit))) (:goal (done)))"
    assert check_texts(domain, problem, "6.0: (go) [1.0]", 0.001).valid
    early = check_texts(domain, problem, "2.0: (go) [1.0]", 0.001)
    assert not early.valid
    assert "at start condition (lit) is false" in early.error


def test_export_vehicles_from_a_seabed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "pddl"
    argv = ["export", "--vehicles", "2", "--out", str(out), "--n", "8", "--seed", "4"]
    assert main([*argv, "--time-limit", "2"]) == 0
    text = capsys.readouterr().out
    assert "Plan valid" in text
    assert "Validate -t 0.001" in text
    files = {name: out / f"{name}.pddl" for name in ("domain", "problem", "plan")}
    assert ":timed-initial-literals" in files["domain"].read_text()
    assert "(at 1800.000000 (window-open w1))" in files["problem"].read_text()
    assert check_files(files["domain"], files["problem"], files["plan"]).valid


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--vehicles", "0"], "--vehicles must be at least 1"),
        (["--vehicles", "2", "--plan", "x.json"], "--plan is for one vehicle"),
        (["--vehicles", "2", "--domain", "coverage-numeric"], "a fleet's domain is coverage or"),
        (["--vehicles", "2", "--planner-goal"], "--planner-goal is for one vehicle"),
        (["--vehicles", "2", "--objective", "mf"], "--objective is for one vehicle"),
        (["--vehicles", "2", "--window", "0"], "window must be"),
    ],
)
def test_bad_fleet_exports(
    extra: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["export", "--out", str(tmp_path / "o"), "--n", "8", *extra]) == 2
    assert message in capsys.readouterr().err


def test_write_fleet_export_writes_three_files(tmp_path: Path) -> None:
    inst = _round(0)
    a, b = _twins(inst)
    files, _ = write_fleet_export(tmp_path, inst, [(0, a, 0), (0, b, 0)], PAIR, WINDOW)
    assert sorted(p.name for p in files.values()) == ["domain.pddl", "plan.pddl", "problem.pddl"]


def test_a_solved_fleet_round_in_the_papers_form_is_valid_with_our_metric() -> None:
    inst = _round(4)
    budget = 1.5 * (WINDOW[1] - SURFACE_DURATION - 1.0)
    problem, _ = rendezvous_problem(inst, inst.start.cell, [budget, budget])
    paths = solve(problem, method="auto", time_limit=3).paths
    verdict = _check(inst, paths, kind="recon")
    assert verdict.valid, verdict.summary()
    assert verdict.metric == pytest.approx(fleet_metric(inst, paths, PAIR, WINDOW, kind="recon"))


def test_one_vehicle_flying_is_worth_its_paths_mf_value() -> None:
    inst = _round(4)
    budget = 1.5 * (WINDOW[1] - SURFACE_DURATION - 1.0)
    problem, _ = rendezvous_problem(inst, inst.start.cell, [budget])
    tour = solve(problem, method="heuristic", time_limit=60, iterations=200, objective="mf").path
    assert len(tour) > 2
    verdict = _check(inst, [tour, (0,)], kind="recon")
    assert verdict.valid, verdict.summary()
    assert verdict.metric == pytest.approx(mf_value(inst, tour), abs=1e-4)


def test_a_teams_mf_rewards_decay_in_the_order_its_legs_end() -> None:
    """Two vehicles to waypoints that share a hypothesis: the reward of the one reached
    second decays by the first's factor, whichever vehicle reached it."""
    inst = _round(0)
    a, b = _twins(inst)
    paths = [(0, a, 0), (0, b, 0)]
    _, sched = fleet_plan_text(inst, paths, PAIR, WINDOW)
    visits = fleet_visits(paths, sched, [v for v, _ in PAIR])
    assert sorted(visits) == [0, a, b]
    problem = OrienteeringProblem.from_recon(inst)
    assert mf_rewards(problem, visits) < mf_rewards(problem, [0, a]) + mf_rewards(problem, [0, b])
    verdict = _check(inst, paths, kind="recon")
    assert verdict.valid, verdict.summary()
    assert verdict.metric == pytest.approx(fleet_metric(inst, paths, PAIR, WINDOW, kind="recon"))


def _overlapping_triple(inst) -> tuple[int, int, int]:  # type: ignore[no-untyped-def]
    """Three waypoints, the last sharing a hypothesis with each of the others."""
    cov = [set(c) for c in inst.coverage]
    return next(
        (a, b, c)
        for a, b, c in itertools.permutations(range(1, inst.n_waypoints + 1), 3)
        if a < b and cov[c - 1] & cov[a - 1] and cov[c - 1] & cov[b - 1]
    )


def test_the_order_of_a_teams_visits_is_the_order_its_legs_end() -> None:
    """Visits decay each other's rewards multiplicatively, so their order changes the mf
    metric; the checker's metric is ours in the order the schedule ends the legs."""
    inst = _round(4)
    a, b, c = _overlapping_triple(inst)
    paths = [(0, a, c, 0), (0, b, 0)]
    _, sched = fleet_plan_text(inst, paths, PAIR, WINDOW)
    visits = fleet_visits(paths, sched, [v for v, _ in PAIR])
    ours = expected_fleet_metric(inst, paths, "recon", visits)
    others = [
        expected_fleet_metric(inst, paths, "recon", [0, *order])
        for order in itertools.permutations(visits[1:])
    ]
    assert any(abs(ours - other) > 1e-6 for other in others)
    verdict = _check(inst, paths, kind="recon")
    assert verdict.valid, verdict.summary()
    assert verdict.metric == pytest.approx(ours, abs=1e-4)


@pytest.mark.parametrize("kind", ["coverage", "recon"])
def test_no_leg_counts_after_a_vehicle_surfaced(kind: str) -> None:
    """Surfacing ends a vehicle's round: a leg after it (worth more to a planner that need
    not come back) is invalid."""
    inst = _round(0)
    a, _ = _twins(inst)
    text, sched = fleet_plan_text(inst, [(0,), (0,)], PAIR, WINDOW)
    start = inst.nodes[0].id
    after = sched.starts["auv1"][0] + SURFACE_DURATION + 0.01
    leg = inst.distances[0, a] / 1.5
    late = f"{after:.6f}: (doLeg auv1 {start} {inst.nodes[a].id}) [{leg:.6f}]"
    verdict = _check(inst, [(0,), (0,)], text + late + "\n", kind)
    assert not verdict.valid
    assert "(underway auv1)" in verdict.error


def test_export_vehicles_in_the_papers_form(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "pddl"
    argv = ["export", "--vehicles", "2", "--domain", "recon", "--out", str(out), "--n", "7"]
    assert main([*argv, "--seed", "1", "--time-limit", "1"]) == 0
    text = capsys.readouterr().out
    assert "Plan valid" in text
    files = {name: out / f"{name}.pddl" for name in ("domain", "problem", "plan")}
    assert "(define (domain recon-fleet-mf)" in files["domain"].read_text()
    assert "(= (mf " in files["problem"].read_text()
    verdict = check_files(files["domain"], files["problem"], files["plan"])
    assert verdict.valid
    metric = float(text.split("(our evaluation: ")[1].split(")")[0])
    assert verdict.metric == pytest.approx(metric, abs=1e-4)
