"""A general-world study's table and figure (SPEC §9): missions against the baselines flown on the
same seabeds with the same sonar, the risk accepted, and the calibration of the risks reported.

A general row is a mission task that sets a general option (``fractions``, ``mines``, ``sensor``,
``max_risk``, ``pass_cap``); its row carries its risk account and the three baselines' distances
and risks (:mod:`recon_opt.studies.tasks`). Calibration: over the accepted corridors of a group,
the share that truly hold a mine, with its one-sided 95 % Clopper–Pearson upper bound, against
``r*``; and the mines found on them against the sum of the risks reported for them.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from statistics import median
from typing import Any

from recon_opt.formats.tables import markdown_table, table

__all__ = ["general_rows", "general_table", "upper_bound", "write_general_figure"]

_GENERAL_KEYS = ("fractions", "mines", "sensor", "max_risk", "pass_cap", "look_worth")


def general_rows(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The mission rows of the general world: those that set a general option."""
    return [
        r
        for r in rows
        if r.get("kind") == "mission" and any(r.get(k) is not None for k in _GENERAL_KEYS)
    ]


def upper_bound(hits: int, trials: int, level: float = 0.95) -> float:
    """The one-sided Clopper–Pearson upper bound at ``level`` on a share of ``hits`` in
    ``trials``.

    Examples
    --------
    >>> round(upper_bound(0, 242), 4)
    0.0123
    """
    from scipy.stats import beta

    if trials == 0:
        return 1.0
    if hits >= trials:
        return 1.0
    return float(beta.ppf(level, hits + 1, trials - hits))


def _settings(row: dict[str, Any]) -> tuple[str, ...]:
    return tuple(str(row.get(k) if row.get(k) is not None else "-") for k in _GENERAL_KEYS)


def _vehicles(row: dict[str, Any]) -> int:
    return int(row.get("fleet_size") or 1)


def _group(row: dict[str, Any]) -> tuple[str, ...]:
    return (*_settings(row), str(_vehicles(row)))


def _makespans(rows: list[dict[str, Any]]) -> dict[tuple[Any, ...], float]:
    """One vehicle's makespan per seabed and settings, to pair a fleet's with."""
    return {
        (r.get("seed"), r.get("n"), *_settings(r)): r["makespan_s"]
        for r in rows
        if _vehicles(r) == 1 and r.get("makespan_s")
    }


def _span_ratio(row: dict[str, Any], one: dict[tuple[Any, ...], float]) -> float | None:
    base = one.get((row.get("seed"), row.get("n"), *_settings(row)))
    return row["makespan_s"] / base if base else None


def _ratio(row: dict[str, Any], key: str) -> float | None:
    other = row.get(key)
    return row["distance_m"] / other if other else None


def _best(row: dict[str, Any]) -> float | None:
    values = [row.get("full_distance_m"), row.get("seebyte_distance_m")]
    known = [v for v in values if v]
    return row["distance_m"] / min(known) if known else None


def _med(values: Iterable[float | None], fmt: str = "{:.3f}") -> str:
    got = [v for v in values if v is not None]
    return fmt.format(median(got)) if got else "-"


def general_table(rows: Iterable[dict[str, Any]], markdown: bool = False) -> str:
    """Per group of general settings and fleet size: missions and their outcomes, distance (a
    fleet's over all its vehicles) against the best of full coverage and SeeByte and against the
    oracle, the makespan and its ratio to one vehicle's on the same seabeds, the median risk
    accepted by the mission and by the baselines, and the calibration of the accepted
    corridors."""
    groups: dict[tuple[str, ...], list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        if r.get("error") is None and r.get("true_mines") is not None:
            groups[_group(r)].append(r)
    one = _makespans([r for rs in groups.values() for r in rs])
    head = [
        "fractions", "mines", "sensor", "r*", "cap", "look worth m", "vehicles", "missions",
        "corridor / none / endurance", "× best coverage", "× oracle",
        "makespan h (× one vehicle's)", "risk: mission / full / seebyte",
        "missed-mine corridors", "share (95 % bound)", "Σ risk reported", "wall s",
    ]  # fmt: skip
    out = []
    for key in sorted(groups):
        rs = groups[key]
        accepted = [r for r in rs if r["outcome"] == "corridor"]
        missed = sum(1 for r in accepted if r["missed_mines"] > 0)
        counts = [
            sum(r["outcome"] == o for r in rs) for o in ("corridor", "no_passage", "endurance")
        ]
        share = missed / len(accepted) if accepted else 0.0
        out.append(
            [
                *key,
                len(rs),
                " / ".join(map(str, counts)),
                _med(_best(r) for r in rs),
                _med(_ratio(r, "oracle_distance_m") for r in rs),
                _med((r.get("makespan_s", 0) / 3600 for r in rs), "{:.2f}")
                + _med((_span_ratio(r, one) for r in rs), " ({:.2f})"),
                " / ".join(
                    _med((r.get(k) for r in rs), "{:.4f}")
                    for k in ("risk", "full_risk", "seebyte_risk")
                ),
                f"{missed} of {len(accepted)}",
                f"{share:.3f} ({upper_bound(missed, len(accepted)):.3f})",
                f"{sum(r['risk'] for r in accepted):.2f}",
                _med((r.get("wall_time_s") for r in rs), "{:.1f}"),
            ]
        )
    return (markdown_table if markdown else table)(head, out)


def write_general_figure(rows: list[dict[str, Any]], directory: Path) -> Path | None:
    """``general.png``: the calibration of the accepted corridors (reported risk against the
    share that truly held a mine, by bins of reported risk) and the distance against the best
    coverage baseline and the oracle, per ``r*``; None without general rows."""
    done = [r for r in rows if r.get("error") is None and r.get("true_mines") is not None]
    if not done:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from recon_opt.report.figures import save_figure

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    accepted = [r for r in done if r["outcome"] == "corridor"]
    edges = [0.0, 0.005, 0.01, 0.02, 0.04, 0.07, 0.1]
    xs, ys, sizes = [], [], []
    for lo, hi in itertools.pairwise(edges):
        inside = [
            r for r in accepted if lo <= r["risk"] < hi or (hi == edges[-1] and r["risk"] == hi)
        ]
        if inside:
            xs.append(sum(r["risk"] for r in inside) / len(inside))
            ys.append(sum(r["missed_mines"] > 0 for r in inside) / len(inside))
            sizes.append(len(inside))
    left.plot([0, edges[-1]], [0, edges[-1]], color="#999999", linestyle="--", label="calibrated")
    left.scatter(xs, ys, s=[20 + s for s in sizes], color="#1f5fbf", zorder=3, label="bins")
    for x, y, s in zip(xs, ys, sizes, strict=True):
        left.annotate(str(s), (x, y), textcoords="offset points", xytext=(6, 4), fontsize=8)
    left.set_xlabel("risk reported (mean of the bin)")
    left.set_ylabel("share of accepted corridors with a mine")
    left.set_title("Calibration of the accepted corridors")
    left.legend(frameon=False)
    by: dict[str, list[float]] = defaultdict(list)
    for r in done:
        best, oracle = _best(r), _ratio(r, "oracle_distance_m")
        if best is not None:
            by[f"r* {r.get('max_risk')}\n× best coverage"].append(best)
        if oracle is not None:
            by[f"r* {r.get('max_risk')}\n× oracle"].append(oracle)
    names = sorted(by)
    if names:
        right.boxplot([by[k] for k in names], tick_labels=names, showfliers=False)
    right.set_ylabel("mission distance / the baseline's")
    right.set_title("Distance to a decision")
    return save_figure(fig, directory / "general.png")
