"""One task of a study, as a worker runs it: a mission, or a solve, turned into a row.

A task is the command line that runs it; the worker parses it with the command line's
options (:mod:`recon_opt.studies.argv`), so a study's option means exactly what the command's
option means.  A task never raises: its row carries the error instead.
"""

from __future__ import annotations

import argparse
import math
import os
import socket
import statistics
import time
import traceback
from typing import TYPE_CHECKING, Any

from recon_opt.models.fleet import DEFAULT_SPEED_MPS
from recon_opt.studies.argv import parse, round_settings, split_round
from recon_opt.studies.provenance import code_version
from recon_opt.studies.spec import Task

if TYPE_CHECKING:
    from recon_opt.options.replay import MissionSpec

__all__ = ["run_task"]

MISSION_FIELDS = (
    "outcome",
    "distance_m",
    "rounds",
    "replans",
    "phase3_attempts",
    "planning_time_s",
    "observed_fraction",
    "corridor_length_m",
    "method",
    "wall_time_s",
)
SOLVE_FIELDS = ("status", "objective", "bound", "gap", "runtime", "time_to_first", "time_to_best")


def _mission_row(args: argparse.Namespace) -> dict[str, Any]:
    from recon_opt.formats.documents import log_to_dict
    from recon_opt.mission.certify import certify
    from recon_opt.options.mission import spec_of
    from recon_opt.options.replay import fly
    from recon_opt.world.corridors import flat_corridor_exists

    spec = spec_of(args)
    log = fly(spec)
    doc = log_to_dict(log)
    if spec.truth is not None:
        return _general_row(spec, doc)
    times = [r.planning_time_s for r in log.rounds]
    meetings = doc.get("rendezvous", [])
    certified = certify(spec.seabed, spec.sonar_range_m, spec.flown_phase1)
    oracle_m = _baseline_m(spec, "oracle")
    return {
        **{k: doc[k] for k in MISSION_FIELDS},
        # one vehicle flies without stopping, at the fleet's default speed
        "makespan_s": doc.get("makespan_s", doc["distance_m"] / DEFAULT_SPEED_MPS),
        "fleet_size": len(doc.get("vehicles", [None])),
        "rendezvous": len(meetings),
        "exchanges_lost": sum(not m["exchanged"] for m in meetings),
        "corridor_exists": flat_corridor_exists(spec.seabed),
        "oracle_distance_m": oracle_m,
        # SPEC §7's oracle, the lawnmower first whatever the mission's phase 1
        "lawnmower_oracle_distance_m": oracle_m
        if spec.flown_phase1 == "lawnmower"
        else _baseline_m(spec, "oracle", "lawnmower"),
        "full_distance_m": _baseline_m(spec, "full"),
        # the certifying oracle: the lawnmower and a route that observes a certificate, and
        # the lawnmower and a lower bound on any such route
        "certified_distance_m": certified.distance_m,
        "certified_bound_m": certified.bound_distance_m,
        "planning_median_s": statistics.median(times) if times else 0.0,
        "flown_phase1": doc.get("flown_phase1"),
    }


GENERAL_FIELDS = ("risk", "mines_detected", "missed_mines", "contacts")


def _general_row(spec: MissionSpec, doc: dict[str, Any]) -> dict[str, Any]:
    """A general-world mission's row: the mission's fields, its risk account, what the truth
    says, and the general baselines flown on the same seabed with the same sensing."""
    from recon_opt.mission.general_baselines import run_general_baseline

    account = doc["risk_account"]
    times = doc["planning_time_per_round_s"]
    truth, sensing, seed = spec.truth, spec.sensing, spec.config.seed if spec.config else spec.seed
    if truth is None or sensing is None:
        raise ValueError("a general row needs the mission's truth and sensing")
    baselines: dict[str, Any] = {}
    for kind in ("full", "seebyte", "oracle"):
        log = run_general_baseline(
            truth, sensing, kind, spec.endurance_m, spec.sonar_range_m, seed, spec.flown_phase1
        )
        baselines[f"{kind}_distance_m"] = log.distance_m
        baselines[f"{kind}_outcome"] = log.outcome.value
        baselines[f"{kind}_risk"] = log.risk.risk if log.risk is not None else None
    lawnmower = baselines["oracle_distance_m"]
    if spec.flown_phase1 != "lawnmower":
        args = (truth, sensing, "oracle", spec.endurance_m, spec.sonar_range_m, seed, "lawnmower")
        lawnmower = run_general_baseline(*args).distance_m
    return {
        **{k: doc[k] for k in MISSION_FIELDS + GENERAL_FIELDS},
        "corridor_cells": len(doc["corridor_cells"]),
        "safest_risk": account["safest_risk"],
        "best_case_risk": account["best_case_risk"],
        "passes": account["passes"],
        "clear_level": account["clear_level"],
        "true_mines": int(truth.mines.sum()),
        "makespan_s": doc.get("makespan_s", doc["distance_m"] / DEFAULT_SPEED_MPS),
        "fleet_size": len(doc.get("vehicles", [None])),
        "rendezvous": len(doc.get("rendezvous", [])),
        "planning_median_s": statistics.median(times) if times else 0.0,
        "flown_phase1": doc.get("flown_phase1"),
        **baselines,
        # SPEC §7's oracle, the lawnmower first whatever the mission's phase 1
        "lawnmower_oracle_distance_m": lawnmower,
    }


def _baseline_m(spec: MissionSpec, kind: str, phase1: str | None = None) -> float:
    """The distance the baseline ``kind`` flies on the seabed of ``spec`` with its sonar, after
    ``phase1`` (default the mission's)."""
    from recon_opt.mission.baselines import run_baseline

    first = spec.flown_phase1 if phase1 is None else phase1
    return run_baseline(spec.seabed, kind, spec.endurance_m, spec.sonar_range_m, first).distance_m


def _solve_row(problem: Any, args: argparse.Namespace) -> dict[str, Any]:
    from recon_opt.options.solve import solve_as_asked

    r = solve_as_asked(problem, args)
    row = {k: getattr(r, k) for k in SOLVE_FIELDS}
    row["status"] = r.status.value
    row["nodes"] = r.stats.get("nodes")
    row["objective_kind"] = r.objective_kind
    return {
        k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in row.items()
    }


def _run(task: Task) -> dict[str, Any]:
    argv = list(task.argv)
    if task.kind == "mission":
        return _mission_row(parse(argv))
    if task.kind == "round":
        from recon_opt.mission.loop import run_phase1
        from recon_opt.options.arguments import sonar_range_of
        from recon_opt.options.seabed import make_seabed

        survey, solve = split_round(argv)
        args = parse(survey)
        seabed = make_seabed(args)
        sonar = sonar_range_of(args, seabed.side_m)
        instance = run_phase1(seabed, args.lam, args.beta, sonar, args.anchor_spacing).instance
        return _solve_row(instance, round_settings(solve))
    from recon_opt.options.solve import problem_of

    args = parse(argv)
    return _solve_row(problem_of(args), args)


def run_task(task: Task) -> dict[str, Any]:
    """Run ``task`` and return its row: key, kind, every option, the summary fields, the
    worker, the code that ran (:func:`~recon_opt.studies.provenance.code_version`), the wall
    time, and ``error`` (None, or what went wrong)."""
    began = time.perf_counter()
    row: dict[str, Any] = {"key": task.key, "kind": task.kind, **dict(task.options)}
    try:
        row.update(_run(task))
        row["error"] = None
    except Exception as exc:  # a task that raises is a row with its error, not a lost study
        row["error"] = f"{type(exc).__name__}: {exc}"
        row["traceback"] = traceback.format_exc(limit=8)
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    row["code"] = code_version()
    row["wall_s"] = time.perf_counter() - began
    return row
