"""A solve as the options ask for it: the problem file read by its format, the method, limits,
seed, objective and HiGHS settings, and the solve itself stopped by the stop flag."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from recon_opt.models import Incumbent, OrienteeringProblem, ReconInputError, ReconInstance
from recon_opt.options.arguments import (
    backend_arg,
    iterations_arg,
    method_arg,
    objective_arg,
    threads_arg,
    time_limit_arg,
)

if TYPE_CHECKING:
    from recon_opt.models import SolveResult

__all__ = [
    "READERS",
    "add_solve_options",
    "check_backend",
    "check_threads",
    "problem_format",
    "problem_of",
    "solve_as_asked",
]


def _read_recon(path: Path) -> ReconInstance:
    from recon_opt.formats.documents import read_instance

    return read_instance(path)


def _read_op(path: Path) -> OrienteeringProblem:
    from recon_opt.formats.benchmarks import read_op

    return read_op(path)


def _read_top(path: Path) -> OrienteeringProblem:
    from recon_opt.formats.benchmarks import read_top

    return read_top(path)


def _read_oplib(path: Path) -> OrienteeringProblem:
    from recon_opt.formats.benchmarks import read_oplib

    return read_oplib(path)


READERS: dict[str, Callable[[Path], OrienteeringProblem | ReconInstance]] = {
    "recon": _read_recon,
    "op": _read_op,
    "oplib": _read_oplib,
    "top": _read_top,
}
"""The readers of ``solve --format``."""

_SUFFIXES = {".json": "recon", ".txt": "op", ".oplib": "oplib"}


def add_solve_options(solve: argparse.ArgumentParser) -> None:
    """The options of ``recon-opt solve``: the file, its format, the method and its limits."""
    from recon_opt.solver.params import OrderRows, SolveParams

    solve.add_argument("file", type=Path, help="the instance file")
    solve.add_argument(
        "--format",
        choices=tuple(READERS),
        help="file format (default: from the suffix: .json recon, .txt op, .oplib oplib; "
        "top: a team orienteering file)",
    )
    method_arg(solve, "the path")
    backend_arg(solve)
    time_limit_arg(solve, "wall-clock seconds")
    iterations_arg(solve)
    objective_arg(solve)
    solve.add_argument("--seed", type=int, default=0, help="seed of the heuristic (default 0)")
    threads_arg(solve)
    gap = SolveParams().flow_rows_gap
    solve.add_argument(
        "--order-rows",
        choices=[o.value for o in OrderRows],
        default=OrderRows.AUTO.value,
        help="budget problems: the MIP rows that order a path (default auto: flow rows on "
        f"large problems with a gap above {100 * gap:g} %%, distance rows otherwise)",
    )
    solve.add_argument("--json", action="store_true", help="print one JSON object")


def check_threads(threads: int) -> None:
    """Refuse, before any work, more HiGHS threads than this process may run on (its CPU
    affinity): they would only take turns on the cores."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    if isinstance(threads, int) and threads > (cores or 1):
        raise ReconInputError(
            f"--threads {threads}: at most the {cores} cores this process may run on"
        )


def problem_format(path: Path, given: str | None) -> str:
    """The format of ``path``: ``given``, or the one its suffix names."""
    if given is not None:
        return given
    suffix = path.suffix.lower()
    if suffix not in _SUFFIXES:
        names = "|".join(READERS)
        raise ReconInputError(
            f"cannot tell the format of {str(path)!r} from its name: pass --format {names}"
        )
    return _SUFFIXES[suffix]


def check_backend(backend: str) -> None:
    """Refuse, before any work, a backend that is not installed."""
    from recon_opt.solver.params import SolveParams

    SolveParams(backend=backend)  # type: ignore[arg-type]


def problem_of(args: argparse.Namespace) -> OrienteeringProblem | ReconInstance:
    """The problem in ``args.file``, read by its format."""
    check_threads(args.threads)
    check_backend(args.backend)
    fmt = problem_format(args.file, args.format)
    if not args.file.exists():
        raise ReconInputError(f"file {str(args.file)!r} does not exist")
    return READERS[fmt](args.file)


def solve_as_asked(
    problem: OrienteeringProblem | ReconInstance,
    args: argparse.Namespace,
    on_best: Callable[[Incumbent], None] | None = None,
) -> SolveResult:
    """``problem`` solved with the solve options of ``args`` (those a command has: method,
    time limit, iterations, seed, objective, threads, order rows, backend), stopped by its stop
    flag."""
    from recon_opt.solver.orienteering import solve
    from recon_opt.solver.stop import Stop, StopFlag

    if (
        args.objective == "expected"
        and isinstance(problem, OrienteeringProblem)
        and problem.abandon_chance is None
    ):
        raise ReconInputError(
            "--objective expected values a path as it will be flown, cut short where a node "
            "ends it (a recon waypoint found flat): a benchmark file gives no such chances; "
            "use --objective coverage or mf"
        )
    names = ("threads", "order_rows", "backend")
    settings = {k: getattr(args, k) for k in names if hasattr(args, k)}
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
