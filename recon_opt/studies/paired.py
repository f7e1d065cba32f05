"""Each method of a mission study against a reference method, seabed by seabed.

A study that varies one planning choice (the objective, a horizon, a replanning rule) over the
same seabeds is read best in pairs: the same seabed flown both ways.  For every method other
than the reference, and for the seabeds with a corridor and without, the table gives the
number of seabeds both flew (without an error), the median distance of each, the ratio of
the two (median and 90th percentile), on how many seabeds the method flew the shorter, the
same (within a metre) and the longer mission, how often each reached the right outcome, and
the median planning time per round of each.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from statistics import median
from typing import Any

from recon_opt.formats.tables import markdown_table, table
from recon_opt.models import ReconInputError
from recon_opt.studies.report import method_of, p90, right_outcome, seabed_of

__all__ = ["DEFAULT_REFERENCE", "paired_table"]

DEFAULT_REFERENCE = "auto+barrier"
"""The method ``recon-opt mission`` flies by default: the reference unless told another."""

SAME_M = 1.0
"""Two missions whose distances differ by at most this many metres flew the same distance."""


def _planning(rows: list[dict[str, Any]]) -> str:
    times = [float(r["planning_median_s"]) for r in rows if (r.get("rounds") or 0) > 0]
    return f"{median(times):.2f}" if times else ""


def paired_table(
    rows: Iterable[dict[str, Any]], reference: str | None = None, markdown: bool = False
) -> str | None:
    """The paired table of the mission rows of ``rows`` against ``reference``.

    Parameters
    ----------
    rows
        Store rows; only missions without an error count.
    reference
        The method to pair against (as the missions table names it); None takes
        `DEFAULT_REFERENCE` if the study flew it.
    markdown
        The table in Markdown, as the README has it.

    Returns
    -------
    str or None
        The table; None when there is nothing to pair (no reference given and the default
        not flown, or no other method).

    Raises
    ------
    ReconInputError
        If ``reference`` is given and no mission of the study flew it.
    """
    missions = [r for r in rows if r.get("kind") == "mission" and r.get("error") is None]
    methods = sorted({method_of(r) for r in missions})
    if reference is None:
        reference = DEFAULT_REFERENCE
        if reference not in methods:
            return None
    elif reference not in methods:
        raise ReconInputError(
            f"against: no mission of the study flew {reference!r}; its methods are "
            + ", ".join(repr(m) for m in methods)
        )
    base = {seabed_of(r): r for r in missions if method_of(r) == reference}
    pairs: dict[tuple[bool, str], list[tuple[dict[str, Any], dict[str, Any]]]] = defaultdict(list)
    for r in missions:
        method, ref = method_of(r), base.get(seabed_of(r))
        if method != reference and ref is not None:
            pairs[(bool(ref["corridor_exists"]), method)].append((r, ref))
    if not pairs:
        return None
    head = [
        "seabeds",
        "method",
        "against",
        "n",
        "distance km (median, method / against)",
        "× against (median / p90)",
        "shorter / same / longer",
        "right outcome (method / against)",
        "planning s per round (method / against)",
    ]
    body = []
    for (exists, method), got in sorted(pairs.items(), key=lambda kv: (not kv[0][0], kv[0][1])):
        mine, theirs = [p[0] for p in got], [p[1] for p in got]
        diff = [float(a["distance_m"]) - float(b["distance_m"]) for a, b in got]
        ratio = [float(a["distance_m"]) / float(b["distance_m"]) for a, b in got]
        body.append(
            [
                "with corridor" if exists else "without corridor",
                method,
                reference,
                len(got),
                f"{median(float(r['distance_m']) for r in mine) / 1000:.1f} / "
                f"{median(float(r['distance_m']) for r in theirs) / 1000:.1f}",
                f"{median(ratio):.2f} / {p90(ratio):.2f}",
                f"{sum(d < -SAME_M for d in diff)} / {sum(abs(d) <= SAME_M for d in diff)} / "
                f"{sum(d > SAME_M for d in diff)}",
                f"{sum(map(right_outcome, mine))} / "
                f"{sum(map(right_outcome, theirs))} of {len(got)}",
                f"{_planning(mine)} / {_planning(theirs)}",
            ]
        )
    return (markdown_table if markdown else table)(head, body)
