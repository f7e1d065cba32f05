"""The own PDDL checker: bad plans caught, syntax errors with line and column, epsilon, timing
judged as VAL judges it, the planner goal's finish."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from recon_opt.models import ReconInputError
from recon_opt.pddl.check import PddlSyntaxError, check_files, check_texts
from recon_opt.pddl.export import (
    domain_text,
    plan_text,
    problem_text,
    write_export,
)
from recon_opt.solver.orienteering import solve
from tests.pddl.rounds import round_instance


@pytest.fixture
def world():  # type: ignore[no-untyped-def]
    """A coverage-domain round with a plan of at least three legs."""
    inst = round_instance(3)
    path = list(solve(inst, method="heuristic", time_limit=0.1).path)
    assert len(path) >= 4
    return inst, path, domain_text("coverage"), problem_text(inst, "coverage")


def _lines(inst, legs: list[tuple[str, str, float]], extra: float = 0.0) -> str:  # type: ignore[no-untyped-def]
    """Plan lines for (from, to, start) legs, durations as the problem writes them (+ extra)."""
    ids = [w.id for w in inst.nodes]
    out = []
    for a, b, t in legs:
        d = (
            float(f"{inst.distances[ids.index(a), ids.index(b)]:.6f}")
            if a in ids and b in ids
            else 1.0
        )
        out.append(f"{t:.6f}: (doLeg {a} {b}) [{d + extra:.6f}]")
    return "\n".join(out)


def _legs(inst, path: list[int], gap: float = 0.001) -> list[tuple[str, str, float]]:  # type: ignore[no-untyped-def]
    ids = [w.id for w in inst.nodes]
    t, out = 0.0, []
    for a, b in itertools.pairwise(path):
        out.append((ids[a], ids[b], t))
        t += float(f"{inst.distances[a, b]:.6f}") + gap
    return out


def _bad_plan(name: str, inst, path: list[int]) -> str:  # type: ignore[no-untyped-def]
    ids = [w.id for w in inst.nodes]
    legs = _legs(inst, path)
    end = legs[-1][2] + float(f"{inst.distances[path[-2], path[-1]]:.6f}")
    if name == "revisit":
        return _lines(inst, [*legs, (ids[path[-1]], ids[path[1]], end + 0.001)])
    if name == "overlapping legs":
        (a, b, _), (c, d, t1) = legs[0], legs[1]
        return _lines(inst, [(a, b, 0.0), (c, d, t1 / 2)])
    if name == "zero gap":
        return _lines(inst, _legs(inst, path, gap=0.0))
    if name == "wrong duration":
        return _lines(inst, legs[:1], extra=1.0)
    if name == "unknown waypoint":
        return _lines(inst, [(ids[0], "wp_r99_c99", 0.0)])
    if name == "self-loop":
        return f"0.000000: (doLeg {ids[0]} {ids[0]}) [1.000000]"
    if name == "not where the vehicle is":
        return _lines(inst, [(ids[path[1]], ids[path[2]], 0.0)])
    raise AssertionError(name)


BAD = {
    "revisit": "(notvisited",
    "overlapping legs": "(at ",
    "zero gap": "interferes",
    "wrong duration": "duration",
    "unknown waypoint": "unknown object",
    "self-loop": "is false",
    "not where the vehicle is": "(at ",
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_plans_rejected(world, name: str) -> None:  # type: ignore[no-untyped-def]
    """Each broken plan is rejected with a reason that names what is wrong."""
    inst, path, dom, prob = world
    good = _lines(inst, _legs(inst, path))
    assert check_texts(dom, prob, good).valid
    res = check_texts(dom, prob, _bad_plan(name, inst, path))
    assert not res.valid, name
    assert BAD[name] in res.error.lower(), (name, res.error)


def test_missing_distance(world) -> None:  # type: ignore[no-untyped-def]
    """A distance the plan needs but the problem lacks is reported as undefined."""
    inst, path, dom, prob = world
    a, b, _ = _legs(inst, path)[0]
    cut = "\n".join(line for line in prob.splitlines() if f"(= (distance {a} {b})" not in line)
    res = check_texts(dom, cut, _lines(inst, _legs(inst, path)))
    assert not res.valid
    assert "undefined" in res.error


@pytest.mark.parametrize(
    ("text", "where"),
    [("(define (domain x)\n  (:types a b)\n", "1:1"), ("(define (domain x))\n)", "2:1")],
)
def test_syntax_errors_give_line_and_column(text: str, where: str) -> None:
    """Unbalanced parentheses are reported with their line and column."""
    with pytest.raises(PddlSyntaxError, match=where):
        check_texts(text, "(define (problem p) (:domain x))", "")


def test_files_and_epsilon(tmp_path: Path) -> None:
    """Files are written once (no silent overwrite), read back and checked; bad epsilon refused."""
    inst = round_instance(5)
    path = list(solve(inst, method="heuristic", time_limit=0.05).path)
    out = write_export(tmp_path / "x", inst, path)
    assert check_files(out["domain"], out["problem"], out["plan"]).valid
    with pytest.raises(ReconInputError, match="exists; pass --force"):
        write_export(tmp_path / "x", inst, path)
    with pytest.raises(ReconInputError, match="epsilon must be a positive number"):
        check_files(out["domain"], out["problem"], out["plan"], epsilon=0.0)
    with pytest.raises(ReconInputError, match="does not exist"):
        check_files(tmp_path / "none.pddl", out["problem"], out["plan"])


def test_epsilon_gap_rule() -> None:
    """As VAL -t 0.01: gaps of 0.01 and 0.002 between dependent happenings are valid,
    0.001 (= t/10) and 0 are not."""
    inst = round_instance(8)
    path = list(solve(inst, method="heuristic", time_limit=0.05).path)[:3]
    assert len(path) == 3
    dom, prob = domain_text("coverage"), problem_text(inst, "coverage")
    for gap, valid in ((0.01, True), (0.002, True), (0.001, False), (0.0, False)):
        res = check_texts(dom, prob, _lines(inst, _legs(inst, path, gap=gap)), epsilon=0.01)
        assert res.valid is valid, (gap, res.summary())


def _timed(inst, path: list[int], gap: float, written) -> str:  # type: ignore[no-untyped-def]
    """A plan whose durations are ``written(distance)`` and whose legs start ``gap`` after
    the written end of the one before (as a planner writes them)."""
    ids = [w.id for w in inst.nodes]
    t, lines = 0.0, []
    for a, b in itertools.pairwise(path):
        d = written(float(inst.distances[a, b]))
        lines.append(f"{t:.6f}: (doLeg {ids[a]} {ids[b]}) [{d:.6f}]")
        t += d + gap
    return "\n".join(lines)


@pytest.mark.parametrize(
    ("what", "gap", "written", "valid"),
    [
        ("3-decimal durations, as POPF writes them", 0.001, lambda d: round(d, 3), True),
        ("durations off by 0.0009 (< -t)", 0.001, lambda d: d + 0.0009, True),
        ("durations off by 0.0011 (> -t)", 0.001, lambda d: d + 0.0011, False),
        ("durations short by 0.0011", 0.002, lambda d: d - 0.0011, False),
        ("gap 0.0009", 0.0009, lambda d: d, True),
        ("gap 0.00011, just above -t/10", 0.00011, lambda d: d, True),
        ("gap 0.00009, just below -t/10", 0.00009, lambda d: d, False),
    ],
)
def test_judged_as_val_judges(what: str, gap: float, written, valid: bool) -> None:  # type: ignore[no-untyped-def]
    """At -t 0.001, as VAL: a duration within the tolerance of the written one is accepted
    (|d - want| < t), and dependent happenings must be more than t/10 apart."""
    inst = round_instance(8)
    path = list(solve(inst, method="heuristic", iterations=20).path)[:4]
    assert len(path) == 4
    dom, prob = domain_text("coverage"), problem_text(inst, "coverage")
    res = check_texts(dom, prob, _timed(inst, path, gap, written), epsilon=0.001)
    assert res.valid is valid, (what, res.summary())


def test_finish_ends_the_mission() -> None:
    """With the planner goal, no leg may start after finish (nor run while it starts): a
    finish at 0 beside the legs, as POPF-TIF put it, is rejected; after the last leg, or at
    its very end, it is valid."""
    inst = round_instance(8)
    path = list(solve(inst, method="heuristic", iterations=20).path)[:3]
    dom, prob = domain_text("coverage", True), problem_text(inst, "coverage", True)
    legs = _timed(inst, path, 0.001, lambda d: d)
    early = "0.000000: (finish) [1.000000]\n" + legs
    assert not check_texts(dom, prob, early).valid
    good, _ = plan_text(inst, path, planner_goal=True)
    assert check_texts(dom, prob, good).valid
    # at the last leg's end, 0 apart, as POPF-TIF writes it: valid, as VAL judges it (over
    # all holds on the open interval, and VAL's ownership marks only the end's own
    # conditions); half a metre before it, the leg's (over all (notDone)) breaks
    last = legs.splitlines()[-1]
    end = float(last.split(":")[0]) + float(last.split("[")[1].rstrip("]"))
    for at, valid in ((f"{end:.6f}", True), (repr(end), True), (f"{end - 0.5:.6f}", False)):
        res = check_texts(dom, prob, legs + f"\n{at}: (finish) [1.000000]")
        assert res.valid is valid, (at, res.summary())


def test_a_sum_of_written_times_that_misses_by_a_bit_is_the_same_time() -> None:
    """POPF-TIF writes a leg at 860.383 for 372.678 and finish at 1233.061; in floating point
    the leg ends at 1233.0610000000001, which VAL takes as finish's time."""
    from recon_opt.pddl.check import _instant

    assert 860.383 + 372.678 != 1233.061
    assert _instant(860.383 + 372.678) == _instant(1233.061)
    assert _instant(1233.061) < _instant(1233.061 + 1e-6)
