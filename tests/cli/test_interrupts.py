"""Ctrl-C at random moments: no crash, no traceback, exit 0 or 130, nothing half-written.

Fifty SIGINTs at seeded random times (0.5–4 s after the start) across ``solve``, ``export``
and ``mission``, two processes at a time.  A command that finished first exits 0; one that
was stopped exits 130 within :data:`STOP_WITHIN_S`, prints what it has (strict JSON with
``--json``) and leaves every output either whole or absent, and no temporary file behind.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from recon_opt.cli import main

RUNS = 50
STOP_WITHIN_S = 10.0
"""Seconds from the signal to the exit.  On an idle machine, with two such processes on two
cores, a solve stops within about a second and a mission within two; when the machine is busy
(the other core taken as well) each process gets a fraction of a core and the same stop takes
several times longer in wall clock, hence the margin.  It still tells a command that stops
from one that runs on: the solves and the export are given a 60 s time limit, and a mission
flies for longer than this."""

LIMIT = ["--time-limit", "60"]


@pytest.fixture(scope="module")
def round_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("round") / "round.json"
    assert main(["survey", "--seed", "0", "--out", str(path)]) == 0
    return path


def commands(round_file: Path, work: Path) -> list[list[str]]:
    return [
        ["solve", str(round_file), "--json", *LIMIT],
        ["solve", str(round_file), "--method", "mip", *LIMIT],
        ["export", str(round_file), "--out", str(work / "pddl"), *LIMIT],
        [
            "mission",
            "--seed",
            "0",
            "--log",
            str(work / "m.json"),
            "--figure",
            str(work / "m.png"),
            "--frames",
            str(work / "frames"),
        ],
        ["mission", "--seed", "1", "--json", "--barrier-check"],
    ]


def interrupt_once(argv: list[str], at: float, work: Path) -> tuple[int, str, str, float]:
    """Run ``recon-opt argv`` in ``work``, send SIGINT after ``at`` s; exit status, output,
    errors and the seconds from the signal to the exit (0 if it ended before)."""
    proc = subprocess.Popen(
        [sys.executable, "-X", "faulthandler", "-m", "recon_opt", *argv],
        cwd=work,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(at)
    sent = time.perf_counter()
    stopping = proc.poll() is None
    if stopping:
        proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=STOP_WITHIN_S + 5 if stopping else 120)
    except subprocess.TimeoutExpired:  # still running: where it is goes to stderr
        proc.send_signal(signal.SIGABRT)
        out, err = proc.communicate()
    return proc.returncode, out, err, (time.perf_counter() - sent) if stopping else 0.0


def check_outputs(argv: list[str], code: int, out: str, work: Path) -> None:
    """Every output is whole or absent; no temporary file is left."""
    leftovers = [p for p in work.rglob("*") if p.name.startswith(".") or p.suffix == ".tmp"]
    assert not leftovers, leftovers
    if "--json" in argv and out.strip():
        doc = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-strict JSON {c}"))
        if argv[0] == "solve" and code == 130:
            assert doc["status"] == "INTERRUPTED"
            assert doc["bound"] is None or doc["bound"] >= doc["objective"]
    if argv[0] == "export":
        written = (
            [p.name for p in (work / "pddl").glob("*.pddl")] if (work / "pddl").exists() else []
        )
        assert len(written) in (0, 3), written
        if code == 130:
            assert written == []
    if argv[0] == "mission" and (work / "m.json").exists():
        log = json.loads((work / "m.json").read_text())
        assert log["outcome"] in ("corridor", "no_passage", "endurance", "interrupted")
    if (work / "m.png").exists():
        assert (work / "m.png").read_bytes().startswith(b"\x89PNG")
    if (work / "frames").exists():
        frames = list((work / "frames").iterdir())
        assert frames == [] or (work / "frames" / "mission.gif") in frames


@pytest.mark.slow
def test_sigint_at_random_moments(round_file: Path, tmp_path: Path) -> None:
    """Fifty interrupts: exit 0 or 130, no traceback, within the time, outputs whole."""
    rng = np.random.default_rng(2026)
    jobs = []
    for k in range(RUNS):
        work = tmp_path / f"run{k:02d}"
        work.mkdir()
        argv = commands(round_file, work)[k % 5]
        # from 0.5 s: before that the interpreter itself is starting, and Ctrl-C there is
        # Python's own KeyboardInterrupt (recon-opt's handlers are the first thing it sets)
        jobs.append((argv, float(rng.uniform(0.5, 4.0)), work))
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda job: interrupt_once(*job), jobs))
    for (argv, at, work), (code, out, err, took) in zip(jobs, results, strict=True):
        what = f"{' '.join(argv[:2])} at {at:.2f} s"
        assert code in (0, 130), f"{what}: exit {code}\n{err}"
        assert "Traceback" not in err, f"{what}:\n{err}"
        assert took <= STOP_WITHIN_S, f"{what}: {took:.2f} s to stop\n{err[-3000:]}"
        check_outputs(argv, code, out, work)


FINISHED_THEN_SIGNALLED = """
import os, signal
from recon_opt import cli

def finished_then_signalled():
    print("done", flush=True)
    os.kill(os.getpid(), signal.SIGINT)
    os.kill(os.getpid(), signal.SIGTERM)
    return 0

cli.main = finished_then_signalled
cli.entry()
"""
"""A program whose command finishes, and is then sent SIGINT and SIGTERM."""


@pytest.mark.slow
def test_a_signal_after_the_command_has_finished_is_ignored() -> None:
    """The program exits with its command's status when a SIGINT or SIGTERM comes after the
    command has finished (while output is flushed), not by the signal."""
    done = subprocess.run(
        [sys.executable, "-c", FINISHED_THEN_SIGNALLED], capture_output=True, text=True, timeout=60
    )
    assert (done.returncode, done.stdout, done.stderr) == (0, "done\n", "")
