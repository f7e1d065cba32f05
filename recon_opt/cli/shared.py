"""What the commands share: arguments, the seabed they describe, outputs checked up front."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from recon_opt.models import Seabed

__all__ = [
    "INTERRUPTED_EXIT",
    "dumps",
    "figure_arg",
    "iterations_arg",
    "make_seabed",
    "objective_arg",
    "reward_args",
    "save_map",
    "save_map_arg",
    "seabed_args",
    "seabed_source",
    "solve_as_asked",
    "time_limit_arg",
    "use_agg",
]

INTERRUPTED_EXIT = 130
"""Exit status after SIGINT or SIGTERM (128 + SIGINT, what shells report for Ctrl-C)."""


def _finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def dumps(doc: dict[str, Any]) -> str:
    """Strict JSON: NaN and infinities are written as null."""
    return json.dumps(_finite(doc), allow_nan=False)


def solve_as_asked(problem: Any, args: argparse.Namespace, on_best: Any = None) -> Any:
    """``problem`` solved with the solve options of ``args`` (those a command has: method,
    time limit, iterations, seed, objective, threads, order rows), stopped by its stop flag."""
    from recon_opt.solver.orienteering import solve
    from recon_opt.solver.stop import Stop, StopFlag

    settings = {k: getattr(args, k) for k in ("threads", "order_rows") if hasattr(args, k)}
    return solve(
        problem,
        method=args.method,
        stop=Stop(StopFlag(args.stop)),
        time_limit=args.time_limit,
        iterations=args.iterations,
        seed=args.seed,
        on_best=on_best,
        objective=args.objective,
        **settings,
    )


def iterations_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--iterations",
        type=int,
        help="perturbations of the search at most (per round): with --seed, runs that end "
        "before the time limit repeat exactly",
    )


def objective_arg(p: argparse.ArgumentParser) -> None:
    """``--objective coverage|mf|expected``: what a plan is worth."""
    from recon_opt.models import Objective

    p.add_argument(
        "--objective",
        choices=[o.value for o in Objective],
        default=Objective.COVERAGE.value,
        help="what a plan is worth: coverage (each hypothesis disproved counts once; default), "
        "mf (the paper's decaying rewards, its Figure 8) or expected (coverage as the plan will "
        "be flown, cut short at the first waypoint found flat; a mission estimates the chances)",
    )


def time_limit_arg(p: argparse.ArgumentParser, what: str) -> None:
    from recon_opt.solver.orienteering import DEFAULT_TIME_LIMIT

    p.add_argument(
        "--time-limit",
        type=float,
        default=DEFAULT_TIME_LIMIT,
        help=f"{what} (default {DEFAULT_TIME_LIMIT:g})",
    )


def seabed_args(p: argparse.ArgumentParser) -> None:
    from recon_opt.models import DEFAULT_SIDE_M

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
        "--side",
        type=float,
        default=DEFAULT_SIDE_M,
        help=f"side of the area in metres (default {DEFAULT_SIDE_M:g})",
    )


def fleet_args(
    p: argparse.ArgumentParser,
    vehicles: str,
    every: str,
    defaults: tuple[float | None, float | None],
    shown: tuple[str, str],
) -> Any:
    """``--vehicles``, ``--rendezvous-every`` and ``--window`` in a "fleet" group, returned
    for more; ``vehicles`` and ``every`` say what the first two mean to the command,
    ``defaults`` are the last two's and ``shown`` how their help says them."""
    g = p.add_argument_group("fleet (the paper's §7)")
    g.add_argument("--vehicles", type=int, default=1, help=vehicles)
    g.add_argument(
        "--rendezvous-every",
        type=float,
        default=defaults[0],
        help=f"{every} (default {shown[0]})",
    )
    g.add_argument(
        "--window",
        type=float,
        default=defaults[1],
        help=f"seconds a surfacing window stays open (default {shown[1]})",
    )
    return g


def reward_args(p: argparse.ArgumentParser) -> None:
    """``--lam`` and ``--beta``: the rewards of the hypotheses."""
    from recon_opt.world.hypotheses import DEFAULT_BETA, DEFAULT_LAMBDA

    p.add_argument(
        "--lam",
        type=float,
        default=DEFAULT_LAMBDA,
        help=f"λ, metres per unit of hypothesis weight, > 0 (default {DEFAULT_LAMBDA:g})",
    )
    p.add_argument(
        "--beta",
        type=float,
        default=DEFAULT_BETA,
        help=f"β of the weights (default {DEFAULT_BETA:g})",
    )


def save_map_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--save-map",
        type=Path,
        help="write the seabed as an ASCII map ('.' flat, '#' complex) that --map reads back",
    )


def seabed_source(args: argparse.Namespace) -> dict[str, Any]:
    """Where the seabed of the arguments comes from, for the mission log."""
    if args.map is not None:
        return {"map": str(args.map), "side_m": args.side}
    return {
        "seed": args.seed,
        "n": args.n,
        "flat": args.flat,
        "corr": args.corr,
        "side_m": args.side,
    }


def make_seabed(args: argparse.Namespace) -> Seabed:
    """The seabed the arguments describe; a generated one is refused before it is made if
    its first round would not fit in memory."""
    from recon_opt.formats.documents import read_seabed
    from recon_opt.world.seabed import random_seabed

    if args.map is not None:
        return read_seabed(args.map, args.side)
    if isinstance(args.n, int) and args.n >= 3 and 0 <= args.flat <= 1:
        from recon_opt.world.sizes import check_hypotheses_fit, check_waypoints_fit

        # its survey columns hold about flat · n anchors each, and the first round's
        # waypoints are some of the cells the lawnmower left unknown
        check_hypotheses_fit([(args.flat * args.n) ** 2] * 2, args.n)
        check_waypoints_fit(args.n * (args.n - 3))
    return random_seabed(args.n, args.flat, args.corr, args.seed, args.side)


def figure_arg(args: argparse.Namespace) -> None:
    """Check ``--figure`` before any work (matplotlib installed, the file writable); a name
    without a suffix gets ``.png``."""
    from recon_opt.formats.extras import require
    from recon_opt.formats.outputs import check_file, figure_path, is_own_file

    if args.figure is not None:
        require("figures")
        args.figure = figure_path(args.figure)
        check_file(args.figure, args.force, "--figure", own=is_own_file)


def save_map(args: argparse.Namespace, seabed: Seabed, say: Any = print) -> None:
    """Write ``--save-map`` (checked before any work with :func:`check_outputs`)."""
    from recon_opt.formats.outputs import write_text_atomically

    if args.save_map is not None:
        write_text_atomically(args.save_map, seabed.to_ascii() + "\n")
        say(f"map         written to {args.save_map}")


def use_agg() -> None:
    """Matplotlib without a screen."""
    import matplotlib

    matplotlib.use("Agg")
