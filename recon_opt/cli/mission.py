"""``recon-opt mission``: fly a mission (or a baseline, or a logged mission again) and report it."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from recon_opt.cli.shared import (
    INTERRUPTED_EXIT,
    dumps,
    figure_arg,
    fleet_args,
    make_seabed,
    objective_arg,
    reward_args,
    save_map,
    save_map_arg,
    seabed_args,
    seabed_source,
    time_limit_arg,
    use_agg,
)
from recon_opt.models import ReconInputError

__all__ = ["JSON_KEYS", "add_parser", "spec_of"]

JSON_KEYS = (
    "outcome",
    "distance_m",
    "rounds",
    "replans",
    "corridor",
    "planning_time_s",
    "observed_fraction",
    "corridor_length_m",
    "method",
    "wall_time_s",
)
"""The keys of ``mission --json`` (a public contract), from the log's document."""
FLEET_JSON_KEYS = ("makespan_s", "vehicles", "rendezvous")
"""The keys ``mission --json`` adds for a fleet (a public contract)."""

_FLIGHT_OPTIONS = (
    "seed",
    "n",
    "flat",
    "corr",
    "map",
    "side",
    "planner",
    "baseline",
    "time_limit",
    "iterations",
    "endurance",
    "gap",
    "confidence",
    "horizon",
    "replan",
    "phase3_order",
    "barrier_check",
    "barrier_first",
    "lam",
    "beta",
    "planner_seed",
    "threads",
    "objective",
    "vehicles",
    "fleet",
    "rendezvous_every",
    "window",
    "comms_loss",
    "never_surface",
)
"""The options that say what to fly: a replay takes them all from its log."""


def add_parser(sub: Any) -> None:
    from recon_opt.mission import loop as m
    from recon_opt.mission.baselines import BASELINES
    from recon_opt.mission.confirmation import PHASE3_ORDERS
    from recon_opt.models.fleet import DEFAULT_ENDURANCE_M
    from recon_opt.world.barrier import BARRIER_ODDS

    p = sub.add_parser(
        "mission",
        help="the main job: fly a whole reconnaissance mission on a simulated seabed",
        description="Fly the three-phase mission (lawnmower; plan, execute, replan; confirm the "
        "corridor) over a simulated seabed, audit it against the truth and report it.",
    )
    seabed_args(p)
    p.add_argument("--planner", choices=m.PLANNERS, help="the phase-2 planner (default auto)")
    p.add_argument("--baseline", choices=BASELINES, help="fly a baseline instead of a planner")
    time_limit_arg(p, "planning seconds per round")
    p.add_argument(
        "--iterations",
        type=int,
        default=m.DEFAULT_ROUND_ITERATIONS,
        help="perturbations of the search per round at most: missions repeat exactly on any "
        f"machine unless a round reaches its time limit (default {m.DEFAULT_ROUND_ITERATIONS})",
    )
    p.add_argument(
        "--endurance",
        type=float,
        default=DEFAULT_ENDURANCE_M,
        help=f"endurance in metres (default {DEFAULT_ENDURANCE_M:g})",
    )
    p.add_argument(
        "--gap",
        type=float,
        default=m.DEFAULT_ROUND_GAP,
        help="accept a round's plan once within this relative gap "
        f"(default {m.DEFAULT_ROUND_GAP:g})",
    )
    p.add_argument(
        "--confidence",
        type=float,
        default=m.DEFAULT_CONFIDENCE,
        help="known-flat fraction of a candidate corridor that starts phase 3 "
        f"(default {m.DEFAULT_CONFIDENCE:g})",
    )
    p.add_argument(
        "--horizon",
        type=float,
        help="a receding horizon: each round's plan at most this many metres (default none)",
    )
    p.add_argument(
        "--replan",
        choices=m.REPLAN_RULES,
        default="always",
        help="after a waypoint is found flat, fly the next round's plan always (default), or "
        "only when it is better than the rest of the last plan by more than --gap",
    )
    p.add_argument(
        "--phase3-order",
        choices=PHASE3_ORDERS,
        default=m.MissionConfig().phase3_order,
        help="the order phase 3 flies a candidate corridor in: from its nearer end, from the "
        "end whose attempt is shorter in expectation (default), or its unknown cells first, "
        "least likely flat first",
    )
    p.add_argument(
        "--barrier-check",
        action=argparse.BooleanOptionalAction,
        default=m.MissionConfig().barrier_check,
        help=f"before a round, check the smallest open barrier when it is {BARRIER_ODDS:g} "
        "times likelier than the candidate corridor (SPEC §6; on by default; "
        "--no-barrier-check flies the paper's literal loop)",
    )
    p.add_argument(
        "--barrier-first",
        action=argparse.BooleanOptionalAction,
        default=m.MissionConfig().barrier_first,
        help="with the barrier check, weigh the barrier first: check a likelier barrier even "
        "when the candidate corridor is confident enough for phase 3 (default on)",
    )
    reward_args(p)
    objective_arg(p)
    p.add_argument(
        "--planner-seed", type=int, help="seed of the planner's search (default: --seed)"
    )
    p.add_argument("--threads", type=int, default=1, help="HiGHS threads (default 1)")
    _fleet_args(p)
    p.add_argument(
        "--replay",
        type=Path,
        help="fly the mission of a log (--log) again: the same seabed and settings; exit 1 "
        "if the outcome, distance or corridor differ",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--log", type=Path, help="write the whole mission log as JSON ('-': stdout)")
    p.add_argument("--figure", type=Path, help="write the mission figure (.png, .svg or .pdf)")
    p.add_argument("--frames", type=Path, help="write one PNG per round and a GIF here")
    save_map_arg(p)
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=run, flight_defaults={o: p.get_default(o) for o in _FLIGHT_OPTIONS})


def _fleet_args(p: argparse.ArgumentParser) -> None:
    from recon_opt.models.fleet import DEFAULT_RENDEZVOUS_EVERY_S

    g = fleet_args(
        p,
        "fly K identical AUVs as a fleet (default 1: one vehicle, no rendezvous)",
        "seconds between surfacing windows",
        (None, None),
        (f"{DEFAULT_RENDEZVOUS_EVERY_S:g} per vehicle beyond the first", "a sixth of the period"),
    )
    g.add_argument(
        "--fleet",
        type=Path,
        help="a fleet file (TOML): per [[vehicle]] a name, speed, endurance and start",
    )
    g.add_argument(
        "--comms-loss",
        type=float,
        default=0.0,
        help="chance that a surfacing exchange fails, seeded by --planner-seed (default 0)",
    )
    g.add_argument(
        "--never-surface",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="the baseline: vehicles that never surface together, each flying a mission of its "
        "own from its lawnmower piece; the first to decide ends the fleet",
    )


_FLEET_ONLY = (
    ("--rendezvous-every", "rendezvous_every", None),
    ("--window", "window", None),
    ("--comms-loss", "comms_loss", 0.0),
    ("--never-surface", "never_surface", False),
)
"""The options only a fleet takes: flag, name and default."""


def _given(args: argparse.Namespace, options: tuple[tuple[str, str, Any], ...]) -> list[str]:
    """The flags of ``options`` given other than their defaults."""
    return [flag for flag, name, default in options if getattr(args, name) != default]


def _fleet_of(args: argparse.Namespace) -> Any:
    """The fleet the arguments ask for, or None for one vehicle."""
    from recon_opt.fleet.file import read_fleet
    from recon_opt.fleet.flight import FleetConfig

    if args.fleet is not None and args.vehicles != 1:
        raise ReconInputError("--vehicles and --fleet exclude each other: the file lists them")
    if args.vehicles < 1:
        raise ReconInputError(f"--vehicles must be at least 1, got {args.vehicles}")
    if args.fleet is None and args.vehicles == 1:
        if given := _given(args, _FLEET_ONLY):
            raise ReconInputError(f"{given[0]} needs a fleet: --vehicles K (K > 1) or --fleet")
        return None
    if args.baseline is not None:
        raise ReconInputError("--baseline flies one vehicle: it cannot be given with a fleet")
    if args.never_surface and (given := _given(args, _FLEET_ONLY[:3])):
        raise ReconInputError(f"--never-surface has no rendezvous: {given[0]} cannot be given")
    settings = {
        "rendezvous_every_s": args.rendezvous_every,
        "window_s": args.window,
        "comms_loss": args.comms_loss,
        "surfacing": not args.never_surface,
    }
    if args.fleet is not None:
        if args.endurance != args.flight_defaults["endurance"]:
            raise ReconInputError("--endurance is per vehicle in the fleet file, not on --fleet")
        return FleetConfig(read_fleet(args.fleet), **settings)
    return FleetConfig.identical(args.vehicles, args.endurance, **settings)


def _check_outputs(args: argparse.Namespace) -> None:
    from recon_opt.formats.extras import require
    from recon_opt.formats.outputs import check_directory, check_file

    if args.json and args.log is not None and str(args.log) == "-":
        raise ReconInputError("--log - and --json both write to standard output: choose one")
    if args.frames is not None:
        require("figures")
    check_file(args.log, args.force, "--log")
    check_file(args.save_map, args.force, "--save-map")
    figure_arg(args)
    check_directory(
        args.frames, args.force, ("round_*.png", "step_*.png", "mission.gif"), "--frames"
    )


def spec_of(args: argparse.Namespace) -> Any:
    """What to fly: the arguments' mission, or a log's with ``--replay``."""
    from recon_opt.formats.documents import read_document
    from recon_opt.mission.loop import MissionConfig
    from recon_opt.options.replay import MissionSpec, spec_from_dict

    if args.replay is not None:
        given = [o for o, d in args.flight_defaults.items() if getattr(args, o) != d]
        if given:
            option = "--" + given[0].replace("_", "-")
            raise ReconInputError(f"--replay flies the logged mission: {option} cannot be given")
        args.recorded = read_document(args.replay)
        return spec_from_dict(args.recorded)
    if args.baseline is not None and args.planner is not None:
        raise ReconInputError("--planner and --baseline exclude each other: baselines do not plan")
    if args.endurance <= 0:
        raise ReconInputError(f"endurance must be a positive distance, got {args.endurance}")
    fleet = _fleet_of(args)
    seabed, source = make_seabed(args), seabed_source(args)
    if args.baseline is not None:
        baseline, endurance = args.baseline, args.endurance
        return MissionSpec(seabed, baseline=baseline, endurance_m=endurance, source=source)
    config = MissionConfig(
        planner=args.planner or "auto",
        time_limit=args.time_limit,
        iterations=args.iterations,
        endurance_m=args.endurance,
        lam=args.lam,
        beta=args.beta,
        confidence=args.confidence,
        seed=args.seed if args.planner_seed is None else args.planner_seed,
        threads=args.threads,
        gap_tolerance=args.gap,
        barrier_check=args.barrier_check,
        barrier_first=args.barrier_first,
        objective=args.objective,
        horizon_m=args.horizon,
        replan=args.replan,
        phase3_order=args.phase3_order,
    )
    return MissionSpec(seabed, config, source=source, fleet=fleet)


def _round_line(record: Any) -> str:
    """One progress line of a mission round."""
    from recon_opt.models import RoundStatus

    if record.status is RoundStatus.BARRIER:
        return f"round {record.round:3d}: {record.note}"
    gap = "" if record.gap is None else f", gap {record.gap:.1%}"
    return (
        f"round {record.round:3d}: {record.waypoints:4d} waypoints, {record.hypotheses:4d} "
        f"hypotheses → {len(record.plan) - 1} legs planned ({record.status.value}{gap}, "
        f"{record.planning_time_s:.2f} s)" + (f" {record.note}" if record.note else "")
    )


def run(args: argparse.Namespace) -> int:
    from recon_opt.formats.documents import log_to_dict, write_document
    from recon_opt.mission.baselines import run_baseline
    from recon_opt.mission.summaries import fleet_summary, mission_summary
    from recon_opt.models.fleet import FleetLog
    from recon_opt.options.replay import differences, fly, spec_to_dict

    began = time.perf_counter()
    _check_outputs(args)
    spec = spec_of(args)
    say = (lambda text: None) if args.json else print
    progress = None if args.json else (lambda r: print(_round_line(r), file=sys.stderr))
    log = fly(spec, on_round=progress, stop=args.stop)
    oracle = run_baseline(spec.seabed, "oracle", spec.endurance_m)
    doc = log_to_dict(log, spec_to_dict(spec))
    is_fleet = isinstance(log, FleetLog)
    changed = differences(log, args.recorded) if args.replay is not None else []
    if args.json:
        extra = {"oracle_distance_m": oracle.distance_m}
        if args.replay is not None:
            extra["replay_matches"] = not changed
        keys = JSON_KEYS + (FLEET_JSON_KEYS if is_fleet else ())
        fields = {k: doc[k] for k in keys}
        if is_fleet:
            fields["vehicles"] = [
                {k: v[k] for k in ("name", "distance_m", "legs", "replans")}
                for v in doc["vehicles"]
            ]
        print(dumps({**fields, **extra}))
    elif isinstance(log, FleetLog):
        print(fleet_summary(log, oracle))
        print()
    else:
        print(mission_summary(log, oracle))
        print()
    if args.replay is not None:
        same = "the same outcome, distance and corridor"
        verdict = f"{same} as {args.replay}" if not changed else f"differs: {', '.join(changed)}"
        say(f"replay      {verdict}")
    save_map(args, spec.seabed, say)
    if args.log is not None and str(args.log) == "-":
        print(dumps(doc))
    elif args.log is not None:
        write_document(doc, args.log, force=True)
        say(f"log         written to {args.log}")
    if not args.stop.is_set():
        _draw(args, log, spec.seabed, say)
    if args.figure is not None or args.frames is not None:
        say(f"wall time   {time.perf_counter() - began:.1f} s with the figures")
    if args.stop.is_set():
        return INTERRUPTED_EXIT
    return 1 if changed else 0


def _draw(args: argparse.Namespace, log: Any, seabed: Any, say: Any) -> None:
    """The figure and the frames the arguments ask for (none once the stop flag is set)."""
    if args.figure is None and args.frames is None:
        return
    use_agg()
    from recon_opt.mission.summaries import final_knowledge
    from recon_opt.models.fleet import FleetLog
    from recon_opt.report.figures import mission_figure, mission_frames, save_figure
    from recon_opt.report.fleet_figures import fleet_figure, fleet_frames

    fleet = isinstance(log, FleetLog)
    if args.figure is not None:
        if fleet:
            figure = fleet_figure(log, seabed)
        else:
            figure = mission_figure(log, seabed, final_knowledge(log, seabed))
        say(f"figure      written to {save_figure(figure, args.figure)}")
    if args.frames is not None and not args.stop.is_set():

        def drawn(k: int, total: int) -> None:
            if not args.json:
                print(f"\rframes      {k} of {total} drawn", end="", file=sys.stderr, flush=True)

        draw_frames = fleet_frames if fleet else mission_frames
        frames = draw_frames(log, seabed, args.frames, args.stop.is_set, drawn)
        if not args.json:
            print(file=sys.stderr)
        if frames is None:
            say(f"frames      not written to {args.frames} (interrupted)")
        elif frames:
            say(f"frames      {len(frames) - 1} PNGs and {frames[-1].name} in {args.frames}")
