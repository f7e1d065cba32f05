"""A study's tables and figures, from its store: missions by seabed kind and method, solver
runs by set, method and time limit.

Mission rows: distance to a decision (median and 90th percentile), its ratio to the oracle of the
mission's phase 1 (on a seabed without a corridor an oracle without phase 1 flies nothing), to
the certified bound (:mod:`recon_opt.mission.certify`; rows of older studies have none) and to
full coverage on the same seabed (each computed by each task), rounds, replans, planning time
per round, and how often the outcome is the truth's.  Solver rows: how often a run proves the
optimum (and within 1 s), how often it decides (a gap of at most 1 %), the median gap to its own
bound and to the best bound of any run of the instance, how often it reaches the best value of
any run, its first incumbent, and the most time it took past its limit.
"""

from __future__ import annotations

import functools
import math
from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from statistics import median
from typing import Any

from recon_opt.formats.tables import markdown_table, table

__all__ = [
    "SEABED_OPTIONS",
    "code_summary",
    "method_of",
    "mission_table",
    "p90",
    "right_outcome",
    "seabed_of",
    "solver_method",
    "solver_table",
    "write_figures",
]

SEABED_OPTIONS = ("seed", "n", "flat", "corr", "side", "map")
"""The mission options that make a mission's seabed."""


def seabed_of(row: dict[str, Any]) -> tuple[Any, ...]:
    """The seabed a mission row flew, as the values of its seabed options (None: not set)."""
    return tuple(row[k] if _set(row.get(k)) else None for k in SEABED_OPTIONS)


def right_outcome(row: dict[str, Any]) -> bool:
    """Whether a mission row decided as the truth says: a corridor where one exists, no
    passage where none does."""
    return bool(row["outcome"] == ("corridor" if row["corridor_exists"] else "no_passage"))


def p90(values: list[float]) -> float:
    """The 90th percentile of ``values`` (the smallest value at or above 90 % of them)."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, math.ceil(0.9 * len(ordered)) - 1)]


def _num(row: dict[str, Any], key: str) -> float:
    value = row.get(key)
    return (
        float(value) if isinstance(value, int | float) and not isinstance(value, bool) else math.nan
    )


_NAMED_BY_METHOD = frozenset(
    {
        "seed",
        "n",
        "flat",
        "corr",
        "map",
        "side",
        "planner",
        "baseline",
        "barrier_check",
        "objective",
    }
)
"""Mission options a row's method already names, or that say which seabed it flew."""


def _set(value: Any) -> bool:
    return value is not None and not (isinstance(value, float) and math.isnan(value))


@functools.cache
def _told() -> frozenset[str]:
    """Mission options that set how the planner flies, beside its method."""
    from recon_opt.studies.argv import mission_options

    return frozenset(mission_options() - _NAMED_BY_METHOD)


def method_of(row: dict[str, Any]) -> str:
    """The planner and what it was told: ``auto+barrier+expected horizon=2000``."""
    name = str(row.get("method") or row.get("baseline") or row.get("planner") or "?")
    if row.get("kind") != "mission" or row.get("baseline"):
        return name
    told = sorted(k for k in _told() if _set(row.get(k)))
    return " ".join(
        [name, *(f"{k}={row[k]:g}" if isinstance(row[k], float) else f"{k}={row[k]}" for k in told)]
    )


def mission_table(rows: Iterable[dict[str, Any]], markdown: bool = False) -> str:
    """The missions table (for people; with ``markdown``, as the README has it)."""
    missions = [r for r in rows if r.get("kind") == "mission" and r.get("error") is None]
    groups: dict[tuple[bool, str], list[dict[str, Any]]] = defaultdict(list)
    for r in missions:
        groups[(bool(r["corridor_exists"]), method_of(r))].append(r)
    head = [
        "seabeds",
        "method",
        "n",
        "distance km (median / p90)",
        "× oracle of its phase 1 (median)",
        "× certified bound (median)",
        "× full (median)",
        "rounds",
        "replans",
        "planning s per round (median)",
        "right outcome",
    ]
    body = []
    for (exists, method), rs in sorted(groups.items(), key=lambda kv: (not kv[0][0], kv[0][1])):
        km = [_num(r, "distance_m") / 1000 for r in rs]
        oracle = _ratios(rs, "oracle_distance_m")  # none where the oracle flew nothing
        full = _ratios(rs, "full_distance_m")
        bound = _ratios(rs, "certified_bound_m")  # rows of older studies have none
        right = sum(map(right_outcome, rs))
        planned = [_num(r, "planning_median_s") for r in rs if _num(r, "rounds") > 0]
        body.append(
            [
                "with corridor" if exists else "without corridor",
                method,
                len(rs),
                f"{median(km):.1f} / {p90(km):.1f}",
                f"{median(oracle):.2f}" if oracle else "–",
                f"{median(bound):.2f}" if bound else "–",
                f"{median(full):.2f}" if full else "–",
                f"{median(_num(r, 'rounds') for r in rs):.0f}",
                f"{median(_num(r, 'replans') for r in rs):.0f}",
                f"{median(planned) if planned else 0:.2f}",
                f"{100 * right / len(rs):.0f} %",
            ]
        )
    return (markdown_table if markdown else table)(head, body)


def _ratios(rows: list[dict[str, Any]], key: str) -> list[float]:
    """Each row's distance over its ``key`` distance, where that is a positive number (an
    oracle without phase 1 flies nothing on a seabed without a corridor)."""
    over = [(_num(r, "distance_m"), _num(r, key)) for r in rows]
    return [d / o for d, o in over if math.isfinite(o) and o > 0]


def _gap(value: float, bound: float) -> float:
    if not (math.isfinite(value) and math.isfinite(bound)):
        return math.inf
    diff = max(bound - value, 0.0)
    if diff <= 1e-9 * max(1.0, abs(bound)):
        return 0.0
    return diff / abs(value) if value else math.inf


def _instance(row: dict[str, Any]) -> str:
    """The instance a solver row ran, with its objective: its file, or the generated round's
    seabed."""
    if row.get("kind") == "round":
        return f"{_solver_set(row)} round " + ",".join(
            f"{k}={row.get(k)}" for k in ("seed", "n", "flat", "corr", "lam")
        )
    return f"{_solver_set(row)} {row.get('file') or row['key']}"


def _solver_set(row: dict[str, Any]) -> str:
    """A solver row's set, named with its objective where that is not coverage: runs on the
    mf metric are neither compared nor pooled with coverage runs."""
    kind = row.get("objective_kind") or "coverage"
    return str(row.get("set")) + ("" if kind == "coverage" else f" ({kind})")


def solver_method(row: dict[str, Any]) -> str:
    """A solve's method, with its MIP's engine where it runs a MIP on one that is not HiGHS:
    ``auto (scip)`` (the heuristic runs none)."""
    method, backend = str(row.get("method", "auto")), row.get("backend")
    if method == "heuristic" or not _set(backend) or backend == "highs":
        return method
    return f"{method} ({backend})"


def solver_table(rows: Iterable[dict[str, Any]], markdown: bool = False) -> str:
    """The solver runs table: one row per set, method (and engine) and time limit
    (``markdown``: as the README has it)."""
    runs = [r for r in rows if r.get("kind") in ("solve", "round") and r.get("error") is None]
    best_value: dict[str, float] = defaultdict(lambda: -math.inf)
    best_bound: dict[str, float] = defaultdict(lambda: math.inf)
    name = _instance
    for r in runs:
        best_value[name(r)] = max(best_value[name(r)], _num(r, "objective"))
        b = _num(r, "bound")
        best_bound[name(r)] = min(best_bound[name(r)], b if math.isfinite(b) else math.inf)
    groups: dict[tuple[str, str, float], list[dict[str, Any]]] = defaultdict(list)
    for r in runs:
        groups[(_solver_set(r), solver_method(r), _num(r, "time_limit"))].append(r)
    head = [
        "set",
        "method",
        "limit s",
        "n",
        "optimal",
        "optimal < 1 s (slowest proof s)",
        "decided (gap ≤ 1 %)",
        "median gap",
        "median gap to best bound",
        "at best known",
        "first incumbent s (median)",
        "most s past the limit",
    ]
    body = []
    for (s, method, limit), rs in sorted(groups.items()):
        optimal = [r for r in rs if r.get("status") == "OPTIMAL"]
        quick = [r for r in optimal if _num(r, "runtime") < 1.0]
        slowest = max((_num(r, "runtime") for r in optimal), default=math.nan)
        own = [_gap(_num(r, "objective"), _num(r, "bound")) for r in rs]
        to_best = [_gap(_num(r, "objective"), best_bound[name(r)]) for r in rs]
        at_best = [r for r in rs if _num(r, "objective") >= best_value[name(r)] - 1e-6]
        first = [_num(r, "time_to_first") for r in rs if math.isfinite(_num(r, "time_to_first"))]
        past = max((_num(r, "runtime") - limit for r in rs), default=0.0)
        body.append(
            [
                s,
                method,
                f"{limit:g}",
                len(rs),
                f"{100 * len(optimal) / len(rs):.0f} %",
                f"{len(quick)} of {len(rs)} ({slowest:.2f})",
                f"{100 * sum(g <= 0.01 for g in own) / len(rs):.0f} %",
                f"{100 * median(own):.2f} %",
                f"{100 * median(to_best):.2f} %",
                f"{100 * len(at_best) / len(rs):.0f} %",
                f"{median(first):.3f}" if first else "",
                f"{max(past, 0.0):.3f}",
            ]
        )
    return (markdown_table if markdown else table)(head, body)


def code_summary(rows: Iterable[dict[str, Any]]) -> str:
    """Which code produced the rows, most rows first: ``0.1.0+g1a2b3c (240 rows), unrecorded
    (55 rows)`` (rows written before the store recorded it are ``unrecorded``)."""
    counts: dict[str, int] = defaultdict(int)
    for r in rows:
        counts[str(r["code"]) if _set(r.get("code")) else "unrecorded"] += 1
    ranked = sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    return ", ".join(f"{code} ({n} row{'s' if n != 1 else ''})" for code, n in ranked)


def write_figures(rows: list[dict[str, Any]], directory: Path) -> list[Path]:
    """Figures of the tables: missions' ratio to the oracle, solver gaps; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from recon_opt.report.figures import save_figure

    written = []
    missions = [r for r in rows if r.get("kind") == "mission" and r.get("error") is None]
    if missions:
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), layout="constrained")
        for ax, exists in zip(axes, (True, False), strict=True):
            by: dict[str, list[float]] = defaultdict(list)
            for r in missions:
                if bool(r["corridor_exists"]) is exists:
                    by[method_of(r)] += _ratios([r], "oracle_distance_m")
            names = sorted(n for n in by if by[n])
            if names:
                ax.boxplot([by[m] for m in names], tick_labels=names, showfliers=False)
            ax.set_title(("with" if exists else "without") + " a corridor")
            ax.set_ylabel("distance / the oracle's")
            ax.tick_params(axis="x", rotation=30)
        written.append(save_figure(fig, directory / "missions.png"))
    runs = [r for r in rows if r.get("kind") in ("solve", "round") and r.get("error") is None]
    if runs:
        fig, ax = plt.subplots(figsize=(12, 6), layout="constrained")
        groups: dict[str, list[float]] = defaultdict(list)
        for r in runs:
            label = f"{_solver_set(r)} {solver_method(r)} {_num(r, 'time_limit'):g}s"
            gap = _gap(_num(r, "objective"), _num(r, "bound"))
            groups[label].append(min(gap, 1.0) * 100)
        names = sorted(groups)
        ax.boxplot([groups[g] for g in names], tick_labels=names, showfliers=False)
        ax.set_ylabel("gap to its own bound (%)")
        ax.tick_params(axis="x", labelsize=7, rotation=90)  # a label per group, upright
        written.append(save_figure(fig, directory / "solver_gaps.png"))
    return written
