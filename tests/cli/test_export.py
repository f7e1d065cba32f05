"""``recon-opt export`` then ``recon-opt check``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.cli import main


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
