"""``recon-opt solve``: a recon instance or an orienteering benchmark file, within a time bound."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from recon_opt.cli.shared import INTERRUPTED_EXIT, dumps

__all__ = ["add_parser"]


def add_parser(sub: Any) -> None:
    from recon_opt.options.solve import add_solve_options

    solve = sub.add_parser(
        "solve",
        help="solve a recon instance or an orienteering benchmark file",
        description="Solve a recon instance (JSON from 'survey --out'), a classic "
        "orienteering file (Tsiligirides/Chao .txt, OPLib .oplib) or a team orienteering "
        "file (Chao-Golden-Wasil TOP .txt, --format top: one path per vehicle) within a "
        "time bound.",
    )
    add_solve_options(solve)
    solve.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from recon_opt.formats.documents import result_to_dict
    from recon_opt.models import Incumbent
    from recon_opt.options.solve import problem_format, problem_of, solve_as_asked

    problem = problem_of(args)
    fmt = problem_format(args.file, args.format)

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
