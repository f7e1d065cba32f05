"""A fleet study's table and figure, from its store: each fleet against one vehicle on the
same seabeds.

A fleet row is a mission task that sets ``vehicles`` or ``fleet``.  Each is paired with the
one-vehicle row (``vehicles = 1``) of the same seabed (seed, size, flat fraction,
correlation): its makespan to a decision and its total distance as ratios to that vehicle's.
A row without an error passed the fleet's audit, which checks that every vehicle was at
every rendezvous inside its window.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from statistics import median
from typing import Any

from recon_opt.formats.tables import markdown_table, table
from recon_opt.studies.report import p90, right_outcome, seabed_of

__all__ = ["fleet_label", "fleet_rows", "fleet_table", "write_fleet_figure"]


def fleet_rows(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The two-class world's mission rows of a fleet study (they set ``vehicles`` or
    ``fleet``); the general world's fleets are in its own table
    (:mod:`recon_opt.studies.general_report`)."""
    return [
        r
        for r in rows
        if r.get("kind") == "mission"
        and (r.get("vehicles") is not None or r.get("fleet") is not None)
        and r.get("corridor_exists") is not None
    ]


def fleet_label(row: dict[str, Any]) -> str:
    """How a row's fleet reads in the table: ``2 vehicles``, ``3 vehicles, loss 0.3``,
    ``2 vehicles, acoustic``, ``2 vehicles, team rounds`` (``search = "plan"``), ``2 vehicles,
    all pooled`` (``lead_alone = false``), ``2 never surfacing``, or the fleet file's name."""
    loss = row.get("comms_loss") or 0.0
    if row.get("fleet") is not None:
        who = Path(str(row["fleet"])).name
    else:
        k = int(row["vehicles"])
        who = f"{k} vehicle" + ("s" if k > 1 else "")
    if row.get("never_surface"):
        return who.replace("vehicles", "never surfacing")
    extras = [f"loss {loss:g}"] if loss else []
    if row.get("acoustic"):
        modem = row.get("modem_loss") or 0.0
        extras.append(f"acoustic, modem loss {modem:g}" if modem else "acoustic")
    extras += ["team rounds"] if row.get("search") == "plan" else []
    extras += ["all pooled"] if row.get("lead_alone") is False else []
    return ", ".join([who, *extras])


def _ratios(rows: list[dict[str, Any]]) -> dict[str, list[tuple[dict[str, Any], float, float]]]:
    """Per fleet label, each row that has a one-vehicle row on its seabed, with its makespan
    and distance as ratios to that vehicle's."""
    ok = [r for r in rows if r.get("error") is None]
    one = {seabed_of(r): r for r in ok if r.get("vehicles") == 1 and r.get("fleet") is None}
    out: dict[str, list[tuple[dict[str, Any], float, float]]] = defaultdict(list)
    for r in ok:
        base = one.get(seabed_of(r))
        if base is None or not base["makespan_s"] or not base["distance_m"]:
            continue
        out[fleet_label(r)].append(
            (r, r["makespan_s"] / base["makespan_s"], r["distance_m"] / base["distance_m"])
        )
    return out


def fleet_table(rows: Iterable[dict[str, Any]], markdown: bool = False) -> str:
    """The fleets table: per fleet and kind of seabed (all, with a corridor, without), the
    right outcomes, the makespan and its ratio to one vehicle's, the distance ratio, the
    seabeds where the fleet is more than 5 % slower than one vehicle, the rendezvous and the
    exchanges lost (``markdown``: as the README has it)."""
    rows = fleet_rows(rows)
    errors: dict[str, int] = defaultdict(int)
    for r in rows:
        if r.get("error") is not None:
            errors[fleet_label(r)] += 1
    head = [
        "seabeds",
        "fleet",
        "n",
        "right outcome",
        "makespan h (median)",
        "× one vehicle's makespan (median / p90)",
        "× one vehicle's distance (median / p90)",
        "> 5 % slower (worst ×)",
        "rendezvous (median)",
        "exchanges lost",
        "errors",
    ]
    body = []
    by_label = _ratios(rows)
    order = sorted(by_label, key=lambda s: (int(s.split()[0]) if s[0].isdigit() else 99, s))
    for kind, keep in (("all", None), ("with corridor", True), ("without corridor", False)):
        for label in order:
            got = [
                t for t in by_label[label] if keep is None or bool(t[0]["corridor_exists"]) is keep
            ]
            if not got:
                continue
            rs = [t[0] for t in got]
            span, dist = [t[1] for t in got], [t[2] for t in got]
            right = sum(map(right_outcome, rs))
            met = sum(int(r.get("rendezvous") or 0) for r in rs)
            lost = sum(int(r.get("exchanges_lost") or 0) for r in rs)
            body.append(
                [
                    kind,
                    label,
                    len(rs),
                    f"{right} of {len(rs)}",
                    f"{median(r['makespan_s'] for r in rs) / 3600:.2f}",
                    f"{median(span):.2f} / {p90(span):.2f}",
                    f"{median(dist):.2f} / {p90(dist):.2f}",
                    f"{sum(x > 1.05 for x in span)} ({max(span):.2f})",
                    f"{median(int(r.get('rendezvous') or 0) for r in rs):.0f}",
                    f"{lost} of {met}" if met else "",
                    errors[label] if kind == "all" else "",
                ]
            )
    return (markdown_table if markdown else table)(head, body)


def write_fleet_figure(rows: list[dict[str, Any]], directory: Path) -> Path | None:
    """Box plots of each fleet's makespan and distance as ratios to one vehicle's, into
    ``directory / "fleets.png"``; None without fleet rows."""
    by_label = _ratios(fleet_rows(rows))
    labels = [s for s in sorted(by_label) if not s.startswith("1 vehicle")]
    if not labels:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from recon_opt.report.figures import save_figure

    height = max(3.0, 0.4 * len(labels) + 1.2)
    fig, axes = plt.subplots(1, 2, figsize=(12, height), sharey=True, layout="constrained")
    for ax, at, what in ((axes[0], 1, "makespan"), (axes[1], 2, "total distance")):
        across = labels[::-1]
        boxes = [[t[at] for t in by_label[s]] for s in across]
        ax.boxplot(boxes, tick_labels=across, orientation="horizontal")
        ax.axvline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xlabel(f"{what} / one vehicle's")
        ax.tick_params(axis="y", labelsize=8)
    return save_figure(fig, directory / "fleets.png")
