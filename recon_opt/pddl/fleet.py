"""PDDL 2.2 export of a fleet's round: vehicles as objects, the surfacing window as timed
initial literals, and the team plan timed by the temporal LP.

Domain ``recon-fleet`` (the exact coverage metric):

- ``doLeg ?v ?from ?to`` flies vehicle ``?v`` to a waypoint no vehicle has visited, taking
  its distance over the vehicle's speed; its end disproves every open hypothesis the waypoint
  covers and adds ``λ·weight`` (as the single vehicle's ``coverage`` domain), less the distance;
- ``return ?v ?from ?to ?w`` flies it to the place of window ``?w``, less the distance;
- ``surface ?v ?p ?w`` keeps it at the place, on the surface, while the window is open (at
  its start, throughout and at its end); the window opens and closes by timed initial literals
  (PDDL 2.2's ``(at TIME (window-open w))``), so a vehicle that surfaces outside it fails.
  Surfacing ends the vehicle's round (``underway`` is false after it): no leg after it counts.

Domain ``recon-fleet-mf`` (``kind="recon"``, the paper's form, which POPF-TIF plans on): the
same actions, with the single vehicle's ``recon`` rewards (Figure 8) instead of hypotheses: a
leg's end adds the reward of its waypoint less the distance and multiplies every waypoint's
reward by its factor ``mf`` — so a reward decays with every visit before it, whichever vehicle
made it.  It has no conditional effect on changing facts, which POPF-TIF does not support.

The goal is every vehicle surfaced in the window; the metric, ``maximize (reward)``, is the
team plan's coverage value (each hypothesis counted once over the fleet, minus the distance
flown), which :func:`expected_fleet_metric` computes with
:func:`~recon_opt.solver.objectives.plan_value`, or its mf value over the team's visits in the
order they happen (:func:`~recon_opt.solver.objectives.mf_rewards`).
The plan's times come from :func:`~recon_opt.solver.temporal_lp.schedule`: each vehicle's legs in
order ε apart, the surfacings inside the window at least ε from its literals and simultaneous,
and the ends of legs of different vehicles (which touch the same hypotheses, or the same
rewards) ε apart.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from pathlib import Path

from recon_opt.fleet.rendezvous import rendezvous_problem
from recon_opt.formats.outputs import write_texts_together
from recon_opt.models import (
    Happening,
    OrienteeringProblem,
    ReconInputError,
    ReconInstance,
    Rendezvous,
    Schedule,
    Separation,
    SolveStatus,
    Window,
)
from recon_opt.pddl.export import (
    COVERAGE_LEG_REWARD,
    MF_LEG_REWARD,
    DomainKind,
    hypothesis_facts,
    mf_facts,
)
from recon_opt.solver.objectives import mf_rewards, path_length, plan_value
from recon_opt.solver.temporal_lp import DEFAULT_EPSILON, schedule

__all__ = [
    "FLEET_DOMAINS",
    "SURFACE_DURATION",
    "expected_fleet_metric",
    "fleet_domain_name",
    "fleet_domain_text",
    "fleet_kind",
    "fleet_metric",
    "fleet_plan_text",
    "fleet_problem_text",
    "fleet_visits",
    "write_fleet_export",
]

SURFACE_DURATION = 1.0
"""Seconds a vehicle stays on the surface in the plan (a durative action needs a duration)."""
WINDOW_NAME = "w1"
FLEET_DOMAINS = (DomainKind.COVERAGE, DomainKind.RECON)
"""The domains a fleet exports: the exact coverage metric, and the paper's mf rewards."""


def _num(x: float) -> str:
    return f"{x:.6f}"


def _fine(x: float) -> str:
    return f"{x:.9f}"


def fleet_kind(kind: DomainKind | str) -> DomainKind:
    """The domain kind of a fleet's export: ``coverage`` (domain ``recon-fleet``) or
    ``recon`` (``recon-fleet-mf``); a :class:`ReconInputError` for any other."""
    kind = DomainKind.of(kind)
    if kind not in FLEET_DOMAINS:
        names = " or ".join(k.value for k in FLEET_DOMAINS)
        raise ReconInputError(f"a fleet's domain is {names}, got {kind.value!r}")
    return kind


def fleet_domain_name(kind: DomainKind | str = DomainKind.COVERAGE) -> str:
    """``recon-fleet`` (coverage) or ``recon-fleet-mf`` (the paper's mf rewards)."""
    return "recon-fleet-mf" if fleet_kind(kind) is DomainKind.RECON else "recon-fleet"


def fleet_domain_text(kind: DomainKind | str = DomainKind.COVERAGE) -> str:
    """The fleet's domain of ``kind`` (the module docstring says what it is)."""
    mf = fleet_kind(kind) is DomainKind.RECON
    types = "vehicle waypoint window" if mf else "vehicle waypoint hypothesis window"
    facts = (
        ""
        if mf
        else "\n               (covers ?w - waypoint ?h - hypothesis) (open ?h - hypothesis)"
    )
    values = "(rewardof ?p - waypoint) (mf ?p1 ?p2 - waypoint)" if mf else "(value ?h - hypothesis)"
    return f"""(define (domain {fleet_domain_name(kind)})
  (:requirements :typing :durative-actions :fluents :timed-initial-literals
                 :conditional-effects :equality)
  (:types {types})
  (:predicates (at ?v - vehicle ?p - waypoint) (notVisited ?p - waypoint){facts}
               (rendezvous ?w - window ?p - waypoint) (window-open ?w - window)
               (surfaced ?v - vehicle ?w - window) (underway ?v - vehicle))
  (:functions (reward) (distance ?p1 ?p2 - waypoint) {values}
              (speed ?v - vehicle))
  (:durative-action doLeg
    :parameters (?v - vehicle ?from ?to - waypoint)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?v)))
    :condition (and (at start (at ?v ?from)) (over all (not (= ?from ?to)))
                    (at start (notVisited ?to)) (at start (underway ?v)))
    :effect (and (at start (not (at ?v ?from))) (at start (not (notVisited ?to)))
      (at end (at ?v ?to))
{MF_LEG_REWARD if mf else COVERAGE_LEG_REWARD}))
  (:durative-action return
    :parameters (?v - vehicle ?from ?to - waypoint ?w - window)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?v)))
    :condition (and (at start (at ?v ?from)) (over all (not (= ?from ?to)))
                    (at start (rendezvous ?w ?to)) (at start (underway ?v)))
    :effect (and (at start (not (at ?v ?from))) (at end (at ?v ?to))
      (at end (decrease (reward) (distance ?from ?to)))))
  (:durative-action surface
    :parameters (?v - vehicle ?p - waypoint ?w - window)
    :duration (= ?duration {_num(SURFACE_DURATION)})
    :condition (and (at start (at ?v ?p)) (over all (at ?v ?p)) (at start (rendezvous ?w ?p))
                    (at start (window-open ?w)) (over all (window-open ?w))
                    (at end (window-open ?w)))
    :effect (and (at end (surfaced ?v ?w)) (at end (not (underway ?v)))))
)
"""


def fleet_problem_text(
    instance: ReconInstance,
    vehicles: Sequence[tuple[str, float]],
    window: tuple[float, float],
    kind: DomainKind | str = DomainKind.COVERAGE,
) -> str:
    """The problem: ``vehicles`` (name, speed) at the round's start, which is the window's
    place, the window as timed initial literals, and the rewards of ``kind``: every
    hypothesis open with its value, or each waypoint's ``rewardof`` and the factors ``mf``."""
    mf = fleet_kind(kind) is DomainKind.RECON
    names = [w.id for w in instance.nodes]
    d = instance.distances
    n = len(names)
    out = [
        f"(define (problem {fleet_domain_name(kind)}-{names[0]})",
        f"  (:domain {fleet_domain_name(kind)})",
        "  (:objects",
        "    " + " ".join(v for v, _ in vehicles) + " - vehicle",
        "    " + " ".join(names) + " - waypoint",
    ]
    if instance.hypotheses and not mf:
        out.append("    " + " ".join(f"h{h.id}" for h in instance.hypotheses) + " - hypothesis")
    out += [f"    {WINDOW_NAME} - window", "  )", "  (:init"]
    out += [f"    (at {v} {names[0]})" for v, _ in vehicles]
    out += [f"    (underway {v})" for v, _ in vehicles]
    out += [f"    (= (speed {v}) {_num(speed)})" for v, speed in vehicles]
    out += [f"    (notVisited {names[i]})" for i in range(1, n)]
    out.append(f"    (rendezvous {WINDOW_NAME} {names[0]})")
    out.append(f"    (at {_num(window[0])} (window-open {WINDOW_NAME}))")
    out.append(f"    (at {_num(window[1])} (not (window-open {WINDOW_NAME})))")
    out += [
        f"    (= (distance {names[i]} {names[j]}) {_num(d[i, j])})"
        for i in range(n)
        for j in range(n)
        if i != j
    ]
    out.append("    (= (reward) 0)")
    out += mf_facts(instance, names) if mf else hypothesis_facts(instance, names)
    goal = " ".join(f"(surfaced {v} {WINDOW_NAME})" for v, _ in vehicles)
    out += ["  )", f"  (:goal (and {goal}))", "  (:metric maximize (reward))", ")"]
    return "\n".join(out) + "\n"


def fleet_plan_text(
    instance: ReconInstance,
    paths: Sequence[Sequence[int]],
    vehicles: Sequence[tuple[str, float]],
    window: tuple[float, float],
    epsilon: float = DEFAULT_EPSILON,
) -> tuple[str, Schedule]:
    """The timed plan of ``paths`` (one closed tour per vehicle, node indices from the start)
    and its schedule; a :class:`ReconInputError` if the window cannot be made."""
    if len(paths) != len(vehicles):
        raise ReconInputError(f"{len(paths)} paths for {len(vehicles)} vehicles")
    names = [w.id for w in instance.nodes]
    legs: dict[str, list[float]] = {}
    actions: dict[str, list[str]] = {}
    for (v, speed), path in zip(vehicles, paths, strict=True):
        if not path or path[0] != 0 or path[-1] != 0:
            raise ReconInputError(f"vehicle {v}: a fleet plan's path must leave and end at 0")
        steps = list(itertools.pairwise(path))
        legs[v] = [float(_num(instance.distances[a, b])) / speed for a, b in steps]
        legs[v].append(SURFACE_DURATION)
        actions[v] = [
            f"(doLeg {v} {names[a]} {names[b]})"
            if b != 0
            else f"(return {v} {names[a]} {names[b]} {WINDOW_NAME})"
            for a, b in steps
        ]
        actions[v].append(f"(surface {v} {names[0]} {WINDOW_NAME})")
    opens, closes = window
    windows = [
        Window(v, len(legs[v]) - 1, Happening.START, opens + epsilon, None) for v, _ in vehicles
    ] + [Window(v, len(legs[v]) - 1, Happening.END, None, closes - epsilon) for v, _ in vehicles]
    first = vehicles[0][0]
    meets = [
        Rendezvous(
            (first, len(legs[first]) - 1, Happening.START),
            (v, len(legs[v]) - 1, Happening.START),
            max_apart=0.0,
            earliest=opens,
        )
        for v, _ in vehicles[1:]
    ]
    separations: list[Separation] = []
    sched = schedule(legs, epsilon, windows, meets)
    while sched.status is SolveStatus.OPTIMAL and (new := _clashes(sched, legs, actions, epsilon)):
        separations += new
        sched = schedule(legs, epsilon, windows, meets, separations=separations)
    if sched.status is not SolveStatus.OPTIMAL:
        raise ReconInputError(
            f"the plan cannot surface in the window {list(window)}: {', '.join(sched.conflicts)}"
        )
    lines = [
        f"{_num(sched.starts[v][k])}: {a} [{_num(legs[v][k])}]"
        for v, _ in vehicles
        for k, a in enumerate(actions[v])
    ]
    return "\n".join(sorted(lines, key=lambda line: float(line.split(":")[0]))) + "\n", sched


def _clashes(
    sched: Schedule, legs: dict[str, list[float]], actions: dict[str, list[str]], epsilon: float
) -> list[Separation]:
    """Separations for the ends of ``doLeg`` of different vehicles (they read and write the
    same hypotheses) closer than ε in ``sched``, in its order."""
    ends = sorted(
        (sched.starts[v][k] + legs[v][k], v, k)
        for v in legs
        for k, a in enumerate(actions[v])
        if a.startswith("(doLeg")
    )
    return [
        Separation((va, ka, Happening.END), (vb, kb, Happening.END), epsilon)
        for (ta, va, ka), (tb, vb, kb) in itertools.combinations(ends, 2)
        if va != vb and tb - ta < epsilon - 1e-9
    ]


def fleet_visits(
    paths: Sequence[Sequence[int]], sched: Schedule, names: Sequence[str]
) -> list[int]:
    """The waypoints the team visits in the order its legs end in ``sched`` (the start
    first), where the mf rewards decay whoever visited before."""
    ends = sorted(
        (sched.starts[v][k] + sched.durations[v][k], b)
        for v, path in zip(names, paths, strict=True)
        for k, (_, b) in enumerate(itertools.pairwise(path))
        if b != 0
    )
    return [0, *(b for _, b in ends)]


def expected_fleet_metric(
    instance: ReconInstance,
    paths: Sequence[Sequence[int]],
    kind: DomainKind | str = DomainKind.COVERAGE,
    visits: Sequence[int] | None = None,
) -> float:
    """The plan's metric by our own evaluation (what the PDDL metric must be): the team's
    coverage value, or with ``recon`` the mf rewards of ``visits`` (the team's visits in
    time order, :func:`fleet_visits`) less the distance every vehicle flies."""
    if fleet_kind(kind) is DomainKind.COVERAGE:
        room = float(instance.distances.sum())
        problem, _ = rendezvous_problem(instance, instance.start.cell, [room] * len(paths))
        return plan_value(problem, paths)
    if visits is None:
        raise ReconInputError("the mf metric of a fleet's plan needs the order of its visits")
    single = OrienteeringProblem.from_recon(instance)
    length = sum(path_length(instance.distances, p) for p in paths)
    return mf_rewards(single, visits) - single.alpha * length


def fleet_metric(
    instance: ReconInstance,
    paths: Sequence[Sequence[int]],
    vehicles: Sequence[tuple[str, float]],
    window: tuple[float, float],
    epsilon: float = DEFAULT_EPSILON,
    kind: DomainKind | str = DomainKind.COVERAGE,
) -> float:
    """The metric of ``paths`` exported as :func:`write_fleet_export` writes them, by our own
    evaluation (the order of the visits from the plan's schedule)."""
    _, sched = fleet_plan_text(instance, paths, vehicles, window, epsilon)
    return _scheduled_metric(instance, paths, vehicles, sched, kind)


def _scheduled_metric(
    instance: ReconInstance,
    paths: Sequence[Sequence[int]],
    vehicles: Sequence[tuple[str, float]],
    sched: Schedule,
    kind: DomainKind | str,
) -> float:
    """The metric of ``paths`` timed by ``sched``, by our own evaluation."""
    visits = fleet_visits(paths, sched, [v for v, _ in vehicles])
    return expected_fleet_metric(instance, paths, kind, visits)


def write_fleet_export(
    directory: str | Path,
    instance: ReconInstance,
    paths: Sequence[Sequence[int]],
    vehicles: Sequence[tuple[str, float]],
    window: tuple[float, float],
    epsilon: float = DEFAULT_EPSILON,
    kind: DomainKind | str = DomainKind.COVERAGE,
) -> tuple[dict[str, Path], float]:
    """Write the fleet's ``domain.pddl``, ``problem.pddl`` and ``plan.pddl`` of ``kind`` (the
    directory is checked by the caller); the files and the plan's metric by our own
    evaluation."""
    plan, sched = fleet_plan_text(instance, paths, vehicles, window, epsilon)
    out = Path(directory)
    files = {name: out / f"{name}.pddl" for name in ("domain", "problem", "plan")}
    texts = {
        "domain": fleet_domain_text(kind),
        "problem": fleet_problem_text(instance, vehicles, window, kind),
        "plan": plan,
    }
    write_texts_together(out, {files[k].name: text for k, text in texts.items()})
    return files, _scheduled_metric(instance, paths, vehicles, sched, kind)
