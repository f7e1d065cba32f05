"""``recon-opt survey``: its outputs, and a seabed from a map file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.cli import main


@pytest.mark.slow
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
