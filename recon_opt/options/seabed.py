"""The seabed the options describe: a generated one (seed, size, flat fraction, correlation) or
a map file, and where it came from, for the mission log."""

from __future__ import annotations

import argparse
from typing import Any

from recon_opt.models import ReconInputError, Seabed
from recon_opt.options.arguments import GENERATOR_DEFAULTS

__all__ = ["make_seabed", "seabed_source"]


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
        given = [k for k, d in GENERATOR_DEFAULTS.items() if getattr(args, k) != d]
        if given:
            raise ReconInputError(
                f"--{given[0]} cannot be given with --map: the map sets the seabed"
            )
        return read_seabed(args.map, args.side)
    if isinstance(args.n, int) and args.n >= 3 and 0 <= args.flat <= 1:
        from recon_opt.world.sizes import check_hypotheses_fit, check_waypoints_fit

        # its survey columns hold about flat · n anchors each, and the first round's
        # waypoints are some of the cells the lawnmower left unknown
        check_hypotheses_fit([(args.flat * args.n) ** 2] * 2, args.n)
        check_waypoints_fit(args.n * (args.n - 3))
    return random_seabed(args.n, args.flat, args.corr, args.seed, args.side)
