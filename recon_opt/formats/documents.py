"""Versioned JSON documents for seabeds, knowledge and instances.

Every document is an object with ``"schema"`` (its kind, e.g.
``"recon_opt.instance"``) and ``"version"`` (an integer, now 1).  The
fields are described in ``docs/json.md``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from recon_opt.formats.outputs import write_text_atomically
from recon_opt.formats.risk_documents import risk_to_dict
from recon_opt.models import (
    DEFAULT_SIDE_M,
    Hypothesis,
    HypothesisStatus,
    Knowledge,
    Leg,
    MissionLog,
    ReconInputError,
    ReconInstance,
    RoundRecord,
    Seabed,
    SolveResult,
    Waypoint,
)
from recon_opt.models.fleet import FleetLog
from recon_opt.models.grid import CellState
from recon_opt.world.seabed import seabed_from_ascii

__all__ = [
    "SCHEMA_VERSION",
    "check_header",
    "fleet_log_to_dict",
    "header",
    "instance_from_dict",
    "instance_to_dict",
    "knowledge_from_dict",
    "knowledge_to_dict",
    "log_to_dict",
    "mission_log_to_dict",
    "read_document",
    "read_instance",
    "read_seabed",
    "read_text",
    "result_to_dict",
    "seabed_from_dict",
    "seabed_to_dict",
    "write_document",
]

SCHEMA_VERSION = 1

Document = dict[str, Any]


def header(kind: str) -> Document:
    """The schema and version fields of a ``recon_opt.<kind>`` document."""
    return {"schema": f"recon_opt.{kind}", "version": SCHEMA_VERSION}


def check_header(doc: object, kind: str) -> Document:
    if not isinstance(doc, dict):
        raise ReconInputError(f"a {kind} document must be a JSON object, got {type(doc).__name__}")
    schema = doc.get("schema")
    if schema != f"recon_opt.{kind}":
        raise ReconInputError(f"schema must be 'recon_opt.{kind}', got {schema!r}")
    version = doc.get("version")
    if version != SCHEMA_VERSION:
        raise ReconInputError(
            f"version {version!r} of {schema} is not supported (this is version {SCHEMA_VERSION})"
        )
    return doc


def _field(doc: Document, name: str, kind: type | tuple[type, ...], where: str = "") -> Any:
    label = f"{where}{name}"
    if name not in doc:
        raise ReconInputError(f"field {label!r} is missing")
    value = doc[name]
    if isinstance(value, bool) and bool not in (kind if isinstance(kind, tuple) else (kind,)):
        raise ReconInputError(f"field {label!r} has the wrong type: {value!r}")
    if not isinstance(value, kind):
        raise ReconInputError(f"field {label!r} has the wrong type: {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise ReconInputError(f"field {label!r} must be finite, got {value!r}")
    return value


def _cell(value: object, label: str) -> tuple[int, int]:
    if (
        not isinstance(value, list)
        or len(value) != 2
        or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        raise ReconInputError(
            f"field {label!r} must be a [row, col] pair of integers, got {value!r}"
        )
    return (value[0], value[1])


def _rows(doc: Document, chars: str) -> list[str]:
    rows: list[str] = _field(doc, "rows", list)
    if not rows or not all(isinstance(r, str) for r in rows):
        raise ReconInputError("field 'rows' must be a non-empty list of strings")
    for i, row in enumerate(rows):
        if len(row) != len(rows[0]):
            raise ReconInputError(f"field 'rows' is ragged: row {i} has {len(row)} cells")
        bad = set(row) - set(chars)
        if bad:
            raise ReconInputError(
                f"field 'rows' row {i} has an unknown character {sorted(bad)[0]!r}"
            )
    return rows


def seabed_to_dict(seabed: Seabed) -> Document:
    """A seabed as a JSON-ready dict: ``rows`` of ``.`` (flat), ``#`` (complex) and ``X``
    (no-fly)."""
    return {**header("seabed"), "side_m": seabed.side_m, "rows": seabed.to_ascii().splitlines()}


def seabed_from_dict(doc: object) -> Seabed:
    """The seabed of a ``recon_opt.seabed`` document."""
    d = check_header(doc, "seabed")
    side = float(_field(d, "side_m", (int, float)))
    return seabed_from_ascii("\n".join(_rows(d, ".#X")), side)


def knowledge_to_dict(knowledge: Knowledge) -> Document:
    """Knowledge as a JSON-ready dict: ``rows`` of ``.`` flat, ``#`` complex, ``?`` unknown."""
    return {
        **header("knowledge"),
        "side_m": knowledge.side_m,
        "rows": knowledge.to_ascii().splitlines(),
    }


def knowledge_from_dict(doc: object) -> Knowledge:
    """The knowledge of a ``recon_opt.knowledge`` document."""
    d = check_header(doc, "knowledge")
    side = float(_field(d, "side_m", (int, float)))
    rows = _rows(d, ".#?")
    code = {"?": CellState.UNKNOWN, ".": CellState.FLAT, "#": CellState.COMPLEX}
    state = np.array([[code[ch] for ch in row] for row in rows], dtype=np.int8)
    return Knowledge(state, side)


def _waypoint_to_dict(w: Waypoint) -> Document:
    return {"id": w.id, "row": w.row, "col": w.col, "x": w.x, "y": w.y}


def _waypoint_from_dict(d: object, where: str) -> Waypoint:
    if not isinstance(d, dict):
        raise ReconInputError(f"field {where!r} must be an object")
    return Waypoint(
        _field(d, "id", str, f"{where}."),
        _field(d, "row", int, f"{where}."),
        _field(d, "col", int, f"{where}."),
        float(_field(d, "x", (int, float), f"{where}.")),
        float(_field(d, "y", (int, float), f"{where}.")),
    )


def instance_to_dict(instance: ReconInstance) -> Document:
    """A recon instance as a JSON-ready dict (distances are derived from x, y and the no-fly
    cells, and not stored)."""
    return {
        **header("instance"),
        "n": instance.n,
        "side_m": instance.side_m,
        "lam": instance.lam,
        "beta": instance.beta,
        "budget": instance.budget,
        "start": _waypoint_to_dict(instance.start),
        "waypoints": [
            {**_waypoint_to_dict(w), "covers": list(cov)}
            for w, cov in zip(instance.waypoints, instance.coverage, strict=True)
        ],
        "hypotheses": [
            {
                "id": h.id,
                "a": list(h.a),
                "b": list(h.b),
                "cells": [list(c) for c in h.cells],
                "status": h.status.value,
                "weight": h.weight,
            }
            for h in instance.hypotheses
        ],
        **({"no_fly": [list(c) for c in instance.no_fly]} if instance.no_fly else {}),
    }


def instance_from_dict(doc: object) -> ReconInstance:
    """The recon instance of a ``recon_opt.instance`` document."""
    d = check_header(doc, "instance")
    budget = d.get("budget")
    no_fly = d.get("no_fly", [])
    if not isinstance(no_fly, list):
        raise ReconInputError("field 'no_fly' must be a list of cells [row, col]")
    if budget is not None and (isinstance(budget, bool) or not isinstance(budget, int | float)):
        raise ReconInputError(f"field 'budget' must be a number or null, got {budget!r}")
    wps = _field(d, "waypoints", list)
    hyps = _field(d, "hypotheses", list)
    waypoints, coverage = [], []
    for i, w in enumerate(wps):
        where = f"waypoints[{i}]"
        waypoints.append(_waypoint_from_dict(w, where))
        covers = _field(w, "covers", list, f"{where}.")
        if not all(isinstance(k, int) and not isinstance(k, bool) for k in covers):
            raise ReconInputError(f"field '{where}.covers' must list integers")
        coverage.append(tuple(covers))
    hypotheses = []
    for k, h in enumerate(hyps):
        where = f"hypotheses[{k}]"
        if not isinstance(h, dict):
            raise ReconInputError(f"field {where!r} must be an object")
        status = _field(h, "status", str, f"{where}.")
        try:
            st = HypothesisStatus(status)
        except ValueError:
            raise ReconInputError(f"field '{where}.status' is not a status: {status!r}") from None
        cells = _field(h, "cells", list, f"{where}.")
        hypotheses.append(
            Hypothesis(
                _field(h, "id", int, f"{where}."),
                _cell(_field(h, "a", list, f"{where}."), f"{where}.a"),
                _cell(_field(h, "b", list, f"{where}."), f"{where}.b"),
                tuple(_cell(c, f"{where}.cells") for c in cells),
                st,
                float(_field(h, "weight", (int, float), f"{where}.")),
            )
        )
    return ReconInstance(
        start=_waypoint_from_dict(_field(d, "start", dict), "start"),
        waypoints=tuple(waypoints),
        hypotheses=tuple(hypotheses),
        coverage=tuple(coverage),
        lam=float(_field(d, "lam", (int, float))),
        n=_field(d, "n", int),
        side_m=float(_field(d, "side_m", (int, float))),
        budget=None if budget is None else float(budget),
        beta=float(_field(d, "beta", (int, float))),
        no_fly=tuple(_cell(c, "no_fly") for c in no_fly),
    )


def read_text(path: str | Path, what: str = "file") -> str:
    """A file's text, with a clear error naming it if it is missing or unreadable."""
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ReconInputError(f"{what} {str(p)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ReconInputError(f"{what} {str(p)!r} cannot be read: {exc}") from None


def read_document(path: str | Path) -> Document:
    """Read a JSON document, with a clear error if the file is unreadable or not JSON."""
    p = Path(path)
    text = read_text(p)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ReconInputError(
            f"file {str(p)!r} is not valid JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}"
        ) from None
    if not isinstance(doc, dict):
        raise ReconInputError(f"file {str(p)!r} must hold a JSON object")
    return doc


def write_document(doc: Document, path: str | Path, force: bool = False) -> Path:
    """Write a JSON document; an existing file is overwritten only with ``force``."""
    p = Path(path)
    if p.exists() and not force:
        raise ReconInputError(f"file {str(p)!r} exists; pass force=True (--force) to overwrite it")
    if p.is_dir():
        raise ReconInputError(f"{str(p)!r} is a directory, not a file")
    return write_text_atomically(p, json.dumps(doc, indent=1, allow_nan=False) + "\n")


def read_instance(path: str | Path) -> ReconInstance:
    """Read a ``recon_opt.instance`` JSON file."""
    return instance_from_dict(read_document(path))


def read_seabed(path: str | Path, side_m: float = DEFAULT_SIDE_M) -> Seabed:
    """Read a seabed: an ASCII map (``.`` flat, ``#`` complex) of an area ``side_m`` metres
    across (default 2000), or ``recon_opt.seabed`` JSON (which holds its side)."""
    p = Path(path)
    text = read_text(p, "map file")
    if text.lstrip().startswith("{"):
        return seabed_from_dict(read_document(p))
    try:
        return seabed_from_ascii(text, side_m)
    except ReconInputError as exc:
        raise ReconInputError(f"map file {str(p)!r}: {exc}") from None


def _finite_or_none(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else value


def result_to_dict(result: SolveResult, ids: bool = False) -> Document:
    """A solve result as a JSON-ready dict.

    ``path`` lists node indices (0-based, start and end included) or, with
    ``ids``, the node labels (waypoint ids of a recon instance); ``paths`` one such
    list per vehicle (one for a single vehicle; a team's ``path`` is its first
    vehicle's, ``length`` the total).  Infinite bounds and gaps are ``null``.
    """
    return {
        **header("result"),
        "status": result.status.value,
        "method": result.method,
        "objective_kind": result.objective_kind,
        "objective": _finite_or_none(result.objective),
        "mf_objective": _finite_or_none(result.mf_objective),
        "bound": _finite_or_none(result.bound),
        "gap": _finite_or_none(result.gap),
        "path": list(result.labels) if ids else list(result.path),
        "paths": [list(result.labels)] if ids else [list(p) for p in result.paths],
        "length": result.length,
        "runtime": result.runtime,
        "time_to_first": result.time_to_first,
        "time_to_best": result.time_to_best,
        "trace": [
            {"time": p.time, "value": p.value, "bound": _finite_or_none(p.bound)}
            for p in result.trace
        ],
        "stats": {
            k: v for k, v in result.stats.items() if isinstance(v, int | float | str | bool | dict)
        },
        "message": result.message,
    }


def mission_log_to_dict(log: MissionLog, replay: Document | None = None) -> Document:
    """A mission log as a JSON-ready dict (documented in ``docs/json.md``); ``replay`` is
    what flies it again (:func:`recon_opt.options.replay.spec_to_dict`)."""
    times = [r.planning_time_s for r in log.rounds]
    general: Document = {}
    if log.risk is not None:
        general = risk_to_dict(log.risk)
    return {
        **header("mission"),
        "method": log.method,
        "flown_phase1": log.flown_phase1,
        "n": log.n,
        "side_m": log.side_m,
        "sonar_range_m": log.sonar_range_m,
        "outcome": log.outcome.value,
        "distance_m": log.distance_m,
        "distance_by_phase_m": log.distance_by_phase(),
        "rounds": len(log.rounds),
        "replans": len(log.replans),
        "phase3_attempts": log.phase3_attempts,
        **_corridors(log),
        "planning_time_s": log.planning_time_s,
        "planning_time_per_round_s": times,
        "observed_fraction": log.observed_fraction,
        "wall_time_s": log.wall_time_s,
        "legs": _legs(log.legs),
        "round_log": _rounds(log.rounds),
        "replan_log": [
            {"round": p.round, "cause": p.cause, "cell": list(p.cell)} for p in log.replans
        ],
        **general,
        "replay": replay,
    }


def _corridors(log: MissionLog) -> Document:
    """The confirmed corridor and the shortest known one of a log."""
    return {
        "corridor": [list(c) for c in log.corridor],
        "corridor_cells": [list(c) for c in log.corridor_cells],
        "corridor_length_m": log.corridor_length_m,
        "known_corridor": [list(c) for c in log.known_corridor],
        "known_corridor_length_m": log.known_corridor_length_m,
    }


def _legs(legs: tuple[Leg, ...], starts: tuple[float, ...] = ()) -> list[Document]:
    """Legs as JSON objects, each with its start time ``start_s`` when ``starts`` are given."""
    out = []
    for k, leg in enumerate(legs):
        doc: Document = {
            "from": list(leg.start),
            "to": list(leg.end),
            "length_m": leg.length_m,
            "phase": leg.phase.value,
            "round": leg.round,
            "observed": [list(c) for c in leg.observed],
        }
        if starts:
            doc["start_s"] = starts[k]
        out.append(doc)
    return out


def _rounds(rounds: tuple[RoundRecord, ...]) -> list[Document]:
    return [
        {
            "round": r.round,
            "waypoints": r.waypoints,
            "hypotheses": r.hypotheses,
            "status": r.status.value,
            "objective": _finite_or_none(r.objective),
            "bound": r.bound,
            "gap": r.gap,
            "planning_time_s": r.planning_time_s,
            "plan": [list(c) for c in r.plan],
            "note": r.note,
        }
        for r in rounds
    ]


def fleet_log_to_dict(log: FleetLog, replay: Document | None = None) -> Document:
    """A fleet mission's log as a JSON-ready dict: a mission document (the fleet's outcome,
    total distance, rounds and replans) with ``makespan_s``, ``vehicles`` and ``rendezvous``
    (documented in ``docs/json.md``)."""
    first = log.vehicles[0]
    return {
        **header("mission"),
        "method": log.method,
        "n": first.n,
        "side_m": first.side_m,
        "sonar_range_m": min(v.sonar_range_m for v in log.vehicles),
        "outcome": log.outcome.value,
        "distance_m": log.distance_m,
        "makespan_s": log.makespan_s,
        "rounds": len(log.rounds),
        "replans": log.replans,
        "phase3_attempts": sum(v.phase3_attempts for v in log.vehicles),
        **_corridors(first),
        "planning_time_s": log.planning_time_s,
        "planning_time_per_round_s": [r.planning_time_s for r in log.rounds],
        "observed_fraction": log.observed_fraction,
        "wall_time_s": log.wall_time_s,
        **(risk_to_dict(log.risk) if log.risk is not None else {}),
        "vehicles": [
            {
                "name": a.name,
                "speed_mps": a.speed_mps,
                "endurance_m": a.endurance_m,
                "sonar_range_m": a.sonar_range_m,
                "distance_m": v.distance_m,
                "legs": len(v.legs),
                "replans": len(v.replans),
                "idle_s": idle,
                "distance_by_phase_m": v.distance_by_phase(),
                "leg_log": _legs(v.legs, starts),
                "round_log": _rounds(v.rounds),
            }
            for a, v, starts, idle in zip(
                log.assets, log.vehicles, log.leg_starts, log.idle_s, strict=True
            )
        ],
        "rendezvous": [
            {
                "time_s": s.time_s,
                "place": list(s.place),
                "places": [list(c) for c in s.where],
                "window": list(s.window),
                "who": list(s.who),
                "exchanged": s.exchanged,
            }
            for s in log.surfacings
        ],
        "messages": log.message_fates,
        "lead_alone": log.lead_alone,
        "message_log": [
            {
                "time_s": m.time_s,
                "sender": m.sender,
                "receiver": m.receiver,
                "cell": list(m.cell),
                "fate": m.fate,
            }
            for m in log.messages
        ],
        "round_log": _rounds(log.rounds),
        "replay": replay,
    }


def log_to_dict(log: MissionLog | FleetLog, replay: Document | None = None) -> Document:
    """A mission's or a fleet mission's log as a JSON-ready dict."""
    if isinstance(log, FleetLog):
        return fleet_log_to_dict(log, replay)
    return mission_log_to_dict(log, replay)
