"""The option groups the commands share, as argparse arguments: the seabed, the rewards, what a
plan is worth, the solve's limits, a fleet's vehicles and windows, and the map to save.

Each group is defined once here, so an option means one thing on every command and in every
study task that gives it.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

__all__ = [
    "GENERAL_OPTIONS",
    "GENERATOR_DEFAULTS",
    "anchor_spacing_arg",
    "backend_arg",
    "fleet_args",
    "general_args",
    "iterations_arg",
    "method_arg",
    "objective_arg",
    "reward_args",
    "save_map_arg",
    "seabed_args",
    "sonar_arg",
    "sonar_range_of",
    "threads_arg",
    "time_limit_arg",
]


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


GENERATOR_DEFAULTS = {"n": 20, "flat": 0.5, "corr": 2.0}
"""The seabed generator's options and their defaults (a map file sets all three)."""


def seabed_args(p: argparse.ArgumentParser) -> None:
    from recon_opt.models import DEFAULT_SIDE_M

    n, flat, corr = GENERATOR_DEFAULTS.values()
    g = p.add_argument_group("seabed")
    g.add_argument("--seed", type=int, default=0, help="random seed of the seabed (default 0)")
    g.add_argument("--n", type=int, default=n, help=f"cells along each side (default {n})")
    g.add_argument(
        "--flat", type=float, default=flat, help=f"flat fraction in [0, 1] (default {flat:g})"
    )
    g.add_argument(
        "--corr",
        type=float,
        default=corr,
        help=f"correlation length in cells, >= 0 (default {corr:g})",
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


GENERAL_OPTIONS = ("fractions", "mines", "sensor", "max_risk", "pass_cap", "look_worth")
"""The options of the general world (SPEC §9); a mission given none of them (and no four-class
map) is the two-class world's."""


def general_args(p: argparse.ArgumentParser) -> None:
    """The general world: class fractions, mine densities, the sensor, ``r*``, the pass cap."""
    from recon_opt.models.sensor import DEFAULT_MAX_RISK, DEFAULT_PASS_CAP

    g = p.add_argument_group(
        "general world",
        "four seabed classes, a sonar that errs, mines it may miss (docs/general.md); "
        "without these options the seabed is flat or complex and one look tells the truth",
    )
    g.add_argument(
        "--fractions",
        metavar="F,R,M,C",
        help="fractions of flat, rippled, mixed and complex cells, summing to 1 "
        "(f,0,0,1-f draws exactly the seabed of --flat f)",
    )
    g.add_argument(
        "--mines",
        metavar="RHO",
        help="prior chance of a mine per cell: one number, or four (flat, rippled, mixed, "
        "complex); the truth's mines are drawn from it (default 0,0,0,1: every complex cell "
        "counted unsafe)",
    )
    g.add_argument(
        "--sensor",
        metavar="perfect|default|FILE",
        help="the sonar's errors: perfect (one look tells the truth), default (the documented "
        "sonar) or a TOML file of confusion, detection and false_alarm (default perfect)",
    )
    g.add_argument(
        "--max-risk",
        type=float,
        metavar="R",
        help="acceptable risk r* of an undetected mine on the accepted corridor "
        f"(default {DEFAULT_MAX_RISK:g})",
    )
    g.add_argument(
        "--pass-cap",
        type=int,
        metavar="K",
        help=f"passes over one cell at most (default {DEFAULT_PASS_CAP})",
    )
    g.add_argument(
        "--look-worth",
        type=float,
        metavar="M",
        help="metres of travel a fall of 0.01 in the accepted corridor's risk is worth: once "
        "within r*, its cells are looked at again while a look is worth its metres (default 0: "
        "accept the corridor the moment it is within r*)",
    )


def sonar_arg(p: argparse.ArgumentParser, per_vehicle: bool = False) -> None:
    """``--sonar-range M``: metres each side of the track the sonar observes; ``per_vehicle``
    says that a fleet file gives it per vehicle instead."""
    from recon_opt.models import DEFAULT_SONAR_RANGE_M

    where = " (a fleet file gives it per vehicle)" if per_vehicle else ""
    p.add_argument(
        "--sonar-range",
        type=float,
        metavar="M",
        help="metres each side of the track the sonar observes: a leg observes the cells it "
        f"touches and those whose centres are within M of it{where} "
        f"(default {DEFAULT_SONAR_RANGE_M:g}, a 100 m swath)",
    )


def anchor_spacing_arg(p: argparse.ArgumentParser) -> None:
    """``--anchor-spacing M``: the survey columns' anchors this far apart along runs of flat
    cells."""
    p.add_argument(
        "--anchor-spacing",
        type=float,
        metavar="M",
        help="metres between the anchors of a survey column along each run of flat cells (its "
        "first and last always anchors): fewer hypotheses and waypoints on fine grids "
        "(default: every flat cell; with 100 m cells 100 is the same)",
    )


def sonar_range_of(args: argparse.Namespace, side_m: float) -> float:
    """``--sonar-range``, or the default when it is not given; a range given must make a swath
    no wider than the side of the area it flies over."""
    from recon_opt.models import DEFAULT_SONAR_RANGE_M, check_sonar_range

    if args.sonar_range is None:
        return DEFAULT_SONAR_RANGE_M
    return check_sonar_range(args.sonar_range, side_m, "--sonar-range")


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


def method_arg(p: argparse.ArgumentParser, what: str) -> None:
    """``--method auto|mip|heuristic``; ``what`` says what it finds ("the round's plan")."""
    from recon_opt.solver.orienteering import METHODS

    p.add_argument(
        "--method",
        choices=tuple(METHODS),
        default="auto",
        help=f"how {what} is found: auto (heuristic, then the MIP warm-started by it; "
        "default), mip, heuristic",
    )


def backend_arg(p: argparse.ArgumentParser) -> None:
    """``--backend highs|scip``: the engine of the exact methods' MIP."""
    from recon_opt.solver.params import Backend

    p.add_argument(
        "--backend",
        choices=[b.value for b in Backend],
        default=Backend.HIGHS.value,
        help="the engine of the MIP of auto and mip: highs (default) or scip (branch-and-cut "
        "with the connectivity cuts at every node; needs pip install 'recon-opt[scip]')",
    )


def threads_arg(p: argparse.ArgumentParser) -> None:
    """``--threads K``: HiGHS threads."""
    p.add_argument("--threads", type=int, default=1, help="HiGHS threads (default 1)")
