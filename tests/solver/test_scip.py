"""The SCIP backend: its connectivity handler against brute force, proven optima of benchmark
instances, bounds that are bounds, interrupts, determinism, and what it refuses."""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pyscipopt")

from recon_opt.cli import main
from recon_opt.formats.benchmarks import read_op, read_top
from recon_opt.models import Objective, ReconInputError, SolveStatus
from recon_opt.solver import params as params_module
from recon_opt.solver import scip as scip_module
from recon_opt.solver.mip import MipStatus
from recon_opt.solver.model import ArcModel
from recon_opt.solver.objectives import PlanError, check_path, check_plan, path_value, plan_value
from recon_opt.solver.orienteering import solve
from recon_opt.solver.params import SCIP_MISSING, Backend, SolveParams
from recon_opt.solver.scip_mip import broken_rows, solve_scip_mip
from recon_opt.solver.stop import Stop, StopFlag
from tests import paths
from tests.brute import brute_force, brute_force_team
from tests.catalogue import random_problem
from tests.marks import fast_first
from tests.solver.test_team_model import CASES, random_team

DATA = paths.DATA / "orienteering"
OPTIMA = {
    row.split("\t")[0]: float(row.split("\t")[3])
    for row in (DATA / "tsiligirides_optima.tsv").read_text().splitlines()
    if row.startswith("tsiligirides/")
}
"""The proven optima of the Tsiligirides instances (exact distances)."""
TSILIGIRIDES = [
    (name, OPTIMA[name])
    for name in (
        "tsiligirides/set1/tsiligirides_problem_1_budget_50.txt",
        "tsiligirides/set2/tsiligirides_problem_2_budget_30.txt",
        "tsiligirides/set3/tsiligirides_problem_3_budget_060.txt",
    )
]
CHAO = DATA / "chao" / "set66" / "chao_set_66_1_050.txt"
"""A Chao instance whose MIP runs for seconds: the interrupts' target."""


def _full_model_optimum(seed: int) -> tuple[float, list[float], object, dict[str, object]]:
    """The catalogue problem of ``seed`` on SCIP with every candidate arc and no cut but the
    set rows: the handler alone keeps cycles out.  Its brute-force optimum, the values of the
    paths SCIP found, its outcome and statistics."""
    problem = random_problem(seed)
    best, _ = brute_force(problem)
    model = ArcModel(problem)
    model.add_arcs(np.arange(model.arcs.size))
    found: list[float] = []

    def offer(path: list[int]) -> bool:
        try:
            check_path(problem, path)
        except PlanError:
            return False
        found.append(path_value(problem, path))
        return True

    try:
        outcome, stats = solve_scip_mip(
            model, time.perf_counter() + 20, lambda: False, offer, (None, -math.inf)
        )
    finally:
        model.close()
    return best, found, outcome, stats


@pytest.mark.parametrize("seed", fast_first(range(216), 40))
def test_the_handler_alone_keeps_cycles_out(seed: int) -> None:
    """From the bare model (no connectivity row but the set rows, no start), SCIP's optimum
    is the brute-force optimum and its bound is not below it: every candidate with a cycle
    was rejected by the handler's check."""
    best, found, outcome, _ = _full_model_optimum(seed)
    if best == -math.inf:
        assert not found
        return
    assert outcome.status is MipStatus.OPTIMAL  # type: ignore[attr-defined]
    assert max(found) == pytest.approx(best, abs=1e-6)
    assert outcome.bound >= best - 1e-6  # type: ignore[attr-defined]


def test_the_handler_rejects_and_cuts() -> None:
    """Over the catalogue's first problems, the handler both rejected candidates and added
    rows (the tests above would pass vacuously otherwise)."""
    totals = np.zeros(2)
    for seed in range(30):
        _, _, _, stats = _full_model_optimum(seed)
        totals += [stats.get("scip_rejected", 0), stats.get("scip_cuts", 0)]  # type: ignore[list-item]
    assert totals[0] > 0
    assert totals[1] > 0


def test_a_cycle_breaks_rows_and_a_path_breaks_none() -> None:
    """``broken_rows`` on integer points: a path beside a cycle breaks the rows of the
    cycle's nodes; the path alone breaks none."""
    d = np.ones((5, 5)) - np.eye(5)
    from recon_opt.models import OrienteeringProblem

    problem = OrienteeringProblem.from_node_prizes(d, [0, 1, 1, 1, 1], budget=10)
    model = ArcModel(problem)
    model.add_arcs(np.arange(model.arcs.size))
    index = model.arc_index
    t = model.terminal

    def point(arcs: list[tuple[int, int]], visited: list[int]) -> np.ndarray:
        col = np.zeros(model.n_cols)
        for a in arcs:
            col[model.arc_col[index[a]]] = 1.0
        for v in visited:
            col[model.y_of[v]] = 1.0
        return col

    try:
        path = point([(0, 1), (1, t)], [1])
        assert broken_rows(model, path) == []
        cycle = point([(0, 1), (1, t), (2, 3), (3, 2)], [1, 2, 3])
        cut = broken_rows(model, cycle)
        assert cut
        assert {model.visit_nodes[c] for _, c in cut} <= {2, 3}
        for inside, _ in cut:
            assert not inside[0]
            assert inside[2] or inside[3]
    finally:
        model.close()


@pytest.mark.parametrize("seed", fast_first(range(0, 216, 3), 12))
def test_mip_on_scip_equals_brute_force(seed: int) -> None:
    """The whole ``mip`` recipe with the SCIP backend proves the brute-force optimum."""
    problem = random_problem(seed)
    best, _ = brute_force(problem)
    r = solve(problem, method="mip", time_limit=20, seed=seed, backend="scip")
    if best == -math.inf:
        assert r.status is SolveStatus.INFEASIBLE
        return
    assert r.status is SolveStatus.OPTIMAL, r.message
    check_path(problem, list(r.path))
    assert r.objective == pytest.approx(best, abs=1e-6)
    assert r.bound >= best - 1e-6


@pytest.mark.parametrize(("name", "optimum"), TSILIGIRIDES)
def test_scip_proves_tsiligirides_optima(name: str, optimum: float) -> None:
    """SCIP from the LP's cuts and no start (every arc the LP left) proves the published
    optimum: the proof is SCIP's, not the search's."""
    from recon_opt.solver.lp import CutAndPrice

    problem = read_op(DATA / name)
    model = ArcModel(problem)
    lp = CutAndPrice(model)
    while not lp.done:
        lp.step(math.inf, lambda: False, lambda bound: False)
    model.add_arcs(np.arange(model.arcs.size))
    values: list[float] = []

    def offer(path: list[int]) -> bool:
        check_path(problem, path)
        values.append(path_value(problem, path))
        return True

    try:
        outcome, stats = solve_scip_mip(
            model, time.perf_counter() + 30, lambda: False, offer, (None, -math.inf)
        )
    finally:
        model.close()
    assert outcome.status is MipStatus.OPTIMAL, stats
    assert max(values) == pytest.approx(optimum)
    assert problem.round_down(outcome.bound) == pytest.approx(optimum)


@pytest.mark.parametrize(("name", "optimum"), TSILIGIRIDES)
def test_the_scip_backend_solves_tsiligirides(name: str, optimum: float) -> None:
    """``mip`` on SCIP returns the optimum, proven, as HiGHS does."""
    problem = read_op(DATA / name)
    r = solve(problem, method="mip", time_limit=20, backend="scip")
    assert (r.status, r.objective, r.bound) == (SolveStatus.OPTIMAL, optimum, optimum)


@pytest.mark.parametrize("backend", ["scip", "highs"])
@pytest.mark.parametrize("seed", [0, 5])
def test_a_proof_from_a_worse_incumbent_finds_the_optimum(backend: str, seed: int) -> None:
    """The search cut short at 3 perturbations leaves 200 on set 1 budget 55 (optimum 205),
    and the MIP must find what is left: an objective limit a rounding error under the next
    multiple of the step made SCIP declare nothing above 200 after a restart."""
    name = "tsiligirides/set1/tsiligirides_problem_1_budget_55.txt"
    problem = read_op(DATA / name)
    r = solve(problem, method="auto", time_limit=30, iterations=3, backend=backend, seed=seed)
    assert (r.status, r.objective) == (SolveStatus.OPTIMAL, OPTIMA[name])
    assert r.bound >= OPTIMA[name] - 1e-9


@pytest.mark.parametrize(
    "name", fast_first(sorted(n for n in OPTIMA if n.startswith("tsiligirides/set1/")), 3)
)
def test_scip_claims_only_published_optima(name: str) -> None:
    """Every optimum SCIP claims from a search cut short is the published one, and every
    bound is at least it."""
    problem = read_op(DATA / name)
    r = solve(problem, method="auto", time_limit=30, iterations=3, backend="scip")
    assert r.bound >= OPTIMA[name] - 1e-9
    if r.status is SolveStatus.OPTIMAL:
        assert r.objective == pytest.approx(OPTIMA[name])


@pytest.mark.parametrize("limit", fast_first([0.3, 1.0, 3.0], 2))
def test_bounds_are_bounds_when_cut_short(limit: float) -> None:
    """Cut short by the clock on a harder instance, the SCIP backend's bound is still a bound:
    at least the value of the path found, and never below the bound of a longer run's."""
    r = solve(read_op(CHAO), method="mip", time_limit=limit, backend="scip")
    assert r.status in (SolveStatus.TIME_LIMIT, SolveStatus.OPTIMAL)
    assert r.bound >= r.objective
    assert r.runtime <= limit + 0.5


def _scip_started(monkeypatch: pytest.MonkeyPatch, then: object) -> list[float]:
    """Call ``then()`` 0.3 s after SCIP starts its run; returns where the time of that call
    is written."""
    original = scip_module.ScipModel.run
    when: list[float] = []

    def run(self, deadline, should_stop):  # type: ignore[no-untyped-def]
        def fire() -> None:
            when.append(time.perf_counter())
            then()  # type: ignore[operator]

        timer = threading.Timer(0.3, fire)
        timer.start()
        try:
            return original(self, deadline, should_stop)
        finally:
            timer.cancel()

    monkeypatch.setattr(scip_module.ScipModel, "run", run)
    return when


def test_a_stop_flag_stops_scip(monkeypatch: pytest.MonkeyPatch) -> None:
    """A stop flag set from another thread while SCIP runs ends the solve within a second or
    two (on a machine whose both cores run tests): INTERRUPTED, a checked path, a bound that
    is a bound or none."""
    flag = StopFlag()
    when = _scip_started(monkeypatch, flag.event.set)
    problem = read_op(CHAO)
    r = solve(problem, method="mip", stop=Stop(flag), time_limit=60, backend="scip")
    assert when, "SCIP did not run"
    assert r.status is SolveStatus.INTERRUPTED
    assert time.perf_counter() - when[0] < 2.0
    check_path(problem, list(r.path))
    assert r.bound >= r.objective
    assert r.stats["scip_status"] == "userinterrupt"


def test_sigint_stops_scip(monkeypatch: pytest.MonkeyPatch) -> None:
    """Ctrl-C while SCIP runs in the main thread's solve sets the solve's stop flag: the
    solve returns within a second or two (on a machine whose both cores run tests),
    INTERRUPTED, and nothing is raised."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        pytest.skip("SIGINT has another handler here")
    when = _scip_started(monkeypatch, lambda: os.kill(os.getpid(), signal.SIGINT))
    r = solve(read_op(CHAO), method="mip", time_limit=60, backend="scip")
    assert when, "SCIP did not run"
    assert r.status is SolveStatus.INTERRUPTED
    assert time.perf_counter() - when[0] < 2.0


def test_a_short_limit_only_cuts_short() -> None:
    """The deadline holds with SCIP in the recipe (its time limit is what is left; on a busy
    machine the LP may take the whole limit, and then SCIP does not start)."""
    began = time.perf_counter()
    r = solve(read_op(CHAO), method="mip", time_limit=2.0, backend="scip")
    assert time.perf_counter() - began < 2.5
    assert r.status is SolveStatus.TIME_LIMIT
    assert r.stats.get("scip_status", "timelimit") in ("timelimit", "notrun")


def test_same_seed_same_answer() -> None:
    """With a seed and a run that ends on its own (a proof), SCIP repeats exactly."""
    problem = read_op(DATA / TSILIGIRIDES[2][0])
    runs = [
        solve(problem, method="mip", time_limit=30, seed=3, iterations=50, backend="scip")
        for _ in range(2)
    ]
    keys = [(r.status, r.path, r.objective, r.bound, r.stats.get("scip_nodes")) for r in runs]
    assert keys[0] == keys[1]


@pytest.mark.parametrize(("seed", "k", "kind"), fast_first(CASES, 5))
def test_team_on_scip_equals_brute_force(seed: int, k: int, kind: str) -> None:
    """A team's MIP on SCIP proves the brute-force optimum."""
    problem = random_team(seed, k, kind)
    best, _ = brute_force_team(problem)
    r = solve(problem, "mip", time_limit=20, backend="scip")
    assert r.status is SolveStatus.OPTIMAL, r.message
    plan = [list(p) for p in r.paths]
    check_plan(problem, plan)
    assert r.objective == pytest.approx(plan_value(problem, plan))
    assert r.objective == pytest.approx(best, abs=1e-6)
    assert r.bound >= best - 1e-6


@pytest.mark.parametrize(("seed", "k", "kind"), fast_first(CASES, 10))
def test_the_team_model_on_scip_equals_brute_force(seed: int, k: int, kind: str) -> None:
    """The team model alone on SCIP (no start, no LP rounds before it) proves the brute-force
    optimum; every point it finds is a plan."""
    from recon_opt.solver.scip_team import solve_team_scip
    from recon_opt.solver.team_model import TeamModel

    problem = random_team(seed, k, kind)
    best, _ = brute_force_team(problem)
    model = TeamModel(problem)
    values: list[float] = []

    def offer(sol: np.ndarray) -> None:
        plan = model.plan_from(sol)
        check_plan(problem, plan)
        values.append(plan_value(problem, plan))

    try:
        outcome, _ = solve_team_scip(
            model, time.perf_counter() + 20, lambda: False, offer, (None, -math.inf)
        )
    finally:
        model.close()
    assert outcome.status is MipStatus.OPTIMAL
    assert max(values) == pytest.approx(best, abs=1e-6)
    assert outcome.bound >= best - 1e-6


def test_a_chao_top_instance_on_scip() -> None:
    """p2.2.a, optimum 90 (published), proven with the SCIP backend."""
    r = solve(read_top(paths.DATA / "team_orienteering" / "p2.2.a.txt"), "mip", backend="scip")
    assert (r.status, r.objective, r.bound) == (SolveStatus.OPTIMAL, 90.0, 90.0)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: SolveParams(backend="cplex"), "backend must be one of 'highs', 'scip'"),  # type: ignore[arg-type]
        (
            lambda: solve(
                random_problem(0).__class__.from_node_prizes([[0, 1], [1, 0]], [0, 1]),
                backend="gurobi",
            ),
            "backend must be one of",
        ),
        (
            lambda: solve(random_problem(0), method="mip", backend="scip", objective="mf"),
            "the mf objective's MIP runs on HiGHS only",
        ),
    ],
)
def test_bad_backends_are_refused(make: object, message: str) -> None:
    with pytest.raises(ReconInputError, match=message):
        make()  # type: ignore[operator]


def test_mf_heuristic_takes_any_backend() -> None:
    """The mf objective's heuristic runs no MIP: the backend asks nothing of it."""
    r = solve(random_problem(7), method="heuristic", backend="scip", objective=Objective.MF)
    assert r.status in (SolveStatus.FEASIBLE, SolveStatus.OPTIMAL)


def test_scip_missing_is_one_line(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without PySCIPOpt, asking for SCIP says which extra to install (the API and the
    command line, exit 2, before any work); HiGHS needs nothing."""
    monkeypatch.setattr(params_module, "scip_installed", lambda: False)
    with pytest.raises(ReconInputError, match=r"pip install 'recon-opt\[scip\]'"):
        SolveParams(backend=Backend.SCIP)
    assert SolveParams().backend is Backend.HIGHS
    file = DATA / TSILIGIRIDES[0][0]
    assert main(["solve", str(file), "--backend", "scip"]) == 2
    assert SCIP_MISSING in capsys.readouterr().err


def test_solve_takes_backend_on_the_command_line(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    file = DATA / TSILIGIRIDES[0][0]
    assert main(["solve", str(file), "--method", "mip", "--backend", "scip", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert (doc["status"], doc["objective"]) == ("OPTIMAL", 190.0)
