"""The command line's parser and entry point: clear errors for bad input, exit statuses, a
closed pipe, and choices taken from the code."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from recon_opt.cli import main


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
    (["mission", "--sonar-range", "0"], "--sonar-range must be a finite number of metres > 0"),
    (["mission", "--sonar-range", "-50"], "--sonar-range must be a finite number of metres > 0"),
    (["mission", "--sonar-range", "nan"], "--sonar-range must be a finite number of metres > 0"),
    (["mission", "--sonar-range", "inf"], "--sonar-range must be a finite number of metres > 0"),
    (["mission", "--sonar-range", "1001"], "--sonar-range must be at most 1000 m (a swath"),
    (["mission", "--side", "500", "--sonar-range", "300"], "--sonar-range must be at most 250 m"),
    (["mission", "--baseline", "full", "--sonar-range", "0"], "--sonar-range must be"),
    (["mission", "--vehicles", "2", "--sonar-range", "nan"], "--sonar-range must be"),
    (
        ["mission", "--fleet", "@f.toml:[[vehicle]]\nname = 'a'\n", "--sonar-range", "80"],
        "--sonar-range is per vehicle in the fleet file",
    ),
    (
        ["mission", "--fleet", "@g.toml:[[vehicle]]\nname = 'a'\nsonar_range = -1\n"],
        "vehicle 'a': sonar range must be a finite number of metres > 0, got -1",
    ),
    (
        ["mission", "--fleet", "@h.toml:[[vehicle]]\nname = 'a'\nsonar_range = 1500\n"],
        "vehicle 'a': sonar range must be at most 1000 m",
    ),
    (["survey", "--sonar-range", "0"], "--sonar-range must be a finite number of metres > 0"),
    (["survey", "--anchor-spacing", "0"], "anchor spacing must be a finite number of metres"),
    (["survey", "--anchor-spacing", "nan"], "anchor spacing must be a finite number of metres"),
    (["mission", "--anchor-spacing", "-100"], "anchor spacing must be a finite number of metres"),
    (["mission", "--anchor-spacing", "inf"], "anchor spacing must be a finite number of metres"),
    (["mission", "--baseline", "full", "--anchor-spacing", "nan"], "anchor spacing must be"),
    (["mission", "--baseline", "full", "--confidence-learning", "7"], "confidence learning must"),
    (["export", "--out", "{tmp}/x", "--sonar-range", "nan"], "--sonar-range must be"),
    (
        ["export", "@i.json:{}", "--out", "{tmp}/x", "--sonar-range", "80"],
        "--sonar-range shapes the round the seabed options make",
    ),
    (["mission", "--fractions", "0.5,0.5"], "fractions must hold 4 numbers"),
    (["mission", "--fractions", "0.5,0.2,0.2,0.2"], "fractions must sum to 1"),
    (["mission", "--fractions", "a,b,c,d"], "--fractions must be numbers"),
    (["mission", "--fractions", "0.4,0.2,0.2,0.2", "--flat", "0.3"], "exclude each other"),
    (["mission", "--mines", "0.1,0.2"], "--mines takes one number or four"),
    (["mission", "--mines", "2"], "--mines: mine density: the flat value must lie in [0, 1]"),
    (["mission", "--sensor", "{tmp}/none.toml"], "sensor file"),
    (["mission", "--sensor", "@bad.toml:x ="], "is not valid TOML"),
    (["mission", "--sensor", "@extra.toml:gain = 1"], "unknown key 'gain'"),
    (
        [
            "mission",
            "--sensor",
            "@rows.toml:confusion = [[0.5,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
            "detection = [1,1,1,1]\nfalse_alarm = [0,0,0,0]",
        ],
        "confusion row flat must sum to 1",
    ),
    (["mission", "--max-risk", "1"], "max risk must lie in [0, 1)"),
    (["mission", "--pass-cap", "0"], "pass cap must be a whole number >= 1"),
    (["mission", "--look-worth", "-5"], "--look-worth: look worth must be metres >= 0"),
    (["mission", "--mines", "0.1", "--baseline", "certify"], "flies the two-class world only"),
    (["mission", "--map", "@four.txt:.~.\n...\n...\n\n.*\n...\n..."], "classes' shape"),
    (["mission", "--map", "@f.txt:.~.\n...\n...", "--fractions", "1,0,0,0"], "with --map"),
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


@pytest.mark.slow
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


@pytest.mark.slow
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
