"""``recon-opt solve``: the JSON contract, order rows, recon instance ids, repeatable runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.cli import main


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
