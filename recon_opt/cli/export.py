"""``recon-opt export`` and ``recon-opt check``: PDDL of a recon round, and the own checker."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from recon_opt.cli.shared import INTERRUPTED_EXIT, dumps
from recon_opt.models import ReconInputError
from recon_opt.options.arguments import (
    backend_arg,
    fleet_args,
    general_args,
    iterations_arg,
    method_arg,
    objective_arg,
    seabed_args,
    sonar_arg,
    time_limit_arg,
)
from recon_opt.options.solve import solve_as_asked

__all__ = ["add_check_parser", "add_export_parser"]


def add_export_parser(sub: Any) -> None:
    from recon_opt.models.fleet import DEFAULT_RENDEZVOUS_EVERY_S, DEFAULT_WINDOW_S
    from recon_opt.pddl.export import DOMAINS
    from recon_opt.solver.temporal_lp import DEFAULT_EPSILON

    export = sub.add_parser(
        "export",
        help="write PDDL domain, problem and plan of a recon round, and check them",
        description="Solve a recon instance (or take a plan), write domain.pddl, problem.pddl "
        "and plan.pddl, check them with the own PDDL checker and print the VAL command. "
        "Without an instance file, the seabed options make one: seabed to PDDL in one command.",
    )
    export.add_argument(
        "instance",
        type=Path,
        nargs="?",
        help="a recon instance (JSON from 'survey --out'); without it, the first round after "
        "the lawnmower on the seabed the seabed options describe",
    )
    seabed_args(export)
    general_args(export)
    sonar_arg(export)
    export.add_argument("--out", type=Path, required=True, help="directory for the three files")
    export.add_argument(
        "--domain",
        choices=DOMAINS,
        default="coverage",
        help="recon (the paper's Figure 8), coverage (exact metric; default), coverage-numeric",
    )
    method_arg(export, "the round's plan")
    backend_arg(export)
    time_limit_arg(export, "seconds")
    iterations_arg(export)
    objective_arg(export)
    export.add_argument(
        "--epsilon",
        type=float,
        default=DEFAULT_EPSILON,
        help=f"separation (default {DEFAULT_EPSILON:g})",
    )
    export.add_argument(
        "--planner-goal",
        action="store_true",
        help="add a finish action and a (done) goal (POPF-family planners need a goal to reach)",
    )
    export.add_argument("--plan", type=Path, help="a solve result JSON whose 'path' to export")
    every, length = DEFAULT_RENDEZVOUS_EVERY_S, DEFAULT_WINDOW_S
    fleet_args(
        export,
        "K > 1: the round of K AUVs that leave its start and surface there together in a "
        "window (timed initial literals); default 1",
        "seconds until the window opens",
        (every, length),
        (f"{every:g}", f"{length:g}"),
    )
    export.add_argument("--force", action="store_true", help="overwrite existing files")
    export.set_defaults(func=run_export)


def add_check_parser(sub: Any) -> None:
    from recon_opt.solver.temporal_lp import DEFAULT_EPSILON

    check = sub.add_parser(
        "check",
        help="check a PDDL temporal plan (exit 0 valid, 1 invalid, 2 unreadable)",
        description="Simulate a plan's happenings against a domain and problem with VAL's rules.",
    )
    check.add_argument("domain", type=Path)
    check.add_argument("problem", type=Path)
    check.add_argument("plan", type=Path)
    check.add_argument(
        "--epsilon",
        type=float,
        default=DEFAULT_EPSILON,
        help=f"as Validate -t (default {DEFAULT_EPSILON:g})",
    )
    check.add_argument("--json", action="store_true", help="print one JSON object")
    check.set_defaults(func=run_check)


def _path(args: argparse.Namespace, instance: Any) -> list[int] | None:
    """The path to export: from ``--plan``, or solved (None once interrupted)."""
    from recon_opt.formats.documents import read_document

    if args.plan is not None:
        doc = read_document(args.plan)
        ids = doc.get("path")
        if not isinstance(ids, list) or not all(isinstance(i, str) for i in ids):
            raise ReconInputError(f"{str(args.plan)!r}: field 'path' must list waypoint ids")
        return [instance.node_index(i) for i in ids]
    result = solve_as_asked(instance, args)
    print(f"plan        {len(result.path) - 1} legs from {args.method} ({result.status.value})")
    return None if args.stop.is_set() else list(result.path)


def run_export(args: argparse.Namespace) -> int:
    from recon_opt.formats.documents import read_instance
    from recon_opt.formats.outputs import check_directory
    from recon_opt.options.survey import phase1_of
    from recon_opt.pddl.export import expected_metric, write_export

    if not (args.epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {args.epsilon}")
    check_directory(args.out, args.force, ("domain.pddl", "problem.pddl", "plan.pddl"), "--out")
    _check_fleet_args(args)
    if args.instance is not None:
        if args.sonar_range is not None:
            raise ReconInputError(
                "--sonar-range shapes the round the seabed options make: an instance file's "
                "waypoints already say what they cover"
            )
        instance = read_instance(args.instance)
    else:
        from recon_opt.world.hypotheses import DEFAULT_BETA, DEFAULT_LAMBDA

        instance = phase1_of(args, DEFAULT_LAMBDA, DEFAULT_BETA, None).instance
    if args.vehicles > 1:
        return _export_fleet(args, instance)
    path = _path(args, instance)
    if path is None:
        print("interrupted: nothing written", file=sys.stderr)
        return INTERRUPTED_EXIT
    kind = args.domain
    files = write_export(args.out, instance, path, kind, args.epsilon, args.planner_goal, True)
    return _report(files, expected_metric(instance, path, kind), args.epsilon)


def _check_fleet_args(args: argparse.Namespace) -> None:
    """A fleet export's options, before any work."""
    from recon_opt.fleet.flight import FleetConfig

    if args.vehicles < 1:
        raise ReconInputError(f"--vehicles must be at least 1, got {args.vehicles}")
    if args.vehicles == 1:
        return
    from recon_opt.pddl.fleet import fleet_kind

    for given, option in (
        (args.plan is not None, "--plan"),
        (args.planner_goal, "--planner-goal"),
        (args.objective != "coverage", "--objective"),
    ):
        if given:
            raise ReconInputError(
                f"{option} is for one vehicle: a fleet exports its team round, surfacing in "
                "its window (--domain coverage or recon)"
            )
    fleet_kind(args.domain)
    FleetConfig.identical(
        args.vehicles, rendezvous_every_s=args.rendezvous_every, window_s=args.window
    )


def _export_fleet(args: argparse.Namespace, instance: Any) -> int:
    """Plan the round for ``--vehicles`` AUVs back to its start by the window's close, write
    the fleet's files, check them and print the metric beside our own evaluation."""
    from recon_opt.models.fleet import DEFAULT_SPEED_MPS
    from recon_opt.pddl.fleet import write_fleet_export

    window = (args.rendezvous_every, args.rendezvous_every + args.window)
    vehicles = [(f"auv{k + 1}", DEFAULT_SPEED_MPS) for k in range(args.vehicles)]
    plan = _fleet_plan(args, instance, vehicles, window)
    if plan is None:
        print("interrupted: nothing written", file=sys.stderr)
        return INTERRUPTED_EXIT
    paths, how = plan
    legs = ", ".join(f"{v} {len(p) - 1}" for (v, _), p in zip(vehicles, paths, strict=True))
    print(f"plan        legs per vehicle: {legs} from {how}")
    files, metric = write_fleet_export(
        args.out, instance, paths, vehicles, window, args.epsilon, args.domain
    )
    return _report(files, metric, args.epsilon)


def _fleet_plan(
    args: argparse.Namespace,
    instance: Any,
    vehicles: list[tuple[str, float]],
    window: tuple[float, float],
) -> tuple[list[tuple[int, ...]], str] | None:
    """The fleet's paths and where they came from, or None if stopped: the team round on
    the coverage objective; for the paper's domain (``--domain recon``), whose mf rewards
    the team search does not value, the better on that metric of it and of the best mf
    tour of one vehicle (the others surfacing at the start), each given half the time."""
    from recon_opt.fleet.rendezvous import rendezvous_problem
    from recon_opt.pddl.export import DomainKind
    from recon_opt.pddl.fleet import SURFACE_DURATION, fleet_metric

    speed = vehicles[0][1]
    budget = speed * (window[1] - SURFACE_DURATION - 1.0)
    names = [v for v, _ in vehicles]
    mf = DomainKind.of(args.domain) is DomainKind.RECON
    share = argparse.Namespace(**{**vars(args), "time_limit": args.time_limit / 2}) if mf else args
    team, _ = rendezvous_problem(instance, instance.start.cell, [budget] * len(names), names)
    result = solve_as_asked(team, share)
    if args.stop.is_set():
        return None
    plans = [([tuple(p) for p in result.paths], f"{args.method} ({result.status.value})")]
    if mf:
        alone, _ = rendezvous_problem(instance, instance.start.cell, [budget], names[:1])
        tour = solve_as_asked(alone, argparse.Namespace(**{**vars(share), "objective": "mf"}))
        if args.stop.is_set():
            return None
        paths = [tuple(tour.path), *[(0,)] * (len(names) - 1)]
        plans.append((paths, f"{args.method} on mf, one vehicle ({tour.status.value})"))
    if len(plans) == 1:
        return plans[0]
    worth = [
        fleet_metric(instance, p, vehicles, window, args.epsilon, args.domain) for p, _ in plans
    ]
    return plans[worth.index(max(worth))]


def _report(files: dict[str, Path], want: float, epsilon: float) -> int:
    """Check the written files with the own checker, print the verdict, the metric beside
    our own evaluation ``want`` and the VAL line; 0 if valid, else 1."""
    from recon_opt.pddl.check import check_files

    verdict = check_files(files["domain"], files["problem"], files["plan"], epsilon)
    print(f"written     {files['domain']}, {files['problem']}, {files['plan']}")
    print(f"check       {verdict.summary()}")
    print(f"metric      {verdict.metric} (our evaluation: {want:.9f})")
    triple = f"{files['domain']} {files['problem']} {files['plan']}"
    print(f"VAL         Validate -t {epsilon:g} {triple}")
    return 0 if verdict.valid else 1


def run_check(args: argparse.Namespace) -> int:
    from recon_opt.pddl.check import check_files

    if not (args.epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {args.epsilon}")
    verdict = check_files(args.domain, args.problem, args.plan, args.epsilon)
    if args.json:
        keys = ("valid", "metric", "error", "time", "action")
        print(dumps({k: getattr(verdict, k) for k in keys}))
    else:
        print(verdict.summary())
    return 0 if verdict.valid else 1
