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
    (["survey", "--map", '@v9.json:{"schema": "recon_opt.seabed", "version": 9}'], "version 9"),
    (["survey", "--out", "@exists.json:{}"], "exists; pass --force"),
    (["survey", "--figure", "@mine.png:not a png"], "exists; pass --force"),
    (["survey", "--lam", "-3"], "lam must be finite and >= 0"),
    (["frobnicate"], "invalid choice"),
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
