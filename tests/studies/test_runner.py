"""Studies on dask.distributed: a spec checked before anything runs, every task once, resumed
after an interrupt, a raising task kept as a row, a killed worker's task retried."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from recon_opt import __version__
from recon_opt.cli import main
from recon_opt.models import ReconInputError
from recon_opt.models.fleet import DEFAULT_SPEED_MPS
from recon_opt.studies.fleet_report import fleet_label, fleet_table, write_fleet_figure
from recon_opt.studies.provenance import code_version
from recon_opt.studies.runner import run_study
from recon_opt.studies.spec import read_spec
from recon_opt.studies.store import ResultStore
from recon_opt.studies.tasks import run_task

TSILIGIRIDES = Path(__file__).resolve().parent / "data" / "orienteering" / "tsiligirides"

TINY = f"""
[[grid]]
seed = [0, 1, 2, 3]
n = [8]
planner = ["greedy"]

[[grid]]
seed = [0]
n = [8]
baseline = ["full"]

[solve]
files = {{tsil = "{TSILIGIRIDES}/set2/*_budget_[12]5.txt"}}
method = ["heuristic"]
iterations = [20]
time_limit = [30]
"""


def spec(tmp_path: Path, text: str = TINY, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


BAD = [
    ("[grid]\nseed = [0]\ncolour = ['red']\n", "s.toml line 3: [grid] has no option 'colour'"),
    ("[grid]\nseed = [0]\nflat = [0.5, 1.5]\n", "s.toml line 3: [grid] flat = 1.5"),
    ("[grid]\nseed = [-1]\n", "s.toml line 2: [grid] seed = -1"),
    ("[grid]\nplanner = ['astar']\n", "line 2: [grid] planner = 'astar': argument --planner"),
    ("[grid]\nlog = ['x.json']\n", "line 2: [grid] has no option 'log'"),
    ("[grid]\nplanner = ['greedy']\nbaseline = ['full']\n", "line 2: [grid] planner = 'greedy'"),
    ("[grid]\nseed = []\n", "[grid] seed lists no value"),
    (
        "[grid]\nvehicles = [1]\ncomms_loss = [0.3]\n",
        "line 3: [grid] comms_loss = 0.3: --comms-loss needs a fleet",
    ),
    ("[grid]\nvehicles = [2]\ncomms_loss = [2.0]\n", "line 3: [grid] comms_loss = 2.0"),
    ("[solve]\nfiles = {x = 'none/*.txt'}\nmethod = ['auto']\n", "files 'x' match no file"),
    ("[solve]\nmethod = ['auto']\n", "files must map set names to globs"),
    ("[rounds]\nseed = [0]\ntime_limit = [0]\n", "line 3: [rounds] time_limit = 0"),
    ("[study]\nx = 1\n", "unknown table [study]"),
    ("", "the spec has no tasks"),
    ("[grid\nseed = 1", "not valid TOML"),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_bad_specs_are_refused_before_anything_runs(
    tmp_path: Path, text: str, message: str
) -> None:
    """An unknown option, a bad value, a bad table or bad TOML: an error naming the line."""
    with pytest.raises(ReconInputError) as info:
        read_spec(spec(tmp_path, text))
    assert message in str(info.value)


def test_a_spec_spans_its_grids(tmp_path: Path) -> None:
    """Each table's cartesian product: 4 greedy missions, 1 baseline, 2 files × 1 method."""
    tasks = read_spec(spec(tmp_path))
    assert [t.kind for t in tasks].count("mission") == 5
    assert [t.kind for t in tasks].count("solve") == 2
    assert len({t.key for t in tasks}) == 7


@pytest.mark.parametrize(
    ("spec", "n_tasks"),
    [
        ("mission_study", 2970),
        ("fleet_study", 1890),
        ("shorter_missions", 6840),
        ("mf_missions", 540),
    ],
)
def test_the_committed_studies_read(spec: str, n_tasks: int) -> None:
    """Every study kept in experiments/ is a valid spec of distinct missions."""
    path = Path(__file__).parents[1] / "experiments" / "studies" / f"{spec}.toml"
    tasks = read_spec(path)
    assert len(tasks) == len({t.options for t in tasks}) == n_tasks


def test_fleet_rows_carry_the_makespan_and_the_rendezvous(tmp_path: Path) -> None:
    """An option that needs another (``comms_loss`` needs ``vehicles``) is checked beside it;
    a fleet's row has its makespan, size, rendezvous and lost exchanges, and one vehicle's
    makespan is its distance at the default speed."""
    text = """
[[grid]]
seed = [1]
n = [12]
flat = [0.55]
vehicles = [1]
time_limit = [0.5]

[[grid]]
seed = [1]
n = [12]
flat = [0.55]
vehicles = [2]
comms_loss = [0.0, 1.0]
rendezvous_every = [900]
window = [120]
time_limit = [0.5]
"""
    one, two, lost = (run_task(t) for t in read_spec(spec(tmp_path, text)))
    assert [r["error"] for r in (one, two, lost)] == [None, None, None]
    assert (one["fleet_size"], one["rendezvous"]) == (1, 0)
    assert one["makespan_s"] == pytest.approx(one["distance_m"] / DEFAULT_SPEED_MPS)
    assert (two["fleet_size"], two["exchanges_lost"]) == (2, 0)
    assert two["rendezvous"] >= 1
    assert two["makespan_s"] < two["distance_m"] / DEFAULT_SPEED_MPS
    assert lost["exchanges_lost"] == lost["rendezvous"] >= 1


def test_two_workers_run_every_task_once_and_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """On a 2-worker LocalCluster every task runs once and its row has the task's options and
    summary; the same command again runs nothing; the report prints both tables."""
    out = tmp_path / "out"
    assert main(["study", str(spec(tmp_path)), "--out", str(out), "--workers", "2"]) == 0
    rows = ResultStore(out).rows()
    assert len(rows) == 7
    assert all(r["error"] is None for r in rows)
    missions = [r for r in rows if r["kind"] == "mission"]
    assert {r["outcome"] for r in missions} <= {"corridor", "no_passage"}
    assert all(r["worker"] and r["wall_s"] > 0 for r in rows)
    assert {r["code"] for r in rows} == {code_version()}
    assert not list((out / "parts").iterdir())
    capsys.readouterr()
    assert main(["study", str(spec(tmp_path)), "--out", str(out), "--workers", "2"]) == 0
    assert "7 already in" in capsys.readouterr().out
    assert main(["study", "report", str(out), "--markdown"]) == 0
    printed = capsys.readouterr().out
    assert "| with corridor |" in printed or "| without corridor |" in printed
    assert "| tsil | heuristic |" in printed
    assert (out / "missions.png").read_bytes().startswith(b"\x89PNG")
    assert main(["study", "report", str(out), "--against", "greedy+barrier"]) == 0
    paired = [ln.split() for ln in capsys.readouterr().out.splitlines() if " greedy+barrier " in ln]
    assert [ln[2:4] for ln in paired if "full" in ln] == [["full", "greedy+barrier"]]
    assert main(["study", "report", str(out), "--against", "astar"]) == 2
    assert "against: no mission of the study flew 'astar'" in capsys.readouterr().err


def test_an_interrupt_does_not_wait_for_long_tasks(tmp_path: Path) -> None:
    """Ctrl-C while both workers are inside long missions (40 × 40, minutes each; the 20 × 20
    ones this test flew first now end within its 3 s on a fast machine): the study exits 130
    within a few seconds (the local workers are terminated, not waited for), with no row."""
    long = "[grid]\nseed = [0, 1]\nn = [40]\nflat = [0.45]\ncorr = [1.0]\nbarrier_check = [false]\n"
    s = spec(tmp_path, long)
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "recon_opt", "study", str(s), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    assert "to run on a local cluster" in proc.stdout.readline()
    time.sleep(3)  # the workers are inside their missions
    proc.send_signal(signal.SIGINT)
    sent = time.perf_counter()
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert time.perf_counter() - sent < 3  # waiting for the workers' tasks took about 5 s
    assert ResultStore(out).rows() == []


def _deterministic(rows: list[dict[str, object]]) -> dict[str, tuple[object, ...]]:
    fields = ("outcome", "distance_m", "rounds", "status", "objective")
    return {str(r["key"]): tuple(r.get(f) for f in fields) for r in rows}


def test_interrupt_then_resume_gives_every_task_once(tmp_path: Path) -> None:
    """Ctrl-C after the first rows: exit 130 within a few seconds, what finished is kept; the
    same command again finishes the rest; the results equal a 1-worker run's."""
    more = TINY.replace("seed = [0, 1, 2, 3]", "seed = [0, 1, 2, 3, 4, 5, 6, 7]")
    s = spec(tmp_path, more)
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "recon_opt", "study", str(s), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not list((out / "parts").glob("*.parquet")):
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    sent = time.perf_counter()
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert time.perf_counter() - sent < 15
    kept = ResultStore(out).rows()
    assert 1 <= len(kept) < 11
    assert subprocess.run(argv, capture_output=True, timeout=300).returncode == 0
    rows = ResultStore(out).rows()
    assert len(rows) == 11
    single = tmp_path / "single"
    assert run_study(read_spec(s), ResultStore(single), workers=1).finished == 11
    assert _deterministic(rows) == _deterministic(ResultStore(single).rows())


def test_a_raising_task_is_a_row_with_its_error(tmp_path: Path) -> None:
    """A task whose map file is gone when it runs: its row says why; the others run."""
    chart = tmp_path / "chart.txt"
    chart.write_text("....\n.##.\n....\n####\n")
    s = spec(tmp_path, f"[grid]\nmap = ['{chart}']\nplanner = ['greedy', 'auto']\n")
    tasks = read_spec(s)
    chart.unlink()
    outcome = run_study(tasks, ResultStore(tmp_path / "out"), workers=1)
    assert outcome.failed == 2
    rows = ResultStore(tmp_path / "out").rows()
    assert all("does not exist" in str(r["error"]) for r in rows)


def test_a_killed_worker_has_its_task_retried(tmp_path: Path) -> None:
    """A worker process killed while it runs a task: Dask retries the task elsewhere, and every
    task ends with a row and no error."""
    from distributed import Client, LocalCluster

    text = "[grid]\nseed = [0, 1, 2, 3]\nn = [14]\nplanner = ['heuristic']\niterations = [200]\n"
    tasks = read_spec(spec(tmp_path, text))
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None)
    with cluster, Client(cluster) as client:
        store = ResultStore(tmp_path / "out")
        result: list[object] = []
        runner = threading.Thread(
            target=lambda: result.append(
                run_study(tasks, store, scheduler=cluster.scheduler_address)
            )
        )
        runner.start()
        deadline = time.time() + 60
        while time.time() < deadline and not client.processing().get(
            next(iter(client.scheduler_info()["workers"]), ""), ()
        ):
            time.sleep(0.05)
        pids = client.run(os.getpid)
        os.kill(next(iter(pids.values())), signal.SIGKILL)
        runner.join(timeout=300)
    assert result, "the study did not end"
    rows = store.rows()
    assert len(rows) == 4
    assert all(r["error"] is None for r in rows)


def _row(seed: int, exists: bool, makespan: float, distance: float, **fleet: object) -> dict:  # type: ignore[type-arg]
    outcome = "corridor" if exists else "no_passage"
    return {
        "kind": "mission",
        "seed": seed,
        "corridor_exists": exists,
        "outcome": outcome,
        "makespan_s": makespan,
        "distance_m": distance,
        "error": None,
        **fleet,
    }


def test_the_fleet_table_pairs_each_fleet_with_one_vehicle_on_its_seabed(tmp_path: Path) -> None:
    """Ratios are to the one-vehicle row of the same seabed; lost exchanges are counted; a
    row with an error is counted apart; the figure is written."""
    rows = [
        _row(0, True, 1000.0, 1500.0, vehicles=1),
        _row(1, False, 2000.0, 3000.0, vehicles=1),
        _row(0, True, 500.0, 1800.0, vehicles=2, rendezvous=2, exchanges_lost=1, comms_loss=0.3),
        _row(1, False, 1000.0, 3000.0, vehicles=2, rendezvous=1, exchanges_lost=0, comms_loss=0.3),
        _row(0, True, 900.0, 3000.0, vehicles=2, never_surface=True),
        {**_row(1, False, 1.0, 1.0, vehicles=2, never_surface=True), "error": "AuditError: x"},
    ]
    lines = fleet_table(rows).splitlines()
    loss = next(ln for ln in lines if ln.startswith("all") and "loss 0.3" in ln).split()
    assert loss[5:10] == ["2", "2", "of", "2", "0.21"]  # n, right, makespan h
    assert "0.50 / 0.50" in " ".join(loss)  # makespan ratios 0.5 and 0.5
    assert "1 of 3" in " ".join(loss)  # exchanges lost
    never = next(ln for ln in lines if ln.startswith("all") and "never surfacing" in ln)
    assert never.split()[4] == "1"
    assert never.rstrip().endswith("1")  # one row with an error
    assert write_fleet_figure(rows, tmp_path) == tmp_path / "fleets.png"
    assert fleet_label(rows[4]) == "2 never surfacing"


def test_the_mission_table_names_what_each_planner_was_told() -> None:
    """Rows that differ only in a planning option (the horizon, the confidence) are separate
    lines of the missions table, each named by its method and that option; a row that set
    none is named by its method alone."""
    from recon_opt.studies.report import mission_table

    base = {
        "kind": "mission",
        "error": None,
        "corridor_exists": True,
        "outcome": "corridor",
        "distance_m": 9000.0,
        "oracle_distance_m": 8000.0,
        "full_distance_m": 30000.0,
        "rounds": 3,
        "replans": 1,
        "planning_median_s": 0.1,
        "seed": 0,
        "flat": 0.55,
    }
    rows = [
        {**base, "method": "auto+barrier", "horizon": None, "confidence": float("nan")},
        {**base, "method": "auto+barrier+expected", "horizon": 2000.0, "confidence": None},
        {**base, "method": "auto+barrier", "horizon": None, "confidence": 0.9},
    ]
    body = mission_table(rows).splitlines()[2:]
    named = sorted(line.split("  ")[1].strip() for line in body)
    assert named == [
        "auto+barrier",
        "auto+barrier confidence=0.9",
        "auto+barrier+expected horizon=2000",
    ]


def _flown(seed: int, method: str, distance: float, outcome: str = "corridor") -> dict:  # type: ignore[type-arg]
    return {
        "kind": "mission",
        "error": None,
        "seed": seed,
        "flat": 0.55,
        "corridor_exists": seed < 3,
        "outcome": outcome,
        "distance_m": distance,
        "rounds": 2,
        "planning_median_s": 0.5 if method.endswith("mf") else 0.1,
        "method": method,
    }


def test_the_paired_table_compares_each_method_with_the_default_seabed_by_seabed() -> None:
    """Each method is paired with the default method on the seabeds both flew: shorter, same
    (within a metre) and longer missions counted, ratios per seabed, right outcomes of each; a
    seabed only one of them flew, and a row with an error, are left out."""
    from recon_opt.studies.paired import paired_table
    from recon_opt.studies.report import seabed_of

    rows = [
        _flown(0, "auto+barrier", 10_000.0),
        _flown(1, "auto+barrier", 12_000.0),
        _flown(2, "auto+barrier", 8_000.0),
        _flown(3, "auto+barrier", 9_000.0, "no_passage"),
        _flown(0, "auto+barrier+mf", 9_000.0),
        _flown(1, "auto+barrier+mf", 12_000.5),
        _flown(2, "auto+barrier+mf", 16_000.0, "no_passage"),
        _flown(4, "auto+barrier+mf", 1_000.0, "no_passage"),
        {**_flown(3, "auto+barrier+mf", 1.0, "no_passage"), "error": "AuditError: x"},
    ]
    text = paired_table(rows, markdown=True)
    assert text is not None
    head, _, *body = [[c.strip() for c in ln.strip("|").split("|")] for ln in text.splitlines()]
    assert len(body) == 1  # no seabed without a corridor flown by both
    cells = dict(zip(head, body[0], strict=True))
    assert cells["method"] == "auto+barrier+mf"
    assert cells["against"] == "auto+barrier"
    assert cells["n"] == "3"
    assert cells["distance km (median, method / against)"] == "12.0 / 10.0"
    assert cells["× against (median / p90)"] == "1.00 / 2.00"
    assert cells["shorter / same / longer"] == "1 / 1 / 1"
    assert cells["right outcome (method / against)"] == "2 / 3 of 3"
    assert cells["planning s per round (method / against)"] == "0.50 / 0.10"
    assert paired_table(rows[:4]) is None  # nothing to pair with
    # an option a row did not set reads back as None, or as NaN: the same seabed either way
    assert seabed_of({"seed": 1, "n": float("nan")}) == seabed_of({"seed": 1, "n": None})
    assert paired_table([r for r in rows if r["method"].endswith("mf")]) is None


@pytest.mark.parametrize(
    ("reference", "message"),
    [
        ("astar", "against: no mission of the study flew 'astar'"),
        ("", "against: no mission of the study flew ''"),
        ("auto+barrier ", "its methods are 'auto+barrier', 'auto+barrier+mf'"),
    ],
)
def test_a_reference_no_mission_flew_is_refused(reference: str, message: str) -> None:
    from recon_opt.studies.paired import paired_table

    rows = [_flown(0, "auto+barrier", 1.0), _flown(0, "auto+barrier+mf", 1.0)]
    with pytest.raises(ReconInputError, match=message.replace("+", r"\+")):
        paired_table(rows, reference)


def test_the_report_says_which_code_made_the_rows() -> None:
    """Versions ranked by rows; rows from before the store recorded the code (no value, or a
    missing one read back as NaN) are "unrecorded"."""
    from recon_opt.studies.report import code_summary

    rows = [{"code": "0.1.0+ga"}] * 2 + [{"code": "0.1.0+gb"}, {}, {"code": float("nan")}]
    assert code_summary(rows) == "0.1.0+ga (2 rows), unrecorded (2 rows), 0.1.0+gb (1 row)"


def test_the_code_version_names_the_commit_of_a_checkout() -> None:
    """In a git checkout (as CI runs the tests) the version carries its commit; else it is
    the package version."""
    checkout = (Path(__file__).resolve().parents[1] / ".git").exists()
    assert (
        code_version().startswith(__version__ + "+g") if checkout else code_version() == __version__
    )


def test_the_solver_table_keeps_mf_runs_apart() -> None:
    """A round solved on the mf metric is its own line of the solver table, and its value is
    compared only with other mf runs of that round (a coverage value is not its best known)."""
    from recon_opt.studies.report import solver_table

    base = {"kind": "round", "error": None, "set": "recon", "seed": 0, "n": 20, "flat": 0.5}
    base |= {"corr": 2.0, "lam": None, "method": "auto", "time_limit": 10.0, "status": "OPTIMAL"}
    base |= {"runtime": 0.5, "time_to_first": 0.01}
    rows = [
        {**base, "objective_kind": "coverage", "objective": 9000.0, "bound": 9000.0},
        {**base, "objective_kind": "mf", "objective": 4000.0, "bound": 4000.0},
    ]
    head, _, *body = [
        [c.strip() for c in line.strip("|").split("|")]
        for line in solver_table(rows, markdown=True).splitlines()
    ]
    at_best = head.index("at best known")
    assert sorted((cells[0], cells[at_best]) for cells in body) == [
        ("recon", "100 %"),
        ("recon (mf)", "100 %"),
    ]
