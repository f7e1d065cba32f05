"""PDDL 2.2 export of a recon round: domain, problem and a timed plan that VAL accepts.

Three domains:

``recon``
    The paper's Figure 8 with its parentheses balanced, otherwise as printed:
    its metric is the order-dependent mf value.
``coverage`` (domain ``recon-coverage``)
    Hypotheses are objects; a leg's end disproves every open hypothesis its
    waypoint covers (``forall`` over a ``when``, each part marked ``at end``)
    and adds ``λ·weight``; the metric equals the coverage objective exactly.
``coverage-numeric`` (domain ``recon-coverage-numeric``)
    The same metric in a form POPF-family planners accept: hypotheses as 0/1
    fluents ``(open ?h)``, ``open := open · (1 − cv(to, h))`` at each leg's
    end, the distance summed in ``(dist)``, and ``minimize (dist) + Σ λ·w·open``,
    which is λ·(total weight) minus the coverage value.

Numbers are written with six decimals; a plan's durations are the
distances as written, and its times come from the temporal LP.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from enum import Enum
from pathlib import Path

from recon_opt.formats.outputs import write_texts_together
from recon_opt.models import OrienteeringProblem, ReconInputError, ReconInstance, Schedule
from recon_opt.models.checks import check_choice
from recon_opt.solver.objectives import mf_value, path_value
from recon_opt.solver.temporal_lp import DEFAULT_EPSILON, schedule

__all__ = [
    "COVERAGE_LEG_REWARD",
    "DOMAINS",
    "MF_LEG_REWARD",
    "DomainKind",
    "domain_text",
    "expected_metric",
    "hypothesis_facts",
    "mf_facts",
    "plan_text",
    "problem_text",
    "write_export",
]


class DomainKind(Enum):
    """The PDDL domains of an export (the module docstring says what each is)."""

    RECON = "recon"
    COVERAGE = "coverage"
    COVERAGE_NUMERIC = "coverage-numeric"

    @property
    def domain_name(self) -> str:
        """The name in ``(define (domain …))``."""
        return "recon" if self is DomainKind.RECON else f"recon-{self.value}"

    @classmethod
    def of(cls, kind: DomainKind | str) -> DomainKind:
        """The kind named ``kind``; a :class:`ReconInputError` for an unknown name."""
        return check_choice(cls, kind, "domain")


DOMAINS = tuple(k.value for k in DomainKind)
"""The names of the domain kinds, as the command line takes them."""
FINISH_DURATION = 1.0


def _num(x: float) -> str:
    return f"{x:.6f}"


def _fine(x: float) -> str:
    """Rewards, values and factors: nine decimals keep the metric within 1e-9 relative."""
    return f"{x:.9f}"


def _leg_head(planner_goal: bool) -> str:
    """doLeg's parameters, duration and condition; with a ``finish`` action, a leg also needs
    the mission unfinished throughout, so that ``finish`` ends it."""
    unfinished = "\n                    (at start (notDone)) (over all (notDone))" * planner_goal
    return f"""  (:durative-action doLeg
    :parameters (?from ?to - waypoint)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (at ?from)) (over all (not (= ?from ?to)))
                    (at start (notVisited ?to)){unfinished})
"""


_FINISH = f"""  (:durative-action finish
    :parameters ()
    :duration (= ?duration {_num(FINISH_DURATION)})
    :condition (at start (notDone))
    :effect (and (at start (not (notDone))) (at end (done))))
"""


MF_LEG_REWARD = (
    "      (at end (increase (reward) (- (rewardof ?to) (distance ?from ?to))))\n"
    "      (forall (?w - waypoint) (at end (assign (rewardof ?w) (* (rewardof ?w) (mf ?to ?w)))))"
)
"""A leg's reward in the paper's form (Figure 8): the reward of its end waypoint less the
distance, and every waypoint's reward decayed by its factor (the last effects of ``doLeg``)."""
COVERAGE_LEG_REWARD = (
    "      (at end (decrease (reward) (distance ?from ?to)))\n"
    "      (forall (?h - hypothesis)\n"
    "        (when (and (at end (covers ?to ?h)) (at end (open ?h)))\n"
    "              (and (at end (not (open ?h)))\n"
    "                   (at end (increase (reward) (value ?h))))))"
)
"""A leg's reward in the exact coverage form: less the distance, plus the value of every open
hypothesis its waypoint covers, which it disproves (the last effects of ``doLeg``)."""


def mf_facts(instance: ReconInstance, names: list[str]) -> list[str]:
    """Each waypoint's reward ``rewardof`` and the factors ``mf`` of the paper's form."""
    n = len(names)
    out = [f"    (= (rewardof {names[i]}) {_fine(instance.reward(i))})" for i in range(n)]
    out += [
        f"    (= (mf {names[i]} {names[j]}) {_fine(instance.mf(i, j))})"
        for i in range(n)
        for j in range(n)
    ]
    return out


def hypothesis_facts(instance: ReconInstance, names: list[str]) -> list[str]:
    """Every hypothesis open with its value ``λ·weight``, and what each waypoint covers."""
    out = []
    for h in instance.hypotheses:
        out.append(f"    (open {_hyp(h.id)})")
        out.append(f"    (= (value {_hyp(h.id)}) {_fine(instance.lam * h.weight)})")
    for i, cov in enumerate(instance.coverage, start=1):
        out.extend(f"    (covers {names[i]} {_hyp(k)})" for k in cov)
    return out


def domain_text(kind: DomainKind | str = DomainKind.COVERAGE, planner_goal: bool = False) -> str:
    """The domain of ``kind``; with ``planner_goal``, a ``finish`` action making ``(done)``."""
    kind = DomainKind.of(kind)
    extra_preds = " (done) (notDone)" if planner_goal else ""
    finish = _FINISH if planner_goal else ""
    if kind is DomainKind.RECON:
        return (
            "(define (domain recon)\n"
            "  (:requirements :typing :durative-actions :fluents :timed-initial-literals "
            ":conditional-effects :equality)\n"
            "  (:types waypoint hypothesis)\n"
            f"  (:predicates (at ?p - waypoint) (notVisited ?p - waypoint){extra_preds})\n"
            "  (:functions (reward) (rewardof ?w - waypoint) (distance ?p1 ?p2 - waypoint) "
            "(mf ?w1 ?w2 - waypoint))\n"
            + _leg_head(planner_goal)
            + "    :effect (and (at end (at ?to)) (at start (not (at ?from))) "
            "(at start (not (notVisited ?to)))\n" + MF_LEG_REWARD + "))\n" + finish + ")\n"
        )
    if kind is DomainKind.COVERAGE:
        return (
            "(define (domain recon-coverage)\n"
            "  (:requirements :typing :durative-actions :fluents :conditional-effects :equality)\n"
            "  (:types waypoint hypothesis)\n"
            "  (:predicates (at ?p - waypoint) (notVisited ?p - waypoint) "
            f"(covers ?w - waypoint ?h - hypothesis) (open ?h - hypothesis){extra_preds})\n"
            "  (:functions (reward) (distance ?p1 ?p2 - waypoint) (value ?h - hypothesis))\n"
            + _leg_head(planner_goal)
            + "    :effect (and (at start (not (at ?from))) (at start (not (notVisited ?to))) "
            "(at end (at ?to))\n" + COVERAGE_LEG_REWARD + "))\n" + finish + ")\n"
        )
    return (
        "(define (domain recon-coverage-numeric)\n"
        "  (:requirements :typing :durative-actions :fluents :conditional-effects :equality)\n"
        "  (:types waypoint hypothesis)\n"
        f"  (:predicates (at ?p - waypoint) (notVisited ?p - waypoint){extra_preds})\n"
        "  (:functions (dist) (distance ?p1 ?p2 - waypoint) (open ?h - hypothesis) "
        "(cv ?w - waypoint ?h - hypothesis))\n"
        + _leg_head(planner_goal)
        + "    :effect (and (at start (not (at ?from))) (at start (not (notVisited ?to))) "
        "(at end (at ?to))\n"
        "      (at end (increase (dist) (distance ?from ?to)))\n"
        "      (forall (?h - hypothesis) (at end (assign (open ?h) "
        "(* (open ?h) (- 1 (cv ?to ?h))))))))\n" + finish + ")\n"
    )


def _hyp(k: int) -> str:
    return f"h{k}"


def problem_text(
    instance: ReconInstance,
    kind: DomainKind | str = DomainKind.COVERAGE,
    planner_goal: bool = False,
) -> str:
    """The problem for ``kind``: objects named from cells, a distance for every ordered pair."""
    kind = DomainKind.of(kind)
    nodes = instance.nodes
    names = [w.id for w in nodes]
    n = len(nodes)
    d = instance.distances
    out = [
        f"(define (problem recon-round-{names[0]})",
        f"  (:domain {kind.domain_name})",
        "  (:objects",
    ]
    out.append("    " + " ".join(names) + " - waypoint")
    if kind is not DomainKind.RECON and instance.hypotheses:
        out.append("    " + " ".join(_hyp(h.id) for h in instance.hypotheses) + " - hypothesis")
    out.append("  )")
    out.append("  (:init")
    out.append(f"    (at {names[0]})")
    out.extend(f"    (notVisited {names[i]})" for i in range(1, n))
    if planner_goal:
        out.append("    (notDone)")
    for i in range(n):
        for j in range(n):
            if i != j:
                out.append(f"    (= (distance {names[i]} {names[j]}) {_num(d[i, j])})")
    if kind is DomainKind.RECON:
        out += ["    (= (reward) 0)", *mf_facts(instance, names)]
        metric = "(:metric maximize (reward))"
    elif kind is DomainKind.COVERAGE:
        out += ["    (= (reward) 0)", *hypothesis_facts(instance, names)]
        metric = "(:metric maximize (reward))"
    else:
        out.append("    (= (dist) 0)")
        for h in instance.hypotheses:
            out.append(f"    (= (open {_hyp(h.id)}) 1)")
        for i in range(n):
            covered = set(instance.covered_by(i))
            for h in instance.hypotheses:
                out.append(f"    (= (cv {names[i]} {_hyp(h.id)}) {1 if h.id in covered else 0})")
        terms = " ".join(
            f"(* {_fine(instance.lam * h.weight)} (open {_hyp(h.id)}))" for h in instance.hypotheses
        )
        metric = f"(:metric minimize (+ (dist) {terms}))" if terms else "(:metric minimize (dist))"
    out.append("  )")
    out.append("  (:goal (done))" if planner_goal else "  (:goal (and))")
    out.append(f"  {metric}")
    out.append(")")
    return "\n".join(out) + "\n"


def _written(x: float) -> float:
    return float(_num(x))


def plan_text(
    instance: ReconInstance,
    path: Sequence[int],
    epsilon: float = DEFAULT_EPSILON,
    planner_goal: bool = False,
    speed: float = 1.0,
) -> tuple[str, Schedule]:
    """The timed plan of ``path`` (node indices from the start) and its schedule.

    Durations are the distances as the problem writes them, divided by
    ``speed``; times come from :func:`recon_opt.solver.temporal_lp.schedule`.
    """
    if not path or path[0] != 0:
        raise ReconInputError("a plan's path must start at node 0, the vehicle")
    if not (speed > 0):
        raise ReconInputError(f"speed must be positive, got {speed}")
    names = [w.id for w in instance.nodes]
    durations = [_written(instance.distances[a, b]) / speed for a, b in itertools.pairwise(path)]
    if planner_goal:
        durations.append(FINISH_DURATION)
    sched = schedule({"auv": durations}, epsilon=epsilon)
    lines = []
    for k, (a, b) in enumerate(itertools.pairwise(path)):
        lines.append(
            f"{_num(sched.starts['auv'][k])}: (doLeg {names[a]} {names[b]}) [{_num(durations[k])}]"
        )
    if planner_goal:
        k = len(durations) - 1
        lines.append(f"{_num(sched.starts['auv'][k])}: (finish) [{_num(FINISH_DURATION)}]")
    return "\n".join(lines) + ("\n" if lines else ""), sched


def expected_metric(instance: ReconInstance, path: Sequence[int], kind: DomainKind | str) -> float:
    """What the PDDL metric of ``path`` is, by our own evaluation (for cross-checks)."""
    kind = DomainKind.of(kind)
    if kind is DomainKind.RECON:
        return mf_value(instance, path)
    value = path_value(OrienteeringProblem.from_recon(instance), path)
    if kind is DomainKind.COVERAGE:
        return value
    return float(instance.lam * instance.weights.sum()) - value


def write_export(
    directory: str | Path,
    instance: ReconInstance,
    path: Sequence[int],
    kind: DomainKind | str = DomainKind.COVERAGE,
    epsilon: float = DEFAULT_EPSILON,
    planner_goal: bool = False,
    force: bool = False,
) -> dict[str, Path]:
    """Write ``domain.pddl``, ``problem.pddl`` and ``plan.pddl`` into ``directory``: the three
    or, if one cannot be written, none.

    Existing files are overwritten only with ``force``.
    """
    out = Path(directory)
    if out.exists() and not out.is_dir():
        raise ReconInputError(f"{str(out)!r} exists and is not a directory")
    files = {name: out / f"{name}.pddl" for name in ("domain", "problem", "plan")}
    clash = [str(p) for p in files.values() if p.exists()]
    if clash and not force:
        raise ReconInputError(f"{clash[0]!r} exists; pass --force to overwrite it")
    plan, _ = plan_text(instance, path, epsilon, planner_goal)
    texts = {
        "domain": domain_text(kind, planner_goal),
        "problem": problem_text(instance, kind, planner_goal),
        "plan": plan,
    }
    write_texts_together(out, {files[k].name: text for k, text in texts.items()})
    return files
