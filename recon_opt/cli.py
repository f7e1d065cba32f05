"""The ``recon-opt`` command line: argparse subcommands, no logic of its own."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from recon_opt import __version__
from recon_opt.models import OrienteeringProblem, ReconInputError, ReconInstance, Seabed

__all__ = ["main"]


def _seabed_args(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("seabed")
    g.add_argument("--seed", type=int, default=0, help="random seed of the seabed (default 0)")
    g.add_argument("--n", type=int, default=20, help="cells along each side (default 20)")
    g.add_argument("--flat", type=float, default=0.5, help="flat fraction in [0, 1] (default 0.5)")
    g.add_argument(
        "--corr", type=float, default=2.0, help="correlation length in cells, >= 0 (default 2)"
    )
    g.add_argument(
        "--map",
        type=Path,
        help="ASCII map ('.' flat, '#' complex) or seabed JSON; overrides the generator",
    )
    g.add_argument(
        "--side", type=float, default=2000.0, help="side of the area in metres (default 2000)"
    )


def _lam_arg(p: argparse.ArgumentParser) -> None:
    from recon_opt.hypotheses import DEFAULT_LAMBDA

    p.add_argument(
        "--lam",
        type=float,
        default=DEFAULT_LAMBDA,
        help=f"λ, metres per unit of hypothesis weight (default {DEFAULT_LAMBDA:g})",
    )


def _reward_args(p: argparse.ArgumentParser) -> None:
    from recon_opt.hypotheses import DEFAULT_BETA

    _lam_arg(p)
    p.add_argument(
        "--beta",
        type=float,
        default=DEFAULT_BETA,
        help=f"β of the weights (default {DEFAULT_BETA:g})",
    )


def _seabed(args: argparse.Namespace) -> Seabed:
    from recon_opt.io import read_seabed
    from recon_opt.seabed import random_seabed

    if args.map is not None:
        return read_seabed(args.map)
    return random_seabed(args.n, args.flat, args.corr, args.seed, args.side)


def _check_output(path: Path | None, force: bool, figure: bool = False) -> None:
    """Refuse to overwrite a file unless asked; a PNG this program wrote may be refreshed."""
    if path is None:
        return
    if path.is_dir():
        raise ReconInputError(f"{str(path)!r} is a directory, not a file")
    if not path.exists() or force:
        return
    if figure:
        from recon_opt.plotting import is_own_figure

        if is_own_figure(path):
            return
    raise ReconInputError(f"{str(path)!r} exists; pass --force to overwrite it")


def _cmd_survey(args: argparse.Namespace) -> int:
    from recon_opt.io import instance_to_dict, write_document
    from recon_opt.mission import run_phase1

    _check_output(args.out, args.force)
    _check_output(args.figure, args.force, figure=True)
    result = run_phase1(_seabed(args), lam=args.lam, beta=args.beta)
    print(result.summary())
    if args.out is not None:
        write_document(instance_to_dict(result.instance), args.out, force=True)
        print(f"\ninstance    written to {args.out}")
    if args.figure is not None:
        import matplotlib

        matplotlib.use("Agg")
        from recon_opt.plotting import save_figure, survey_figure

        save_figure(survey_figure(result), args.figure)
        print(f"figure      written to {args.figure}")
    return 0


def _cmd_mission(args: argparse.Namespace) -> int:
    import json

    from recon_opt.io import mission_log_to_dict, write_document
    from recon_opt.mission import (
        BARRIER_STATUS,
        MissionConfig,
        final_knowledge,
        mission_summary,
        run_baseline,
        run_mission,
    )
    from recon_opt.models import RoundRecord

    _check_output(args.log, args.force)
    _check_output(args.figure, args.force, figure=True)
    if args.frames is not None and args.frames.exists() and not args.frames.is_dir():
        raise ReconInputError(f"--frames {str(args.frames)!r} exists and is not a directory")
    if args.endurance <= 0:
        raise ReconInputError(f"endurance must be a positive distance, got {args.endurance}")
    seabed = _seabed(args)
    config = MissionConfig(
        planner=args.planner,
        time_limit=args.time_limit,
        endurance_m=args.endurance,
        lam=args.lam,
        confidence=args.confidence,
        seed=args.seed,
        threads=args.threads,
        gap_tolerance=args.gap,
        barrier_check=args.barrier_check,
    )

    def progress(record: RoundRecord) -> None:
        if record.status == BARRIER_STATUS:
            print(f"round {record.round:3d}: {record.note}", file=sys.stderr)
            return
        gap = "" if record.gap is None else f", gap {record.gap:.1%}"
        print(
            f"round {record.round:3d}: {record.waypoints:4d} waypoints, {record.hypotheses:4d} "
            f"hypotheses → {len(record.plan) - 1} legs planned ({record.status}{gap}, "
            f"{record.planning_time_s:.2f} s)",
            file=sys.stderr,
        )

    if args.baseline is not None:
        log = run_baseline(seabed, args.baseline, args.endurance)
    else:
        log = run_mission(seabed, config, on_round=None if args.json else progress)
    oracle = run_baseline(seabed, "oracle", args.endurance)
    if args.json:
        doc = mission_log_to_dict(log)
        keys = [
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
        ]
        print(json.dumps({**{k: doc[k] for k in keys}, "oracle_distance_m": oracle.distance_m}))
    else:
        print(mission_summary(log, oracle))
    if args.log is not None:
        write_document(mission_log_to_dict(log), args.log, force=True)
        if not args.json:
            print(f"\nlog         written to {args.log}")
    if args.figure is not None or args.frames is not None:
        import matplotlib

        matplotlib.use("Agg")
        from recon_opt.plotting import mission_figure, mission_frames, save_figure

        if args.figure is not None:
            save_figure(mission_figure(log, seabed, final_knowledge(log, seabed)), args.figure)
            if not args.json:
                print(f"figure      written to {args.figure}")
        if args.frames is not None:
            frames = mission_frames(log, seabed, args.frames)
            if not args.json:
                print(f"frames      {len(frames) - 1} PNGs and {frames[-1].name} in {args.frames}")
    return 0


def _cmd_export(args: argparse.Namespace) -> int:
    from recon_opt.io import read_document, read_instance
    from recon_opt.pddl_check import check_files
    from recon_opt.pddl_export import expected_metric, write_export
    from recon_opt.solvers import solve

    if not (args.epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {args.epsilon}")
    for name in ("domain", "problem", "plan"):
        _check_output(args.out / f"{name}.pddl", args.force)
    if args.instance is not None:
        instance = read_instance(args.instance)
    else:
        from recon_opt.mission import run_phase1

        instance = run_phase1(_seabed(args)).instance
    kind = args.domain
    if args.plan is not None:
        doc = read_document(args.plan)
        ids = doc.get("path")
        if not isinstance(ids, list) or not all(isinstance(i, str) for i in ids):
            raise ReconInputError(f"{str(args.plan)!r}: field 'path' must list waypoint ids")
        path = [instance.node_index(i) for i in ids]
    else:
        result = solve(instance, method=args.method, time_limit=args.time_limit, seed=args.seed)
        path = list(result.path)
        print(f"plan        {len(path) - 1} legs from {args.method} ({result.status.value})")
    files = write_export(
        args.out, instance, path, kind, args.epsilon, args.planner_goal, args.force
    )
    verdict = check_files(files["domain"], files["problem"], files["plan"], args.epsilon)
    want = expected_metric(instance, path, kind)
    print(f"written     {files['domain']}, {files['problem']}, {files['plan']}")
    print(f"check       {verdict.summary()}")
    print(f"metric      {verdict.metric} (our evaluation: {want:.9f})")
    triple = f"{files['domain']} {files['problem']} {files['plan']}"
    print(f"VAL         Validate -t {args.epsilon:g} {triple}")
    return 0 if verdict.valid else 1


def _cmd_check(args: argparse.Namespace) -> int:
    import json

    from recon_opt.pddl_check import check_files

    if not (args.epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {args.epsilon}")
    verdict = check_files(args.domain, args.problem, args.plan, args.epsilon)
    if args.json:
        print(
            json.dumps(
                {
                    "valid": verdict.valid,
                    "metric": verdict.metric,
                    "error": verdict.error,
                    "time": verdict.time,
                    "action": verdict.action,
                }
            )
        )
    else:
        print(verdict.summary())
    return 0 if verdict.valid else 1


def _solve_format(path: Path, given: str | None) -> str:
    if given is not None:
        return given
    suffix = path.suffix.lower()
    formats = {".json": "recon", ".txt": "op", ".oplib": "oplib"}
    if suffix not in formats:
        raise ReconInputError(
            f"cannot tell the format of {str(path)!r} from its name: pass --format recon|op|oplib"
        )
    return formats[suffix]


def _cmd_solve(args: argparse.Namespace) -> int:
    import json
    import math

    from recon_opt.benchmarks import read_op, read_oplib
    from recon_opt.io import read_instance, result_to_dict
    from recon_opt.models import Incumbent
    from recon_opt.solvers import solve

    fmt = _solve_format(args.file, args.format)
    if not args.file.exists():
        raise ReconInputError(f"file {str(args.file)!r} does not exist")
    readers: dict[str, Callable[[Path], OrienteeringProblem | ReconInstance]] = {
        "recon": read_instance,
        "op": read_op,
        "oplib": read_oplib,
    }
    problem = readers[fmt](args.file)

    def progress(point: Incumbent) -> None:
        bound = "∞" if math.isinf(point.bound) else f"{point.bound:,.3f}"
        print(f"[{point.time:7.2f} s] incumbent {point.value:,.3f}  bound {bound}", file=sys.stderr)

    result = solve(
        problem,
        method=args.method,
        time_limit=args.time_limit,
        seed=args.seed,
        threads=args.threads,
        on_best=None if args.json else progress,
        order_rows=args.order_rows,
    )
    if args.json:
        print(json.dumps(result_to_dict(result, ids=fmt == "recon")))
    else:
        print(result.summary())
    return 0 if result.status.has_solution else 1


def _parser() -> argparse.ArgumentParser:

    parser = argparse.ArgumentParser(
        prog="recon-opt",
        description="Plan autonomous underwater reconnaissance: find a safe corridor.",
    )
    parser.add_argument("--version", action="version", version=f"recon-opt {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    survey = sub.add_parser(
        "survey",
        help="phase 1: fly the lawnmower, build the first planning instance, draw it",
        description="Fly the phase-1 lawnmower over a seabed, formulate the first phase-2 "
        "instance (hypotheses, waypoints of interest, rewards), print its size and draw it.",
    )
    _seabed_args(survey)
    _reward_args(survey)
    survey.add_argument("--out", type=Path, help="write the instance as JSON to this file")
    survey.add_argument("--figure", type=Path, help="write the survey figure (PNG) to this file")
    survey.add_argument("--force", action="store_true", help="overwrite existing output files")
    survey.set_defaults(func=_cmd_survey)

    mission = sub.add_parser(
        "mission",
        help="the main job: fly a whole reconnaissance mission on a simulated seabed",
        description="Fly the three-phase mission (lawnmower; plan, execute, replan; confirm the "
        "corridor) over a simulated seabed, audit it against the truth and report it.",
    )
    _seabed_args(mission)
    mission.add_argument(
        "--planner",
        choices=["auto", "mip", "heuristic", "greedy"],
        default="auto",
        help="the phase-2 planner (default auto)",
    )
    mission.add_argument(
        "--baseline",
        choices=["full", "seebyte", "oracle"],
        help="fly a baseline instead of the planner",
    )
    mission.add_argument(
        "--time-limit", type=float, default=10.0, help="planning seconds per round (default 10)"
    )
    mission.add_argument(
        "--endurance", type=float, default=100_000.0, help="endurance in metres (default 100000)"
    )
    mission.add_argument(
        "--gap",
        type=float,
        default=0.05,
        help="accept a round's plan once within this relative gap (default 0.05)",
    )
    mission.add_argument(
        "--confidence",
        type=float,
        default=0.75,
        help="known-flat fraction of a candidate corridor that starts phase 3 (default 0.75)",
    )
    mission.add_argument(
        "--barrier-check",
        action="store_true",
        help="before a round, check the smallest open barrier when it is 100 times likelier "
        "than the candidate corridor (an extension of SPEC §6; off by default)",
    )
    _lam_arg(mission)
    mission.add_argument("--threads", type=int, default=1, help="HiGHS threads (default 1)")
    mission.add_argument("--json", action="store_true", help="print one JSON object")
    mission.add_argument("--log", type=Path, help="write the whole mission log as JSON")
    mission.add_argument("--figure", type=Path, help="write the mission figure (PNG)")
    mission.add_argument("--frames", type=Path, help="write one PNG per round and a GIF here")
    mission.add_argument("--force", action="store_true", help="overwrite existing output files")
    mission.set_defaults(func=_cmd_mission)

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
    _seabed_args(export)
    export.add_argument("--out", type=Path, required=True, help="directory for the three files")
    export.add_argument(
        "--domain",
        choices=["recon", "coverage", "coverage-numeric"],
        default="coverage",
        help="recon (the paper's Figure 8), coverage (exact metric; default), coverage-numeric",
    )
    export.add_argument("--method", choices=["auto", "mip", "heuristic"], default="auto")
    export.add_argument("--time-limit", type=float, default=10.0, help="seconds (default 10)")
    export.add_argument("--epsilon", type=float, default=0.001, help="separation (default 0.001)")
    export.add_argument(
        "--planner-goal",
        action="store_true",
        help="add a finish action and a (done) goal (POPF-family planners need a goal to reach)",
    )
    export.add_argument("--plan", type=Path, help="a solve result JSON whose 'path' to export")
    export.add_argument("--force", action="store_true", help="overwrite existing files")
    export.set_defaults(func=_cmd_export)

    check = sub.add_parser(
        "check",
        help="check a PDDL temporal plan (exit 0 valid, 1 invalid, 2 unreadable)",
        description="Simulate a plan's happenings against a domain and problem with VAL's rules.",
    )
    check.add_argument("domain", type=Path)
    check.add_argument("problem", type=Path)
    check.add_argument("plan", type=Path)
    check.add_argument(
        "--epsilon", type=float, default=0.001, help="as Validate -t (default 0.001)"
    )
    check.add_argument("--json", action="store_true", help="print one JSON object")
    check.set_defaults(func=_cmd_check)

    solve = sub.add_parser(
        "solve",
        help="solve a recon instance or an orienteering benchmark file",
        description="Solve a recon instance (JSON from 'survey --out') or a classic "
        "orienteering file (Tsiligirides/Chao .txt, OPLib .oplib) within a time bound.",
    )
    solve.add_argument("file", type=Path, help="the instance file")
    solve.add_argument(
        "--format",
        choices=["recon", "op", "oplib"],
        help="file format (default: from the suffix: .json recon, .txt op, .oplib oplib)",
    )
    solve.add_argument(
        "--method",
        choices=["auto", "mip", "heuristic"],
        default="auto",
        help="auto (heuristic, then the MIP warm-started by it; default), mip, heuristic",
    )
    solve.add_argument(
        "--time-limit", type=float, default=10.0, help="wall-clock seconds (default 10)"
    )
    solve.add_argument("--seed", type=int, default=0, help="seed of the heuristic (default 0)")
    solve.add_argument("--threads", type=int, default=1, help="HiGHS threads (default 1)")
    solve.add_argument(
        "--order-rows",
        choices=["auto", "distance", "flow"],
        default="auto",
        help="budget problems: the MIP rows that order a path (default auto: flow rows on "
        "large problems with a gap above 2 %%, distance rows otherwise)",
    )
    solve.add_argument("--json", action="store_true", help="print one JSON object")
    solve.set_defaults(func=_cmd_solve)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 2 bad input).

    Examples
    --------
    >>> main(["survey", "--n", "2"])
    2
    """
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed its message
        return int(exc.code or 0)
    try:
        return int(args.func(args))
    except ReconInputError as exc:
        print(f"recon-opt: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader went away (``| head``): stop quietly, as other command-line tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
        return 141  # 128 + SIGPIPE, what a shell reports for such a pipe


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
