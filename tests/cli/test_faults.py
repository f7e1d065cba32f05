"""Faults at the edges of the command line: outputs that cannot be written (a full disk, a
closed or full standard output), two outputs naming one path, files created under the umask,
standard output that holds one JSON document, signals before a command starts and during a
survey, and a frames folder that shows one mission.  Each is one error line or a clean stop,
never a traceback, and never a half-written or stale file."""

from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import subprocess
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.formats import outputs
from tests.paths import DATA

CHAO = DATA / "orienteering" / "chao"


def _benchmark() -> Path:
    return sorted(CHAO.rglob("*.txt"))[0]


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


TWO_OUTPUTS_ONE_PATH = [
    (["mission", "--log", "dup.svg", "--figure", "dup.svg"], "--log and --figure"),
    (["mission", "--save-map", "dup.png", "--figure", "dup.png"], "--save-map and --figure"),
    (["mission", "--save-map", "dup.png", "--figure", "dup"], "--save-map and --figure"),
    (["mission", "--log", "d/x.json", "--frames", "d/x.json"], "--log and --frames"),
    (["survey", "--out", "x.json", "--save-map", "x.json"], "--out and --save-map"),
    (["survey", "--out", "x.png", "--figure", "./x.png"], "--out and --figure"),
]


@pytest.mark.parametrize(("argv", "named"), TWO_OUTPUTS_ONE_PATH)
def test_two_outputs_naming_one_path_are_refused(
    here: Path, capsys: pytest.CaptureFixture[str], argv: list[str], named: str
) -> None:
    """Before any work: one line naming both options, exit 2, nothing written."""
    (here / "d").mkdir()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert named in err[0]
    assert "give each output a path of its own" in err[0]
    assert [p.name for p in here.iterdir()] == ["d"]


FULL_BEFORE_WORK = [
    ["mission", "--figure", "m.png"],
    ["mission", "--log", "m.json"],
    ["survey", "--out", "s.json"],
    ["export", "--out", "ex"],
]


@pytest.mark.parametrize("argv", FULL_BEFORE_WORK)
def test_a_full_file_system_is_refused_before_work(
    here: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    argv: list[str],
) -> None:
    """An output on a file system with no space left is refused up front: exit 2, one line."""
    monkeypatch.setattr(
        outputs.shutil, "disk_usage", lambda _: shutil._ntuple_diskusage(10**9, 10**9, 0)
    )
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "is full (0 bytes free)" in err[0]
    assert list(here.iterdir()) == []


def _enospc(*_: object, **__: object) -> None:
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


@pytest.mark.parametrize(
    ("argv", "target"),
    [
        (["mission", "--log", "m.json"], "m.json"),
        (["survey", "--out", "s.json"], "s.json"),
        (["export", "--out", "ex"], "ex"),
    ],
)
def test_a_disk_that_fills_during_the_write_leaves_no_file(
    here: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    argv: list[str],
    target: str,
) -> None:
    """A write that fails on a full disk: exit 1, one line naming the output, and no file
    (the PDDL export's three files or none)."""
    monkeypatch.setattr(Path, "write_text", _enospc)
    assert main(argv) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith(f"recon-opt: error: cannot write '{target}")
    assert "No space left on device" in err[-1]
    assert sorted(p.name for p in here.rglob("*")) in ([], ["ex"])


@pytest.mark.parametrize(
    "argv",
    [
        ["solve", str(_benchmark()), "--time-limit", "1", "--json"],
        ["mission", "--seed", "1", "--json"],
        ["mission", "--seed", "1", "--log", "-"],
        ["survey"],
    ],
)
def test_standard_output_on_a_full_device(tmp_path: Path, argv: list[str]) -> None:
    """Standard output to ``/dev/full``: exit 1 with one error line, no traceback."""
    with open(os.devnull, "rb") as stdin, open("/dev/full", "w") as full:
        proc = subprocess.run(
            [sys.executable, "-m", "recon_opt", *argv],
            stdin=stdin,
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            cwd=tmp_path,
            timeout=300,
            check=False,
        )
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1] == (
        "recon-opt: error: cannot write standard output: No space left on device "
        "(what it holds is incomplete)"
    )


@pytest.fixture
def umask_022() -> Iterator[None]:
    old = os.umask(0o022)
    yield
    os.umask(old)


@pytest.mark.usefixtures("umask_022")
def test_outputs_are_created_with_the_umask(here: Path) -> None:
    """Files and PDDL exports get the mode the umask gives (0644 under 022), not 0600."""
    assert main(["mission", "--seed", "1", "--log", "m.json", "--save-map", "m.txt"]) == 0
    assert main(["export", "--out", "ex"]) == 0
    made = [here / "m.json", here / "m.txt", *sorted((here / "ex").iterdir())]
    assert len(made) == 5
    assert {oct(p.stat().st_mode & 0o777) for p in made} == {"0o644"}


def test_log_to_standard_output_is_one_json_document(capsys: pytest.CaptureFixture[str]) -> None:
    """``--log -``: standard output is the log alone (the summary is on standard error)."""
    assert main(["mission", "--seed", "1", "--log", "-"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["schema"] == "recon_opt.mission"
    assert "outcome     corridor" in err


def test_a_signal_before_the_command_starts_says_so() -> None:
    """A signal that comes while the program still imports or reads its arguments ends it at
    once with 130 and one line saying nothing was done."""
    code = (
        "import threading, time\n"
        "from recon_opt.cli import EARLY_STOP_NOTE\n"
        "from recon_opt.solver.interrupt import signals_set\n"
        "with signals_set(threading.Event(), working=threading.Event(), "
        "early_note=EARLY_STOP_NOTE):\n"
        "    print('ready', flush=True)\n"
        "    time.sleep(60)\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None
    assert proc.stdout.readline() == "ready\n"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130
    assert err == "recon-opt: interrupted before the command started: nothing was done\n"


@pytest.mark.slow
def test_a_survey_stopped_by_a_signal_writes_nothing(tmp_path: Path) -> None:
    """SIGINT during a long survey: exit 130, neither the instance nor the figure written."""
    argv = ["survey", "--n", "100", "--figure", "s.png", "--out", "s.json"]  # ~4 s here
    proc = subprocess.Popen(
        [sys.executable, "-m", "recon_opt", *argv],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        proc.communicate(timeout=1.5)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_a_frames_folder_shows_one_mission(here: Path) -> None:
    """Frames of a shorter mission into a folder of a longer one's: the longer one's extra
    frames are removed, a user's file beside them is kept."""
    assert main(["mission", "--seed", "4", "--frames", "D"]) == 0
    first = sorted(p.name for p in (here / "D").iterdir())
    (here / "D" / "notes.txt").write_text("mine")
    assert main(["mission", "--seed", "1", "--frames", "D"]) == 0
    second = sorted(p.name for p in (here / "D").iterdir())
    assert len(first) > len(second) - 1
    frames = [n for n in second if n.startswith("round_")]
    assert frames == [f"round_{k:03d}.png" for k in range(len(frames))]
    assert set(second) == {*frames, "mission.gif", "notes.txt"}


def _huge_op_file(path: Path, points: int) -> Path:
    lines = ["100 1", *(f"{k % 97} {k // 97} {k % 10}" for k in range(points))]
    path.write_text("\n".join(lines) + "\n")
    return path


def _huge_oplib_file(path: Path, points: int) -> Path:
    path.write_text(
        f"NAME : huge\nTYPE : OP\nDIMENSION : {points}\nCOST_LIMIT : 100\n"
        "EDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\nEOF\n"
    )
    return path


LIMITS = [
    (["study", "SPEC", "--out", "o", "--workers", "100000"], "at most one worker per core"),
    (["solve", "FILE", "--threads", "100000"], "cores this process may run on"),
    (["mission", "--threads", "100000"], "cores this process may run on"),
    (["solve", "HUGE"], "huge.txt of 600,002 points needs about"),
    (["solve", "HUGE_OPLIB", "--format", "oplib"], "huge.oplib of 1,000,000 points needs about"),
]


@pytest.mark.parametrize(("argv", "message"), LIMITS)
def test_what_the_machine_cannot_hold_is_refused_before_work(
    here: Path, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    """Workers and threads past the cores, and benchmark files whose distances would not fit
    in memory, are refused in one line before anything is allocated or started."""
    spec = here / "spec.toml"
    spec.write_text("[grid]\nseed = [0]\nn = [10]\n")
    files = {
        "SPEC": str(spec),
        "FILE": str(_benchmark()),
        "HUGE": str(_huge_op_file(here / "huge.txt", 600_002)),
        "HUGE_OPLIB": str(_huge_oplib_file(here / "huge.oplib", 1_000_000)),
    }
    assert main([files.get(a, a) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert message in err[0]
    assert not (here / "o").exists()


def _replay_of_another_version(here: Path) -> str:
    assert main(["mission", "--seed", "1", "--log", "r.json"]) == 0
    doc = json.loads((here / "r.json").read_text())
    doc["replay"]["recon_opt_version"] = "9.9.9"
    (here / "r.json").write_text(json.dumps(doc))
    return str(here / "r.json")


def _map(here: Path) -> str:
    assert main(["mission", "--seed", "1", "--save-map", "m.txt", "--baseline", "full"]) == 0
    return str(here / "m.txt")


def _overflowing_op(here: Path) -> str:
    (here / "big.txt").write_text("100 1\n0 0 0\n1 1 0\n1e308 4 5\n2 2 3\n")
    return str(here / "big.txt")


REFUSED = [
    (["mission", "--map", _map, "--n", "30"], "--n cannot be given with --map"),
    (["mission", "--map", _map, "--flat", "0.7"], "--flat cannot be given with --map"),
    (
        ["mission", "--endurance", "100", "--phase1", "lawnmower"],
        "endurance 100 m is shorter than the phase-1 lawnmower",
    ),
    (["solve", _overflowing_op], "big.txt line 4: coordinates 1e+308, 4 are too large"),
    (["solve", str(_benchmark()), "--objective", "expected"], "use --objective coverage or mf"),
    (["survey", "--n", "10000"], "about 25,000,000 hypotheses in each of its 2 gaps"),
]


@pytest.mark.parametrize(("argv", "message"), REFUSED)
def test_inputs_that_would_be_ignored_or_misread_are_refused(
    here: Path, capsys: pytest.CaptureFixture[str], argv: list[object], message: str
) -> None:
    """Options a command would ignore, an endurance that cannot fly phase 1, coordinates that
    overflow, an objective a file cannot support, a grid too large: one line saying which and
    why, exit 2, no warning printed."""
    words = [a(here) if callable(a) else a for a in argv]
    capsys.readouterr()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main([str(w) for w in words]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert message in err[0]


def test_a_replay_of_another_version_says_so(
    here: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A log written by another version replays, with a note that its flight may differ."""
    log = _replay_of_another_version(here)
    capsys.readouterr()
    assert main(["mission", "--replay", log]) == 0
    out, err = capsys.readouterr()
    assert f"note: {log} was written by recon-opt 9.9.9; this is" in err
    assert "replay      the same outcome, distance and corridor" in out


def test_export_method_has_its_help(capsys: pytest.CaptureFixture[str]) -> None:
    """Every option of ``export`` has a help text."""
    assert main(["export", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    assert "--method {auto,mip,heuristic} how the round's plan is found" in help_text


def test_a_fleet_says_how_it_ended_and_numbers_its_steps(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A fleet that runs out of endurance reports its makespan until then, not "to the
    decision"; its progress lines are numbered 1, 2, 3, … in the order they happen."""
    argv = ["mission", "--vehicles", "2", "--seed", "11", "--flat", "0.55", "--endurance", "1500"]
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert "to the decision" not in out
    assert "until it ended (endurance)" in out
    steps = [
        int(line.split(":")[0].split()[1]) for line in err.splitlines() if line.startswith("step")
    ]
    assert steps == list(range(1, len(steps) + 1))
    assert steps


@pytest.mark.parametrize("option", ["--log", "--save-map", "--figure"])
def test_an_output_that_is_a_device_or_a_link_is_refused(
    here: Path, capsys: pytest.CaptureFixture[str], option: str
) -> None:
    """An output is written by a rename over its target, which would put a file where a
    device, a pipe or a link was: a pipe and a link (even with ``--force``) are refused
    before any work, and stay as they were."""
    (here / "real.txt").write_text("mine")
    (here / "link.png").symlink_to(here / "real.txt")
    os.mkfifo(here / "pipe.png")
    for target in (here / "pipe.png", here / "link.png"):
        assert main(["mission", "--seed", "1", option, str(target), "--force"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1
        assert "is not a regular file" in err[0] or "is a link" in err[0]
    assert (here / "pipe.png").is_fifo()
    assert (here / "link.png").is_symlink()
    assert (here / "real.txt").read_text() == "mine"
