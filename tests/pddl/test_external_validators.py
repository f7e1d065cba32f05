"""Our exports against the PyPI validators kairos (``kairos validate``) and unified-planning.

Both install from PyPI (they are development dependencies); where one is
missing the test is skipped and says so.  They complement VAL, not replace
it: both accept some forms VAL rejects (SPEC §5), and unified-planning's
reader rejects the ``forall``/``when`` conditional durative effects of the
coverage domain that VAL accepts, so it checks the other two domains.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.pddl.check import check_files
from recon_opt.pddl.export import DOMAINS, write_export
from recon_opt.solver.orienteering import solve
from recon_opt.world.seabed import random_seabed


@pytest.fixture(scope="module")
def exports(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict[str, Path]]:
    """Three domains' files for two small rounds (8 × 8 seabeds)."""
    out: dict[str, dict[str, Path]] = {}
    for seed in (1, 4):
        inst = run_phase1(random_seabed(8, 0.5, 1.5, seed)).instance
        path = list(solve(inst, method="auto", time_limit=2).path)
        for kind in DOMAINS:
            out[f"{kind}-{seed}"] = write_export(
                tmp_path_factory.mktemp(f"{kind}{seed}"), inst, path, kind
            )
    return out


@pytest.mark.slow
def test_kairos_agrees(exports: dict[str, dict[str, Path]]) -> None:
    """kairos says valid, with the metric our checker computes, for every domain."""
    beside = Path(sys.executable).with_name("kairos")
    exe = str(beside) if beside.exists() else shutil.which("kairos")
    if exe is None:
        pytest.skip("kairos (PyPI kairos-planner) is not installed here")
    for name, files in exports.items():
        ours = check_files(files["domain"], files["problem"], files["plan"])
        proc = subprocess.run(
            [
                exe,
                "validate",
                str(files["domain"]),
                str(files["problem"]),
                str(files["plan"]),
                "--epsilon",
                "0.001",
            ],
            capture_output=True,
            text=True,
            check=False,
            timeout=120,
        )
        said = proc.stdout + proc.stderr  # kairos reports on standard error
        assert "plan valid" in said, (name, said)
        metric = float(re.search(r"metric ([-0-9.e+]+)", said).group(1))  # type: ignore[union-attr]
        assert ours.valid
        assert metric == pytest.approx(ours.metric, rel=1e-4, abs=0.01), name


@pytest.mark.slow
def test_unified_planning_agrees(exports: dict[str, dict[str, Path]]) -> None:
    """unified-planning's time-triggered validator says valid (recon and numeric domains)."""
    pytest.importorskip("unified_planning", reason="unified-planning is not installed here")
    from unified_planning.engines.plan_validator import TimeTriggeredPlanValidator
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None
    for name, files in exports.items():
        if name.startswith("coverage-") and not name.startswith("coverage-numeric"):
            continue  # its reader rejects the conditional durative effects (see the module)
        problem = PDDLReader().parse_problem(str(files["domain"]), str(files["problem"]))
        plan = PDDLReader().parse_plan(problem, str(files["plan"]))
        validator = TimeTriggeredPlanValidator()
        validator.skip_checks = True
        status = validator.validate(problem, plan).status
        assert status.name == "VALID", name
