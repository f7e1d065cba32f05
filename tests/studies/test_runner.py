"""Studies on dask.distributed: every task once on a LocalCluster, resumed after an interrupt,
an interrupt that does not wait for long tasks, a raising task kept as a row, a killed worker's
task retried."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.studies.provenance import code_version
from recon_opt.studies.runner import run_study
from recon_opt.studies.spec import read_spec
from recon_opt.studies.store import ResultStore
from tests.studies.specs import TINY, spec


@pytest.mark.slow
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


STOPS_WITHIN_S = 20.0
"""Seconds from Ctrl-C to the exit of a study whose workers are inside long tasks.  Idle, it
stops within about two seconds (its workers are terminated, and the client and the cluster
close); on a busy machine, with the other core taken, each of those steps gets a fraction of a
core, so the margin is ten times that — and still far below the minutes the tasks would take
if the study waited for them."""


def _inside_their_missions(pid: int, workers: int) -> bool:
    """Whether ``workers`` processes below ``pid`` have loaded HiGHS: a study's worker loads it
    only once it runs a mission (psutil comes with dask.distributed)."""
    import psutil

    inside = 0
    for child in psutil.Process(pid).children(recursive=True):
        try:
            inside += any("highspy" in m.path for m in child.memory_maps())
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
    return inside >= workers


@pytest.mark.slow
def test_an_interrupt_does_not_wait_for_long_tasks(tmp_path: Path) -> None:
    """Ctrl-C once both workers are inside long missions (40 × 40, minutes each): the study
    exits 130 within :data:`STOPS_WITHIN_S` (the local workers are terminated, not waited
    for), with no row.  The signal waits for the workers to be inside their missions, not for
    a fixed time, so a machine slow to start the cluster still tests the same moment."""
    long = "[grid]\nseed = [0, 1]\nn = [40]\nflat = [0.45]\ncorr = [1.0]\nbarrier_check = [false]\n"
    s = spec(tmp_path, long)
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "recon_opt", "study", str(s), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    assert "to run on a local cluster" in proc.stdout.readline()
    deadline = time.perf_counter() + 120
    while not _inside_their_missions(proc.pid, 2):
        assert time.perf_counter() < deadline, "the workers did not start their missions"
        assert proc.poll() is None, proc.communicate()[1]
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    sent = time.perf_counter()
    _, err = proc.communicate(timeout=120)
    took = time.perf_counter() - sent
    assert proc.returncode == 130, err
    assert took < STOPS_WITHIN_S, f"{took:.1f} s to stop"
    assert ResultStore(out).rows() == []


def _deterministic(rows: list[dict[str, object]]) -> dict[str, tuple[object, ...]]:
    fields = ("outcome", "distance_m", "rounds", "status", "objective")
    return {str(r["key"]): tuple(r.get(f) for f in fields) for r in rows}


@pytest.mark.slow
def test_interrupt_then_resume_gives_every_task_once(tmp_path: Path) -> None:
    """Ctrl-C after the first rows: exit 130 within a few seconds, what finished is kept; the
    same command again finishes the rest; the results equal a 1-worker run's."""
    more = TINY.replace("seed = [0, 1, 2, 3]", "seed = [0, 1, 2, 3, 4, 5, 6, 7]")
    s = spec(tmp_path, more)
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "recon_opt", "study", str(s), "--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.perf_counter() + 120
    while time.perf_counter() < deadline and not list((out / "parts").glob("*.parquet")):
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


@pytest.mark.slow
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


@pytest.mark.slow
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
        deadline = time.perf_counter() + 60
        while time.perf_counter() < deadline and not client.processing().get(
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
