"""Every reader, fuzzed: random bytes, truncations and mutations of valid files, huge numbers,
NaN.  Each gives a valid result or a clear ReconInputError — never another exception, never a
hang (Hypothesis's deadline bounds each call)."""

from __future__ import annotations

import contextlib
import json
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from recon_opt.formats.benchmarks import read_op, read_oplib
from recon_opt.formats.documents import (
    instance_to_dict,
    mission_log_to_dict,
    read_document,
    read_instance,
    read_seabed,
)
from recon_opt.mission.loop import MissionConfig, run_mission, run_phase1
from recon_opt.models import ReconInputError
from recon_opt.options.replay import MissionSpec, spec_from_dict, spec_to_dict
from recon_opt.pddl.check import check_texts
from recon_opt.pddl.export import domain_text, plan_text, problem_text
from recon_opt.world.seabed import random_seabed
from tests import paths

DATA = paths.DATA / "orienteering"
FUZZ = settings(
    max_examples=60,
    deadline=3000,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

NASTY = ["nan", "NaN", "inf", "-inf", "1e400", "-1", "0", "99999999999999999999", "x", "", "[]"]


def _with_file(text: str | bytes, suffix: str, read: Callable[[Path], Any]) -> None:
    """Write ``text`` to a file and read it: a result or a ReconInputError."""
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / f"f{suffix}"
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text, encoding="utf-8", errors="surrogatepass")
        with contextlib.suppress(ReconInputError):
            read(p)


def _instance_text() -> str:
    inst = run_phase1(random_seabed(6, 0.5, 1.0, 2)).instance
    return json.dumps(instance_to_dict(inst))


def _log_text() -> str:
    sb = random_seabed(6, 0.6, 1.0, 1)
    cfg = MissionConfig(planner="greedy")
    log = run_mission(sb, cfg)
    return json.dumps(mission_log_to_dict(log, spec_to_dict(MissionSpec(sb, cfg))))


def _replay(path: Path) -> Any:
    return spec_from_dict(read_document(path))


VALID: dict[str, tuple[str, str, Callable[[Path], Any]]] = {
    "instance": (_instance_text(), ".json", read_instance),
    "seabed json": (
        json.dumps(
            {
                "schema": "recon_opt.seabed",
                "version": 1,
                "side_m": 500,
                "rows": ["..#", "#..", "..."],
            }
        ),
        ".json",
        read_seabed,
    ),
    "ascii map": ("..#.\n#..#\n....\n.##.\n", ".txt", read_seabed),
    "mission log": (_log_text(), ".json", _replay),
    "tsiligirides": (
        (DATA / "tsiligirides/set2/tsiligirides_problem_2_budget_15.txt").read_text(),
        ".txt",
        read_op,
    ),
    "team orienteering": (
        (DATA.parent / "team_orienteering/p2.2.a.txt").read_text(),
        ".txt",
        read_op,
    ),
    "oplib": (
        (DATA / "fischetti_oplib/gen1/att48-gen1-50.oplib").read_text(),
        ".oplib",
        read_oplib,
    ),
}


@pytest.mark.parametrize("kind", sorted(VALID))
def test_the_valid_files_read(kind: str) -> None:
    """The unmutated files read (so the fuzzing starts from files that work); a team
    orienteering file is refused as one."""
    text, suffix, read = VALID[kind]
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / f"f{suffix}"
        p.write_text(text)
        if kind == "team orienteering":
            with pytest.raises(ReconInputError, match=r"team orienteering \(TOP\) file"):
                read(p)
        else:
            read(p)


@pytest.mark.parametrize("kind", sorted(VALID))
@FUZZ
@given(data=st.binary(max_size=400))
def test_random_bytes(kind: str, data: bytes) -> None:
    """Random bytes: a clear error (or, rarely, a valid file)."""
    _, suffix, read = VALID[kind]
    _with_file(data, suffix, read)


@pytest.mark.parametrize("kind", sorted(VALID))
@FUZZ
@given(cut=st.floats(0, 1))
def test_truncations(kind: str, cut: float) -> None:
    """A valid file cut anywhere."""
    text, suffix, read = VALID[kind]
    _with_file(text[: int(cut * len(text))], suffix, read)


@pytest.mark.parametrize("kind", sorted(VALID))
@FUZZ
@given(where=st.floats(0, 1), what=st.sampled_from(NASTY), span=st.integers(1, 12))
def test_mutations(kind: str, where: float, what: str, span: int) -> None:
    """A stretch of a valid file replaced by a huge number, NaN, a negative, junk or nothing."""
    text, suffix, read = VALID[kind]
    at = int(where * len(text))
    _with_file(text[:at] + what + text[at + span :], suffix, read)


def _pddl() -> tuple[str, str, str]:
    inst = run_phase1(random_seabed(6, 0.5, 1.0, 2)).instance
    plan, _ = plan_text(inst, [0, 1, 2] if inst.n_waypoints >= 2 else [0])
    return domain_text("coverage"), problem_text(inst, "coverage"), plan


PDDL = _pddl()


@pytest.mark.parametrize("part", [0, 1, 2])
@FUZZ
@given(
    where=st.floats(0, 1),
    what=st.sampled_from([*NASTY, "(", ")", "?x", ":duration"]),
    span=st.integers(0, 12),
)
def test_pddl_mutations(part: int, where: float, what: str, span: int) -> None:
    """The checker's parser on mutated domains, problems and plans: a verdict or a clear
    error (a PDDL syntax error names its line and column)."""
    texts = list(PDDL)
    at = int(where * len(texts[part]))
    texts[part] = texts[part][:at] + what + texts[part][at + span :]
    with contextlib.suppress(ReconInputError):
        check_texts(*texts)


@pytest.mark.parametrize("part", [0, 1, 2])
@FUZZ
@given(data=st.text(max_size=300))
def test_pddl_random_text(part: int, data: str) -> None:
    """Random text in place of a domain, problem or plan."""
    texts = list(PDDL)
    texts[part] = data
    with contextlib.suppress(ReconInputError):
        check_texts(*texts)
