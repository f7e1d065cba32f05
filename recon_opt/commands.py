"""The ``recon-opt`` commands: argparse subcommands over the library, no logic of their own.

:func:`recon_opt.cli.main` installs the signal handlers and then calls :func:`run`.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from recon_opt import __version__
from recon_opt.models import OrienteeringProblem, ReconInputError, ReconInstance, Seabed

__all__ = ["INTERRUPTED_EXIT", "run"]

INTERRUPTED_EXIT = 130
"""Exit status after SIGINT or SIGTERM (128 + SIGINT, what shells report for Ctrl-C)."""


def _dumps(doc: dict[str, Any]) -> str:
    """Strict JSON (no NaN or infinities: they are written as null by the encoders)."""
    return json.dumps(doc, allow_nan=False)


def _solver_stop(args: argparse.Namespace) -> Any:
    from recon_opt.solver.stop import Stop, StopFlag

    return Stop(StopFlag(args.stop))


def _iterations_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--iterations",
        type=int,
        help="perturbations of the search at most (per round): with --seed, runs that end "
        "before the time limit repeat exactly",
    )


def _time_limit_arg(p: argparse.ArgumentParser, what: str) -> None:
    from recon_opt.orienteering import DEFAULT_TIME_LIMIT

    p.add_argument(
        "--time-limit",
        type=float,
        default=DEFAULT_TIME_LIMIT,
        help=f"{what} (default {DEFAULT_TIME_LIMIT:g})",
    )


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
    if isinstance(args.n, int) and args.n >= 3 and 0 <= args.flat <= 1:
        from recon_opt.sizes import check_hypotheses_fit, check_waypoints_fit

        # before the seabed is made: its survey columns hold about flat · n anchors each,
        # and the first round's waypoints are some of the cells the lawnmower left unknown
        check_hypotheses_fit([(args.flat * args.n) ** 2] * 2, args.n)
        check_waypoints_fit(args.n * (args.n - 3))
    return random_seabed(args.n, args.flat, args.corr, args.seed, args.side)


def _figure_arg(args: argparse.Namespace) -> None:
    """Check ``--figure`` before any work; a name without a suffix gets ``.png``."""
    from recon_opt.outputs import check_file, figure_path, is_own_file

    if args.figure is not None:
        args.figure = figure_path(args.figure)
        check_file(args.figure, args.force, "--figure", own=is_own_file)


def _cmd_survey(args: argparse.Namespace) -> int:
    from recon_opt.io import instance_to_dict, write_document
    from recon_opt.mission import run_phase1
    from recon_opt.outputs import check_file

    check_file(args.out, args.force, "--out")
    _figure_arg(args)
    result = run_phase1(_seabed(args), lam=args.lam, beta=args.beta)
    print(result.summary())
    if args.out is not None:
        write_document(instance_to_dict(result.instance), args.out, force=True)
        print(f"\ninstance    written to {args.out}")
    if args.figure is not None:
        import matplotlib

        matplotlib.use("Agg")
        from recon_opt.plotting import save_figure, survey_figure

        written = save_figure(survey_figure(result), args.figure)
        print(f"figure      written to {written}")
    return 0


def _round_line(record: Any) -> str:
    """One progress line of a mission round."""
    from recon_opt.models import RoundStatus

    if record.status is RoundStatus.BARRIER:
        return f"round {record.round:3d}: {record.note}"
    gap = "" if record.gap is None else f", gap {record.gap:.1%}"
    return (
        f"round {record.round:3d}: {record.waypoints:4d} waypoints, {record.hypotheses:4d} "
        f"hypotheses → {len(record.plan) - 1} legs planned ({record.status.value}{gap}, "
        f"{record.planning_time_s:.2f} s)"
    )


_MISSION_KEYS = (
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


def _fly(args: argparse.Namespace, seabed: Seabed) -> Any:
    """The mission (or baseline) the arguments ask for."""
    from recon_opt.mission import MissionConfig, run_baseline, run_mission

    if args.baseline is not None:
        return run_baseline(seabed, args.baseline, args.endurance)
    config = MissionConfig(
        planner=args.planner,
        time_limit=args.time_limit,
        iterations=args.iterations,
        endurance_m=args.endurance,
        lam=args.lam,
        confidence=args.confidence,
        seed=args.seed,
        threads=args.threads,
        gap_tolerance=args.gap,
        barrier_check=args.barrier_check,
    )
    progress = None if args.json else (lambda r: print(_round_line(r), file=sys.stderr))
    return run_mission(seabed, config, on_round=progress, stop=args.stop)


def _cmd_mission(args: argparse.Namespace) -> int:
    from recon_opt.io import mission_log_to_dict, write_document
    from recon_opt.mission import mission_summary, run_baseline
    from recon_opt.outputs import check_directory, check_file

    if args.json and args.log is not None and str(args.log) == "-":
        raise ReconInputError("--log - and --json both write to standard output: choose one")
    check_file(args.log, args.force, "--log")
    _figure_arg(args)
    check_directory(args.frames, args.force, ("round_*.png", "mission.gif"), "--frames")
    if args.endurance <= 0:
        raise ReconInputError(f"endurance must be a positive distance, got {args.endurance}")
    seabed = _seabed(args)
    log = _fly(args, seabed)
    oracle = run_baseline(seabed, "oracle", args.endurance)
    doc = mission_log_to_dict(log)
    if args.json:
        print(
            _dumps({**{k: doc[k] for k in _MISSION_KEYS}, "oracle_distance_m": oracle.distance_m})
        )
    else:
        print(mission_summary(log, oracle))
    if args.log is not None and str(args.log) == "-":
        print(_dumps(doc))
    elif args.log is not None:
        write_document(doc, args.log, force=True)
        if not args.json:
            print(f"\nlog         written to {args.log}")
    if args.stop.is_set():
        return INTERRUPTED_EXIT
    _draw_mission(args, log, seabed)
    return INTERRUPTED_EXIT if args.stop.is_set() else 0


def _draw_mission(args: argparse.Namespace, log: Any, seabed: Seabed) -> None:
    """The figure and the frames the arguments ask for (none once the stop flag is set)."""
    if args.figure is None and args.frames is None:
        return
    import matplotlib

    matplotlib.use("Agg")
    from recon_opt.mission import final_knowledge
    from recon_opt.plotting import mission_figure, mission_frames, save_figure

    say = (lambda text: None) if args.json else print
    if args.figure is not None:
        figure = mission_figure(log, seabed, final_knowledge(log, seabed))
        say(f"figure      written to {save_figure(figure, args.figure)}")
    if args.frames is not None and not args.stop.is_set():
        frames = mission_frames(log, seabed, args.frames, args.stop.is_set)
        if frames is None:
            say(f"frames      not written to {args.frames} (interrupted)")
        elif frames:
            say(f"frames      {len(frames) - 1} PNGs and {frames[-1].name} in {args.frames}")


def _cmd_export(args: argparse.Namespace) -> int:
    from recon_opt.io import read_document, read_instance
    from recon_opt.orienteering import solve
    from recon_opt.pddl_check import check_files
    from recon_opt.pddl_export import expected_metric, write_export

    if not (args.epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {args.epsilon}")
    from recon_opt.outputs import check_directory

    pddl = ("domain.pddl", "problem.pddl", "plan.pddl")
    check_directory(args.out, args.force, pddl, "--out")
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
        result = solve(
            instance,
            method=args.method,
            stop=_solver_stop(args),
            time_limit=args.time_limit,
            iterations=args.iterations,
            seed=args.seed,
        )
        path = list(result.path)
        print(f"plan        {len(path) - 1} legs from {args.method} ({result.status.value})")
        if args.stop.is_set():
            print("interrupted: nothing written", file=sys.stderr)
            return INTERRUPTED_EXIT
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
    from recon_opt.pddl_check import check_files

    if not (args.epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {args.epsilon}")
    verdict = check_files(args.domain, args.problem, args.plan, args.epsilon)
    if args.json:
        print(
            _dumps(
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


def _read_recon(path: Path) -> ReconInstance:
    from recon_opt.io import read_instance

    return read_instance(path)


def _read_op(path: Path) -> OrienteeringProblem:
    from recon_opt.benchmarks import read_op

    return read_op(path)


def _read_oplib(path: Path) -> OrienteeringProblem:
    from recon_opt.benchmarks import read_oplib

    return read_oplib(path)


_READERS: dict[str, Callable[[Path], OrienteeringProblem | ReconInstance]] = {
    "recon": _read_recon,
    "op": _read_op,
    "oplib": _read_oplib,
}
"""The readers of ``solve --format``."""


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
    import math

    from recon_opt.io import result_to_dict
    from recon_opt.models import Incumbent
    from recon_opt.orienteering import solve

    fmt = _solve_format(args.file, args.format)
    if not args.file.exists():
        raise ReconInputError(f"file {str(args.file)!r} does not exist")
    problem = _READERS[fmt](args.file)

    def progress(point: Incumbent) -> None:
        bound = "∞" if math.isinf(point.bound) else f"{point.bound:,.3f}"
        print(f"[{point.time:7.2f} s] incumbent {point.value:,.3f}  bound {bound}", file=sys.stderr)

    result = solve(
        problem,
        method=args.method,
        stop=_solver_stop(args),
        time_limit=args.time_limit,
        iterations=args.iterations,
        seed=args.seed,
        on_best=None if args.json else progress,
        threads=args.threads,
        order_rows=args.order_rows,
    )
    if args.json:
        print(_dumps(result_to_dict(result, ids=fmt == "recon")))
    else:
        print(result.summary())
    if args.stop.is_set():
        return INTERRUPTED_EXIT
    return 0 if result.status.has_solution else 1


def _survey_parser(sub: Any) -> None:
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


def _mission_parser(sub: Any) -> None:
    from recon_opt import mission as m
    from recon_opt.barrier import BARRIER_ODDS

    mission = sub.add_parser(
        "mission",
        help="the main job: fly a whole reconnaissance mission on a simulated seabed",
        description="Fly the three-phase mission (lawnmower; plan, execute, replan; confirm the "
        "corridor) over a simulated seabed, audit it against the truth and report it.",
    )
    _seabed_args(mission)
    mission.add_argument(
        "--planner", choices=m.PLANNERS, default="auto", help="the phase-2 planner (default auto)"
    )
    mission.add_argument(
        "--baseline", choices=m.BASELINES, help="fly a baseline instead of the planner"
    )
    _time_limit_arg(mission, "planning seconds per round")
    _iterations_arg(mission)
    mission.add_argument(
        "--endurance",
        type=float,
        default=m.DEFAULT_ENDURANCE_M,
        help=f"endurance in metres (default {m.DEFAULT_ENDURANCE_M:g})",
    )
    mission.add_argument(
        "--gap",
        type=float,
        default=m.DEFAULT_ROUND_GAP,
        help="accept a round's plan once within this relative gap "
        f"(default {m.DEFAULT_ROUND_GAP:g})",
    )
    mission.add_argument(
        "--confidence",
        type=float,
        default=m.DEFAULT_CONFIDENCE,
        help="known-flat fraction of a candidate corridor that starts phase 3 "
        f"(default {m.DEFAULT_CONFIDENCE:g})",
    )
    mission.add_argument(
        "--barrier-check",
        action="store_true",
        help=f"before a round, check the smallest open barrier when it is {BARRIER_ODDS:g} times "
        "likelier than the candidate corridor (an extension of SPEC §6; off by default)",
    )
    _lam_arg(mission)
    mission.add_argument("--threads", type=int, default=1, help="HiGHS threads (default 1)")
    mission.add_argument("--json", action="store_true", help="print one JSON object")
    mission.add_argument("--log", type=Path, help="write the whole mission log as JSON")
    mission.add_argument("--figure", type=Path, help="write the mission figure (PNG)")
    mission.add_argument("--frames", type=Path, help="write one PNG per round and a GIF here")
    mission.add_argument("--force", action="store_true", help="overwrite existing output files")
    mission.set_defaults(func=_cmd_mission)


def _export_parser(sub: Any) -> None:
    from recon_opt.orienteering import METHODS
    from recon_opt.pddl_export import DOMAINS
    from recon_opt.temporal_lp import DEFAULT_EPSILON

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
        choices=DOMAINS,
        default="coverage",
        help="recon (the paper's Figure 8), coverage (exact metric; default), coverage-numeric",
    )
    export.add_argument("--method", choices=tuple(METHODS), default="auto")
    _time_limit_arg(export, "seconds")
    _iterations_arg(export)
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
    export.add_argument("--force", action="store_true", help="overwrite existing files")
    export.set_defaults(func=_cmd_export)


def _check_parser(sub: Any) -> None:
    from recon_opt.temporal_lp import DEFAULT_EPSILON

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
    check.set_defaults(func=_cmd_check)


def _solve_parser(sub: Any) -> None:
    from recon_opt.orienteering import METHODS
    from recon_opt.solver.params import OrderRows, SolveParams

    solve = sub.add_parser(
        "solve",
        help="solve a recon instance or an orienteering benchmark file",
        description="Solve a recon instance (JSON from 'survey --out') or a classic "
        "orienteering file (Tsiligirides/Chao .txt, OPLib .oplib) within a time bound.",
    )
    solve.add_argument("file", type=Path, help="the instance file")
    solve.add_argument(
        "--format",
        choices=tuple(_READERS),
        help="file format (default: from the suffix: .json recon, .txt op, .oplib oplib)",
    )
    solve.add_argument(
        "--method",
        choices=tuple(METHODS),
        default="auto",
        help="auto (heuristic, then the MIP warm-started by it; default), mip, heuristic",
    )
    _time_limit_arg(solve, "wall-clock seconds")
    _iterations_arg(solve)
    solve.add_argument("--seed", type=int, default=0, help="seed of the heuristic (default 0)")
    solve.add_argument("--threads", type=int, default=1, help="HiGHS threads (default 1)")
    gap = SolveParams().flow_rows_gap
    solve.add_argument(
        "--order-rows",
        choices=[o.value for o in OrderRows],
        default=OrderRows.AUTO.value,
        help="budget problems: the MIP rows that order a path (default auto: flow rows on "
        f"large problems with a gap above {100 * gap:g} %%, distance rows otherwise)",
    )
    solve.add_argument("--json", action="store_true", help="print one JSON object")
    solve.set_defaults(func=_cmd_solve)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="recon-opt",
        description="Plan autonomous underwater reconnaissance: find a safe corridor.",
    )
    parser.add_argument("--version", action="version", version=f"recon-opt {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for build in (_survey_parser, _mission_parser, _export_parser, _check_parser, _solve_parser):
        build(sub)
    return parser


def run(argv: Sequence[str] | None, stop: threading.Event) -> int:
    """Parse ``argv`` and run its command; ``stop`` is the flag the signals set.

    Returns the exit status: 0 ok, 1 a solve without a path or an invalid plan,
    2 bad input (one line on standard error), 130 interrupted, 141 a closed pipe.
    """
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed its message
        return int(exc.code or 0)
    if stop.is_set():
        return INTERRUPTED_EXIT
    args.stop = stop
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
