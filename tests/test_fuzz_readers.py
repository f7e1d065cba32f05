"""Every reader, fuzzed: random bytes, truncations and mutations of valid files, huge numbers,
NaN.  Each gives a valid result or a clear ReconInputError — never another exception, never a
hang (Hypothesis's deadline bounds each call)."""

from __future__ import annotations

import dataclasses
import json
import re
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from recon_opt.formats.benchmarks import read_op, read_oplib
from recon_opt.formats.documents import (
    instance_from_dict,
    instance_to_dict,
    mission_log_to_dict,
    read_document,
    read_instance,
    read_seabed,
    seabed_from_dict,
    seabed_to_dict,
)
from recon_opt.mission.loop import MissionConfig, run_mission, run_phase1
from recon_opt.models import OrienteeringProblem, ReconInputError, ReconInstance, Seabed
from recon_opt.options.replay import MissionSpec, spec_from_dict, spec_to_dict
from recon_opt.pddl.check import CheckResult, PddlSyntaxError, check_texts
from recon_opt.pddl.export import domain_text, plan_text, problem_text
from recon_opt.world.seabed import random_seabed
from tests import paths

DATA = paths.DATA / "orienteering"
FUZZ = settings(
    max_examples=60,
    deadline=10_000,  # ms: a hang, not a busy machine (a read takes milliseconds)
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

NASTY = ["nan", "NaN", "inf", "-inf", "1e400", "-1", "0", "99999999999999999999", "x", "", "[]"]


def _with_file(text: str | bytes, suffix: str, read: Callable[[Path], Any]) -> Any:
    """Write ``text`` to a file and read it: what the reader returned, or the
    ReconInputError it raised (any other exception fails the test)."""
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / f"f{suffix}"
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text, encoding="utf-8", errors="surrogatepass")
        try:
            return read(p)
        except ReconInputError as exc:
            return exc


def _same(a: dict[str, Any], b: dict[str, Any]) -> bool:
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def _round_trips(got: object) -> bool:
    """Whether a read object is valid and writes out as it reads back: a document through its
    dict, a problem through its own checks again (``dataclasses.replace`` validates anew)."""
    if isinstance(got, ReconInstance):
        doc = instance_to_dict(got)
        return _same(instance_to_dict(instance_from_dict(doc)), doc)
    if isinstance(got, Seabed):
        doc = seabed_to_dict(got)
        return _same(seabed_to_dict(seabed_from_dict(doc)), doc)
    if isinstance(got, MissionSpec):
        doc = spec_to_dict(got)
        return _same(spec_to_dict(spec_from_dict(doc)), doc)
    if isinstance(got, OrienteeringProblem):
        again = dataclasses.replace(got)
        return all(
            np.array_equal(getattr(again, f.name), getattr(got, f.name))
            for f in dataclasses.fields(got)
        )
    return False


def _keys(doc: object) -> set[str]:
    """Every key of a JSON document, at any depth."""
    if isinstance(doc, dict):
        return set(doc) | {k for v in doc.values() for k in _keys(v)}
    if isinstance(doc, list):
        return {k for v in doc for k in _keys(v)}
    return set()


def _names_what_is_wrong(kind: str, exc: ReconInputError) -> bool:
    """Whether a refusal is one line that names where the mistake is: the file (``f.json``,
    ``f.txt line 3`` …), a field of the document (``seed``, ``coverage[6]``, ``waypoint
    wp_r2_c2`` …), or a field of the problem read (``budget``, ``prize of node 1`` …)."""
    message = str(exc)
    text, _, _ = VALID[kind]
    names = {"node"} | {f.name for f in dataclasses.fields(OrienteeringProblem)} - {"name"}
    if text.lstrip().startswith("{"):
        names |= {k.rstrip("s") for k in _keys(json.loads(text))}
    named = "f." in message or any(re.search(rf"\b{re.escape(n)}", message) for n in names)
    return bool(message) and "\n" not in message and named


def _read_or_refused(kind: str, outcome: object) -> None:
    """The reader of ``kind`` either returned its kind of object, valid, that round-trips,
    or refused the file with a ReconInputError naming what is wrong."""
    if isinstance(outcome, ReconInputError):
        assert _names_what_is_wrong(kind, outcome), (kind, str(outcome))
    else:
        assert isinstance(outcome, KINDS[kind]), (kind, type(outcome))
        assert _round_trips(outcome), kind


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


KINDS: dict[str, type] = {
    "instance": ReconInstance,
    "seabed json": Seabed,
    "ascii map": Seabed,
    "mission log": MissionSpec,
    "tsiligirides": OrienteeringProblem,
    "team orienteering": OrienteeringProblem,
    "oplib": OrienteeringProblem,
}
"""What each reader returns."""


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
            got = read(p)
            assert isinstance(got, KINDS[kind])
            assert _round_trips(got)


@pytest.mark.parametrize("kind", sorted(VALID))
@FUZZ
@given(data=st.binary(max_size=400))
def test_random_bytes(kind: str, data: bytes) -> None:
    """Random bytes: a clear error naming what is wrong (or, rarely, a valid file that
    round-trips) — never another exception."""
    _, suffix, read = VALID[kind]
    _read_or_refused(kind, _with_file(data, suffix, read))


@pytest.mark.parametrize("kind", sorted(VALID))
@FUZZ
@given(cut=st.floats(0, 1))
def test_truncations(kind: str, cut: float) -> None:
    """A valid file cut anywhere: a clear error naming what is wrong, or (cut where the
    format allows) a valid object that round-trips — never another exception."""
    text, suffix, read = VALID[kind]
    _read_or_refused(kind, _with_file(text[: int(cut * len(text))], suffix, read))


@pytest.mark.parametrize("kind", sorted(VALID))
@FUZZ
@given(where=st.floats(0, 1), what=st.sampled_from(NASTY), span=st.integers(1, 12))
def test_mutations(kind: str, where: float, what: str, span: int) -> None:
    """A stretch of a valid file replaced by a huge number, NaN, a negative, junk or nothing:
    a clear error naming what is wrong, or a valid object that round-trips — never another
    exception."""
    text, suffix, read = VALID[kind]
    at = int(where * len(text))
    _read_or_refused(kind, _with_file(text[:at] + what + text[at + span :], suffix, read))


def _pddl() -> tuple[str, str, str]:
    inst = run_phase1(random_seabed(6, 0.5, 1.0, 2)).instance
    plan, _ = plan_text(inst, [0, 1, 2] if inst.n_waypoints >= 2 else [0])
    return domain_text("coverage"), problem_text(inst, "coverage"), plan


PDDL = _pddl()
SOURCES = ("domain", "problem", "plan")


def _verdict_or_refused(texts: list[str]) -> None:
    """The checker on ``texts`` gives a verdict (valid, or invalid with a reason), or a
    ReconInputError that starts with the text it is about — a syntax error at a token with its
    line and column (``plan:3:7: ...``) — never another exception."""
    try:
        outcome: CheckResult | ReconInputError = check_texts(*texts)
    except ReconInputError as exc:
        outcome = exc
    if isinstance(outcome, PddlSyntaxError):  # at a token: its line and column
        assert re.match(r"(domain|problem|plan)(:\d+:\d+)?: ", str(outcome)), str(outcome)
    elif isinstance(outcome, ReconInputError):
        assert str(outcome).startswith(SOURCES), str(outcome)
    else:
        assert isinstance(outcome, CheckResult)
        assert outcome.valid or outcome.error, outcome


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
    _verdict_or_refused(texts)


@pytest.mark.parametrize("part", [0, 1, 2])
@FUZZ
@given(data=st.text(max_size=300))
def test_pddl_random_text(part: int, data: str) -> None:
    """Random text in place of a domain, problem or plan: a verdict or a clear error."""
    texts = list(PDDL)
    texts[part] = data
    _verdict_or_refused(texts)
