"""What the commands share: the exit status of a stop, strict JSON, outputs checked before the
work starts, the map they save, and figures drawn without a screen."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from recon_opt.models import Seabed

__all__ = ["INTERRUPTED_EXIT", "dumps", "figure_arg", "save_map", "use_agg"]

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
