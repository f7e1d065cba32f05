"""recon_opt: plan autonomous underwater reconnaissance for a safe corridor.

The data flows one way: seabed → survey → hypotheses → instance → solver → plan → schedule →
PDDL / mission.  The package's rooms, lowest layer first:

``models`` (pure data) · ``world`` (seabed, observation, hypotheses, corridors, barriers) and
``solver`` (the orienteering solver, objectives, the temporal LP) · ``formats`` (documents,
benchmark readers, tables, outputs) · ``mission`` (one vehicle's mission, baselines, audit) ·
``fleet`` (several vehicles) · ``pddl`` (export and check) · ``report`` (figures) · ``options``
(what a user asks for, made into configurations) · ``studies`` (sweeps on dask) · ``cli``.

The public API is importable from here; each name is loaded on first use, so that importing
the command line stays light (its signal handlers come before numpy, HiGHS and numba):

>>> import recon_opt
>>> p = recon_opt.OrienteeringProblem.from_node_prizes(
...     [[0, 2, 2], [2, 0, 3], [2, 3, 0]], [0, 4, 5], budget=4)
>>> r = recon_opt.solve(p, method="mip")
>>> r.status.value, r.objective
('OPTIMAL', 5.0)
"""

from __future__ import annotations

import importlib
import logging
from typing import TYPE_CHECKING, Any

__version__ = "0.3.0.dev6"
"""The package version; it changes whenever what an unset option means does, so that a study's
task key never names flights of two different defaults."""

logging.getLogger("recon_opt").addHandler(logging.NullHandler())

_HOMES: dict[str, str] = {
    # the orienteering solver
    "solve": "recon_opt.solver.orienteering",
    "METHODS": "recon_opt.solver.orienteering",
    "SolveParams": "recon_opt.solver.params",
    "Stop": "recon_opt.solver.stop",
    "StopFlag": "recon_opt.solver.stop",
    "MaxRuntime": "recon_opt.solver.stop",
    "MaxIterations": "recon_opt.solver.stop",
    "NoImprovement": "recon_opt.solver.stop",
    "GapReached": "recon_opt.solver.stop",
    "schedule": "recon_opt.solver.temporal_lp",
    # problems and results
    "OrienteeringProblem": "recon_opt.models",
    "Objective": "recon_opt.models",
    "EndRule": "recon_opt.models",
    "Vehicle": "recon_opt.models",
    "ReconInstance": "recon_opt.models",
    "SolveResult": "recon_opt.models",
    "SolveStatus": "recon_opt.models",
    "Seabed": "recon_opt.models",
    "Knowledge": "recon_opt.models",
    "MissionLog": "recon_opt.models",
    "ReconInputError": "recon_opt.models",
    # the world
    "random_seabed": "recon_opt.world.seabed",
    "seabed_from_ascii": "recon_opt.world.seabed",
    "seabed_from_array": "recon_opt.world.seabed",
    "flat_corridor_exists": "recon_opt.world.corridors",
    # missions
    "run_mission": "recon_opt.mission.loop",
    "run_phase1": "recon_opt.mission.loop",
    "MissionConfig": "recon_opt.mission.loop",
    "run_baseline": "recon_opt.mission.baselines",
    # fleets
    "run_fleet_mission": "recon_opt.fleet.flight",
    "FleetConfig": "recon_opt.fleet.flight",
    "read_fleet": "recon_opt.fleet.file",
    # readers and writers
    "read_seabed": "recon_opt.formats.documents",
    "read_instance": "recon_opt.formats.documents",
    "read_op": "recon_opt.formats.benchmarks",
    "read_oplib": "recon_opt.formats.benchmarks",
    "read_top": "recon_opt.formats.benchmarks",
    # PDDL
    "write_export": "recon_opt.pddl.export",
    "check_files": "recon_opt.pddl.check",
    # flying a logged mission again
    "MissionSpec": "recon_opt.options.replay",
    "fly": "recon_opt.options.replay",
}

__all__ = [
    "METHODS",
    "EndRule",
    "FleetConfig",
    "GapReached",
    "Knowledge",
    "MaxIterations",
    "MaxRuntime",
    "MissionConfig",
    "MissionLog",
    "MissionSpec",
    "NoImprovement",
    "Objective",
    "OrienteeringProblem",
    "ReconInputError",
    "ReconInstance",
    "Seabed",
    "SolveParams",
    "SolveResult",
    "SolveStatus",
    "Stop",
    "StopFlag",
    "Vehicle",
    "__version__",
    "check_files",
    "flat_corridor_exists",
    "fly",
    "random_seabed",
    "read_fleet",
    "read_instance",
    "read_op",
    "read_oplib",
    "read_seabed",
    "read_top",
    "run_baseline",
    "run_fleet_mission",
    "run_mission",
    "run_phase1",
    "schedule",
    "seabed_from_array",
    "seabed_from_ascii",
    "solve",
    "write_export",
]


def __getattr__(name: str) -> Any:
    """The public name ``name``, imported from its module on first use."""
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'recon_opt' has no attribute {name!r}")
    value = getattr(importlib.import_module(home), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_HOMES})


if TYPE_CHECKING:  # what the names are, for type checkers and editors
    from recon_opt.fleet.file import read_fleet
    from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
    from recon_opt.formats.benchmarks import read_op, read_oplib, read_top
    from recon_opt.formats.documents import read_instance, read_seabed
    from recon_opt.mission.baselines import run_baseline
    from recon_opt.mission.loop import MissionConfig, run_mission, run_phase1
    from recon_opt.models import (
        EndRule,
        Knowledge,
        MissionLog,
        Objective,
        OrienteeringProblem,
        ReconInputError,
        ReconInstance,
        Seabed,
        SolveResult,
        SolveStatus,
        Vehicle,
    )
    from recon_opt.options.replay import MissionSpec, fly
    from recon_opt.pddl.check import check_files
    from recon_opt.pddl.export import write_export
    from recon_opt.solver.orienteering import METHODS, solve
    from recon_opt.solver.params import SolveParams
    from recon_opt.solver.stop import (
        GapReached,
        MaxIterations,
        MaxRuntime,
        NoImprovement,
        Stop,
        StopFlag,
    )
    from recon_opt.solver.temporal_lp import schedule
    from recon_opt.world.corridors import flat_corridor_exists
    from recon_opt.world.seabed import random_seabed, seabed_from_array, seabed_from_ascii
