"""``recon-opt solve``: a recon instance or an orienteering benchmark file, within a time bound."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from recon_opt.cli.shared import (
    INTERRUPTED_EXIT,
    dumps,
    iterations_arg,
    objective_arg,
    solve_as_asked,
    time_limit_arg,
)
from recon_opt.models import OrienteeringProblem, ReconInputError, ReconInstance

__all__ = ["READERS", "add_parser", "problem_of"]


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


def add_parser(sub: Any) -> None:
    from recon_opt.solver.orienteering import METHODS
    from recon_opt.solver.params import OrderRows, SolveParams

    solve = sub.add_parser(
        "solve",
        help="solve a recon instance or an orienteering benchmark file",
        description="Solve a recon instance (JSON from 'survey --out'), a classic "
        "orienteering file (Tsiligirides/Chao .txt, OPLib .oplib) or a team orienteering "
        "file (Chao-Golden-Wasil TOP .txt, --format top: one path per vehicle) within a "
        "time bound.",
    )
    solve.add_argument("file", type=Path, help="the instance file")
    solve.add_argument(
        "--format",
        choices=tuple(READERS),
        help="file format (default: from the suffix: .json recon, .txt op, .oplib oplib; "
        "top: a team orienteering file)",
    )
    solve.add_argument(
        "--method",
        choices=tuple(METHODS),
        default="auto",
        help="auto (heuristic, then the MIP warm-started by it; default), mip, heuristic",
    )
    time_limit_arg(solve, "wall-clock seconds")
    iterations_arg(solve)
    objective_arg(solve)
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
    solve.set_defaults(func=run)


def _format(path: Path, given: str | None) -> str:
    if given is not None:
        return given
    suffix = path.suffix.lower()
    if suffix not in _SUFFIXES:
        names = "|".join(READERS)
        raise ReconInputError(
            f"cannot tell the format of {str(path)!r} from its name: pass --format {names}"
        )
    return _SUFFIXES[suffix]


def problem_of(args: argparse.Namespace) -> OrienteeringProblem | ReconInstance:
    """The problem in ``args.file``, read by its format."""
    fmt = _format(args.file, args.format)
    if not args.file.exists():
        raise ReconInputError(f"file {str(args.file)!r} does not exist")
    return READERS[fmt](args.file)


def run(args: argparse.Namespace) -> int:
    from recon_opt.formats.documents import result_to_dict
    from recon_opt.models import Incumbent

    problem = problem_of(args)
    fmt = _format(args.file, args.format)

    def progress(point: Incumbent) -> None:
        bound = "∞" if math.isinf(point.bound) else f"{point.bound:,.3f}"
        print(f"[{point.time:7.2f} s] incumbent {point.value:,.3f}  bound {bound}", file=sys.stderr)

    result = solve_as_asked(problem, args, on_best=None if args.json else progress)
    if args.json:
        print(dumps(result_to_dict(result, ids=fmt == "recon")))
    else:
        print(result.summary())
    if args.stop.is_set():
        return INTERRUPTED_EXIT
    return 0 if result.status.has_solution else 1
