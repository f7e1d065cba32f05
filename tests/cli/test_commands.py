"""The command line: the survey job, its outputs, and clear errors for bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from recon_opt.cli import main


def test_survey_prints_and_writes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`survey` prints the instance size and writes the instance and the figure."""
    out, fig = tmp_path / "inst.json", tmp_path / "survey.png"
    assert main(["survey", "--seed", "3", "--out", str(out), "--figure", str(fig)]) == 0
    text = capsys.readouterr().out
    for word in ("col 0", "col 10", "col 19", "open", "waypoints", "total reward"):
        assert word in text
    doc = json.loads(out.read_text())
    assert doc["schema"] == "recon_opt.instance"
    assert doc["version"] == 1
    assert fig.read_bytes().startswith(b"\x89PNG")
    # our own figure may be refreshed; the instance may not be overwritten silently
    assert main(["survey", "--seed", "3", "--figure", str(fig)]) == 0
    assert main(["survey", "--seed", "3", "--out", str(out)]) == 2
    assert main(["survey", "--seed", "3", "--out", str(out), "--force"]) == 0


def test_map_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A seabed can come from an ASCII map file."""
    m = tmp_path / "map.txt"
    m.write_text("\n".join(["." * 9] * 9))
    assert main(["survey", "--map", str(m)]) == 0
    assert "9x9 cells" in capsys.readouterr().out


def _write(tmp_path: Path, name: str, text: str) -> str:
    p = tmp_path / name
    p.write_text(text)
    return str(p)


BAD = [
    (["survey", "--n", "2"], "n must be an integer of at least 3"),
    (["survey", "--flat", "1.2"], "flat fraction must lie in [0, 1]"),
    (["survey", "--flat", "nan"], "flat fraction"),
    (["survey", "--corr", "-1"], "correlation length must be finite and >= 0"),
    (["survey", "--n", "abc"], "invalid int value"),
    (["survey", "--map", "{tmp}/missing.txt"], "does not exist"),
    (["survey", "--map", "@ragged.txt:...\n..\n..."], "ragged"),
    (["survey", "--map", "@odd.txt:...\n.x.\n..."], "unknown character 'x'"),
    (["survey", "--map", "@empty.txt:\n\n"], "empty"),
    (["survey", "--map", '@bad.json:{"schema": '], "not valid JSON"),
    (
        ["survey", "--map", '@v9.json:{"schema": "recon_opt.seabed", "version": 9}'],
        "version 9",
    ),
    (["survey", "--out", "@exists.json:{}"], "exists; pass --force"),
    (["survey", "--figure", "@mine.png:not a png"], "exists; pass --force"),
    (["survey", "--lam", "-3"], "lam (λ) must be a finite number > 0"),
    (["mission", "--lam", "0"], "lam (λ) must be a finite number > 0"),
    (["survey", "--seed", "-1"], "seed must be a whole number in [0, 2**63 - 1], got -1"),
    (["mission", "--seed", "-1"], "seed must be a whole number in [0, 2**63 - 1], got -1"),
    (["mission", "--planner-seed", "-2"], "seed must be a whole number"),
    (["survey", "--n", "10000"], "GB of memory, more than the"),
    (["survey", "--n", "200"], "GB of memory, more than the"),
    (["survey", "--figure", "{tmp}/s.jpg"], "the format '.jpg' is not one of .png, .svg, .pdf"),
    (
        ["survey", "--figure", "@afile.txt:x", "--figure", "{tmp}/afile.txt/m.png"],
        "not a directory",
    ),
    (["survey", "--out", "{tmp}/no/such/dir/i.json"], "does not exist"),
    (["survey", "--out", "/proc/x.json"], "cannot write in '/proc'"),
    (["survey", "--save-map", "@map.txt:..."], "exists; pass --force"),
    (["mission", "--figure", "/proc/x.png"], "cannot write in '/proc'"),
    (["mission", "--log", "/proc/x.json"], "cannot write in '/proc'"),
    (["mission", "--frames", "/proc/xdir"], "cannot write in '/proc'"),
    (["mission", "--frames", "@notadir:x"], "exists and is not a directory"),
    (["mission", "--json", "--log", "-"], "both write to standard output"),
    (["mission", "--planner", "greedy", "--baseline", "full"], "exclude each other"),
    (["mission", "--iterations", "0"], "iterations must be a whole number >= 1"),
    (["mission", "--replay", "{tmp}/none.json"], "does not exist"),
    (["export", "--out", "/proc/x"], "cannot write in '/proc'"),
    (["solve", "@p2.txt:10\t2\n0\t0\t0\n3\t0\t0\n1\t1\t5\n"], "P = 2 paths"),
    (["solve", "@top.txt:n 3\nm 2\ntmax 5.0\n0 0 0\n1 1 5\n3 0 0\n"], "TOP) file"),
    (["solve", "@ok3.txt:5\t1\n0\t0\t0\n1\t1\t0\n", "--seed", "-1"], "seed must be"),
    (["frobnicate"], "invalid choice"),
    (["mission", "--planner", "astar"], "invalid choice"),
    (["mission", "--endurance", "0"], "endurance must be a positive distance"),
    (["mission", "--endurance", "-100"], "endurance must be a positive distance"),
    (["mission", "--map", "@norows.txt:\n"], "the map is empty: it has no rows"),
    (["mission", "--log", "@kept.json:{}"], "exists; pass --force"),
    (["solve", "{tmp}/nothing.json"], "does not exist"),
    (["solve", "@x.dat:1"], "cannot tell the format"),
    (["solve", "@t.txt:10\t1\n0\t0\n"], "truncated"),
    (["solve", "@neg.txt:-1\t1\n0\t0\t0\n1\t1\t0\n"], "Tmax must be >= 0"),
    (["solve", "@nan.txt:5\t1\n0\tnan\t0\n1\t1\t0\n"], "not a finite number"),
    (["solve", "@ok.txt:5\t1\n0\t0\t0\n1\t1\t0\n", "--time-limit", "0"], "time limit must be"),
    (["solve", "@bad.json:{", "--format", "recon"], "not valid JSON"),
    (["solve", "@ok2.txt:5\t1\n0\t0\t0\n1\t1\t0\n", "--order-rows", "mtz"], "invalid choice"),
]


@pytest.mark.parametrize(("argv", "message"), BAD)
def test_bad_input_exit_2_without_traceback(
    tmp_path: Path, argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bad input: exit 2, a one-line message, no traceback, nothing overwritten."""
    args = []
    for a in argv:
        if a.startswith("@"):
            name, text = a[1:].split(":", 1)
            args.append(_write(tmp_path, name, text))
        else:
            args.append(a.replace("{tmp}", str(tmp_path)))
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    assert main(args) == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_module_entry_point_exit_status() -> None:
    """`python -m recon_opt` reports bad input with exit status 2 and no traceback."""
    proc = subprocess.run(
        [sys.executable, "-m", "recon_opt", "survey", "--n", "1"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "n must be an integer of at least 3" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_closed_pipe_ends_quietly() -> None:
    """Output piped into a reader that stops early (``| head``): no traceback."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "recon_opt", "survey", "--n", "30"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert proc.stdout is not None
    assert proc.stderr is not None
    proc.stdout.close()  # the reader is gone before anything is written
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert "Traceback" not in err
    assert proc.returncode in (0, 141)


def test_solve_json_contract(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`solve --json` prints the named keys; op paths are 0-based, start and end included."""
    f = tmp_path / "tiny.txt"
    f.write_text("4\t1\n0\t0\t0\n2\t0\t0\n1\t0\t5\n1\t3\t9\n")
    assert main(["solve", str(f), "--json", "--time-limit", "5"]) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in ("status", "objective", "bound", "gap", "path", "length", "runtime"):
        assert key in doc
    assert doc["status"] == "OPTIMAL"
    assert doc["path"] == [0, 2, 1]
    assert doc["objective"] == 5.0


@pytest.mark.parametrize("order_rows", ["distance", "flow"])
def test_solve_order_rows(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], order_rows: str
) -> None:
    """`--order-rows` reaches the MIP: both rows prove the same optimum."""
    f = tmp_path / "tiny.txt"
    f.write_text("4\t1\n0\t0\t0\n2\t0\t0\n1\t0\t5\n1\t3\t9\n")
    argv = ["solve", str(f), "--json", "--method", "mip", "--order-rows", order_rows]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["status"] == "OPTIMAL"
    assert doc["objective"] == 5.0


def test_solve_recon_instance_ids(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A recon instance's path is given as waypoint ids, from the vehicle's cell."""
    inst = tmp_path / "i.json"
    assert main(["survey", "--n", "10", "--seed", "2", "--out", str(inst)]) == 0
    capsys.readouterr()
    assert main(["solve", str(inst), "--json", "--time-limit", "2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["path"][0] == "wp_r9_c9"


def test_mission_json_contract(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`mission --json` prints the named keys; the log, figure and frames are written."""
    log, fig, frames = tmp_path / "m.json", tmp_path / "m.png", tmp_path / "frames"
    argv = [
        "mission",
        "--n",
        "10",
        "--seed",
        "3",
        "--planner",
        "greedy",
        "--json",
        "--log",
        str(log),
        "--figure",
        str(fig),
        "--frames",
        str(frames),
    ]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in (
        "outcome",
        "distance_m",
        "rounds",
        "replans",
        "corridor",
        "planning_time_s",
        "observed_fraction",
    ):
        assert key in doc
    from recon_opt.world.corridors import flat_corridor_exists
    from recon_opt.world.seabed import random_seabed

    truth = flat_corridor_exists(random_seabed(10, 0.5, 2.0, 3))
    assert doc["outcome"] == ("corridor" if truth else "no_passage")
    assert (doc["corridor"] != []) is truth
    assert json.loads(log.read_text())["schema"] == "recon_opt.mission"
    assert fig.read_bytes().startswith(b"\x89PNG")
    assert (frames / "mission.gif").exists()


@pytest.mark.parametrize("baseline", ["full", "seebyte", "oracle"])
def test_mission_baselines(baseline: str, capsys: pytest.CaptureFixture[str]) -> None:
    """`mission --baseline` flies the baseline and prints its summary."""
    assert main(["mission", "--n", "10", "--seed", "1", "--baseline", baseline]) == 0
    assert f"({baseline})" in capsys.readouterr().out


def test_mission_barrier_check(capsys: pytest.CaptureFixture[str]) -> None:
    """`mission --barrier-check` shows its barrier rounds and names the method in the JSON."""
    argv = ["mission", "--seed", "0", "--planner", "greedy", "--barrier-check"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert "barrier check of" in captured.err
    assert "no passage (greedy+barrier)" in captured.out
    assert main([*argv, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["method"] == "greedy+barrier"
    assert doc["outcome"] == "no_passage"


def test_export_then_check(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """From a seabed to checked PDDL files in one command; `check` exits 0 valid, 1 invalid,
    2 unreadable or malformed."""
    out = tmp_path / "pddl"
    assert main(["export", "--n", "8", "--seed", "2", "--out", str(out), "--time-limit", "2"]) == 0
    text = capsys.readouterr().out
    assert "Plan valid" in text
    assert "Validate -t 0.001" in text
    files = [str(out / f"{n}.pddl") for n in ("domain", "problem", "plan")]
    assert main(["check", *files, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["valid"] is True
    bad = tmp_path / "bad.pddl"
    first = (out / "plan.pddl").read_text().splitlines()[0]
    bad.write_text(first.rsplit("[", 1)[0] + "[1.000000]\n")
    assert main(["check", files[0], files[1], str(bad)]) == 1
    assert "duration" in capsys.readouterr().out
    broken = tmp_path / "broken.pddl"
    broken.write_text("(define (domain x)\n")
    assert main(["check", str(broken), files[1], files[2]]) == 2
    assert ":1:1" in capsys.readouterr().err
    assert main(["check", *files, "--epsilon", "0"]) == 2
    assert main(["check", str(tmp_path / "none.pddl"), files[1], files[2]]) == 2
    # nothing is overwritten without --force, and nothing is solved before that is known
    assert main(["export", "--n", "8", "--out", str(out)]) == 2


@pytest.mark.parametrize("method", ["heuristic", "auto", "mip"])
def test_solve_iterations_repeat(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], method: str
) -> None:
    """`solve --iterations N --seed S` gives the same path twice."""
    inst = tmp_path / "i.json"
    assert main(["survey", "--n", "12", "--seed", "5", "--out", str(inst)]) == 0
    capsys.readouterr()
    argv = ["solve", str(inst), "--json", "--method", method, "--iterations", "25"]
    paths = []
    for _ in range(2):
        assert main([*argv, "--seed", "7", "--time-limit", "60"]) == 0
        doc = json.loads(capsys.readouterr().out)
        assert doc["status"] in ("OPTIMAL", "FEASIBLE")
        paths.append(doc["path"])
    assert paths[0] == paths[1]


def test_choices_come_from_the_code() -> None:
    """The command line's choices are the code's own tuples."""
    from recon_opt.cli.commands import parser as _parser
    from recon_opt.mission.loop import BASELINES, PLANNERS
    from recon_opt.pddl.export import DOMAINS
    from recon_opt.solver.orienteering import METHODS

    sub = next(a for a in _parser()._actions if a.dest == "command")
    choices = {
        (name, action.dest): action.choices
        for name, p in sub.choices.items()  # type: ignore[union-attr]
        for action in p._actions
        if action.choices is not None
    }
    assert list(choices[("solve", "method")]) == list(METHODS)
    assert list(choices[("export", "method")]) == list(METHODS)
    assert list(choices[("export", "domain")]) == list(DOMAINS)
    assert list(choices[("mission", "planner")]) == list(PLANNERS)
    assert list(choices[("mission", "baseline")]) == list(BASELINES)
