"""Faults of studies: a signal at any moment (checking the spec, starting the cluster,
mid-run, compacting) stops the study within seconds with 130, keeps every finished row and
leaves no worker behind; a folder of another study, a corrupt store, an unreachable scheduler
and more workers than cores are one line each."""

from __future__ import annotations

import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from recon_opt.cli import main
from recon_opt.studies.store import ResultStore
from tests.studies.specs import spec as write_spec

MISSIONS = "[grid]\nseed = [0, 1, 2, 3, 4, 5]\nn = [20]\nplanner = ['greedy']\n"
"""Six short missions: the cluster's start, the run and the compaction each take a second or
two, so random moments fall in all of them."""
STOP_WITHIN_S = 4.0
"""A study ends within 2 s of a signal on a quiet machine; the margin is for a busy one."""


def _study(spec: Path, out: Path, *extra: str) -> subprocess.Popen[str]:
    argv = [sys.executable, "-m", "recon_opt", "study", str(spec), "--out", str(out), *extra]
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _family(pid: int) -> list[psutil.Process]:
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


@pytest.mark.slow
def test_a_signal_at_thirty_random_moments(tmp_path: Path) -> None:
    """SIGINT or SIGTERM at 30 random moments of a study: each run exits 130 (or 0 if it had
    finished) within seconds, with no traceback, every row in the store a finished task, and
    no worker process left; the same command then completes the study."""
    spec = write_spec(tmp_path, MISSIONS)
    rng = random.Random(7)
    for k in range(30):
        out = tmp_path / f"out{k}"
        proc = _study(spec, out, "--workers", "2")
        time.sleep(rng.uniform(0.0, 7.0))
        workers = _family(proc.pid)
        sent = time.perf_counter()
        proc.send_signal(rng.choice([signal.SIGINT, signal.SIGTERM]))
        printed, err = proc.communicate(timeout=60)
        took = time.perf_counter() - sent
        assert proc.returncode in (0, 130), err
        assert "Traceback" not in err, err
        assert took <= STOP_WITHIN_S or proc.returncode == 0, f"run {k}: {took:.1f} s"
        _, alive = psutil.wait_procs(workers, timeout=5)
        assert not alive, f"run {k}: {alive} left behind"
        if out.exists():
            assert all(r["error"] is None for r in ResultStore(out).rows())
        if "finished" in printed and not (out / "results.parquet").exists():
            assert "no rows yet" in printed, printed
    assert main(["study", str(spec), "--out", str(tmp_path / "out0"), "--workers", "2"]) == 0
    assert len(ResultStore(tmp_path / "out0").rows()) == 6


@pytest.mark.slow
def test_a_signal_during_the_spec_check_stops_it(tmp_path: Path) -> None:
    """A spec of 18,000 missions takes seconds to check: a signal then stops the check at
    once, with 130 and nothing written."""
    big = "[grid]\nseed = [" + ", ".join(map(str, range(1800))) + "]\nn = [20]\n"
    big += "confidence = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95]\n"
    proc = _study(write_spec(tmp_path, big), tmp_path / "out")
    time.sleep(2.5)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert time.perf_counter() - sent <= STOP_WITHIN_S
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


def _folder_of_a_user(tmp_path: Path) -> Path:
    out = tmp_path / "out"
    out.mkdir()
    (out / "spec.toml").write_text("# my notes, not a spec\n")
    return out


def _folder_of_another_study(tmp_path: Path) -> Path:
    out = tmp_path / "out"
    ResultStore(out).add({"key": "0123456789abcdef", "kind": "mission", "error": None})
    return out


def _corrupt_results(tmp_path: Path) -> Path:
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.parquet").write_text("junk")
    return out


def _corrupt_part(tmp_path: Path) -> Path:
    out = tmp_path / "out"
    (out / "parts").mkdir(parents=True)
    (out / "parts" / "x.parquet").write_bytes(b"12345")
    return out


FOLDERS = [
    (_folder_of_a_user, [], "has a spec.toml that is not s.toml"),
    (_folder_of_another_study, [], "holds 1 rows of tasks that s.toml does not have"),
    (_corrupt_results, [], "results.parquet' is not a readable parquet file"),
    (_corrupt_part, [], "x.parquet' is not a readable parquet file"),
    (_corrupt_part, ["report"], "x.parquet' is not a readable parquet file"),
    (lambda p: p / "out", ["--workers", "100000"], "at most one worker per core"),
]


@pytest.mark.parametrize(("make", "extra", "message"), FOLDERS)
def test_bad_study_folders_are_one_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    make: object,
    extra: list[str],
    message: str,
) -> None:
    """Before anything runs: exit 2, one line naming the file or the folder, and what was
    there left as it was."""
    spec = write_spec(tmp_path, MISSIONS)
    out = make(tmp_path)  # type: ignore[operator]
    before = sorted((p.name, p.read_bytes()) for p in out.rglob("*") if p.is_file())
    argv = (
        ["study", "report", str(out)]
        if extra == ["report"]
        else ["study", str(spec), "--out", str(out), *extra]
    )
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert message in err[0]
    assert sorted((p.name, p.read_bytes()) for p in out.rglob("*") if p.is_file()) == before


def test_another_study_folder_is_taken_with_force(tmp_path: Path) -> None:
    """``--force`` adds a study's rows to a folder that holds another's."""
    spec = write_spec(tmp_path, "[grid]\nseed = [0]\nn = [8]\nplanner = ['greedy']\n")
    out = _folder_of_another_study(tmp_path)
    assert main(["study", str(spec), "--out", str(out), "--workers", "1", "--force"]) == 0
    assert len(ResultStore(out).rows()) == 2


@pytest.mark.slow
def test_an_unreachable_scheduler_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A scheduler no one listens at (port 1): exit 2 and one line naming it, after the
    client's 10 s of trying."""
    argv = [
        "study",
        str(write_spec(tmp_path, MISSIONS)),
        "--out",
        str(tmp_path / "o"),
        "--scheduler",
        "tcp://127.0.0.1:1",
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("recon-opt: error: cannot reach the scheduler at 'tcp://127.0.0.1:1'")
