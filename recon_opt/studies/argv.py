"""A study task's command line, read by the options the command line reads, and checked.

A study's option means exactly what the command's option means: each task is the command line
that runs it (``mission …``, ``solve FILE …``, or for a generated round ``round SURVEY-OPTIONS
-- SOLVE-OPTIONS``), parsed with the options of ``recon-opt survey``, ``mission`` and ``solve``
from :mod:`recon_opt.options`.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import io
import threading

from recon_opt.models import ReconInputError

__all__ = [
    "OUTPUT_OPTIONS",
    "check_argv",
    "mission_options",
    "parse",
    "round_settings",
    "split_round",
]

OUTPUT_OPTIONS = frozenset(
    {"json", "log", "figure", "frames", "save_map", "force", "replay", "out"}
)
"""Options that write files or choose printing: a study's tasks take none of them."""


@functools.cache
def _parser() -> argparse.ArgumentParser:
    """A parser of the commands a study runs (``survey``, ``mission``, ``solve``) with the
    options the command line gives them; built once (a spec of thousands of tasks is checked
    in seconds)."""
    from recon_opt.options.mission import add_mission_options
    from recon_opt.options.solve import add_solve_options
    from recon_opt.options.survey import add_survey_options

    parser = argparse.ArgumentParser(prog="recon-opt")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, add_options in (
        ("survey", add_survey_options),
        ("mission", add_mission_options),
        ("solve", add_solve_options),
    ):
        add_options(sub.add_parser(name))
    return parser


def parse(argv: list[str]) -> argparse.Namespace:
    """``argv`` parsed by the command line's parser; its complaint as a ReconInputError."""
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            args = _parser().parse_args(argv)
    except SystemExit:
        lines = [ln for ln in err.getvalue().splitlines() if ln.strip()]
        message = lines[-1].split("error: ", 1)[-1] if lines else "bad arguments"
        raise ReconInputError(message) from None
    args.stop = threading.Event()
    return args


def mission_options() -> set[str]:
    """The long names of ``recon-opt mission``'s options a study may set."""
    sub = next(a for a in _parser()._actions if a.dest == "command")
    mission = sub.choices["mission"]  # type: ignore[index]
    names = {a.dest for a in mission._actions if a.option_strings and a.dest != "help"}
    return names - OUTPUT_OPTIONS


def split_round(argv: list[str]) -> tuple[list[str], list[str]]:
    """The ``survey`` and the ``solve`` words of a round's command line."""
    at = argv.index("--")
    return ["survey", *argv[1:at]], argv[at + 1 :]


def round_settings(words: list[str]) -> argparse.Namespace:
    """The solve options of a round, parsed (with a stand-in file name) and checked."""
    from recon_opt.models.checks import check_seed
    from recon_opt.solver.params import SolveParams
    from recon_opt.solver.stop import MaxIterations, MaxRuntime

    args = parse(["solve", "round.json", *words])
    MaxRuntime(args.time_limit)
    if args.iterations is not None:
        MaxIterations(args.iterations)
    SolveParams(threads=args.threads, order_rows=args.order_rows, backend=args.backend)
    check_seed(args.seed)
    return args


def check_argv(argv: list[str]) -> None:
    """Parse ``argv`` and settle its settings (seabed, mission config, solve criteria) without
    running anything; raises :class:`ReconInputError` naming what is wrong."""
    from recon_opt.options.mission import spec_of

    if argv[0] == "round":
        survey, solve = split_round(argv)
        args = parse(survey)
        from recon_opt.models import anchor_spacing
        from recon_opt.models.checks import check_positive
        from recon_opt.options.arguments import sonar_range_of
        from recon_opt.options.seabed import make_seabed

        seabed = make_seabed(args)
        sonar_range_of(args, seabed.side_m)
        anchor_spacing(args.anchor_spacing, seabed.cell_m)
        check_positive(args.lam, "lam (λ)")
        round_settings(solve)
        return
    args = parse(argv)
    if argv[0] == "mission":
        spec_of(args)
    elif argv[0] == "solve":
        from recon_opt.options.solve import problem_of

        problem_of(args)
