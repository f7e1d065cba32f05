"""Pure data: frozen, validated value objects. Imports nothing else from the package."""

from recon_opt.models.anchors import AnchorLayers, anchor_spacing
from recon_opt.models.corridor import Corridor
from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import DEFAULT_SIDE_M, Cell, CellState, Knowledge, Seabed
from recon_opt.models.hypothesis import Hypothesis, HypothesisStatus
from recon_opt.models.instance import ReconInstance, Waypoint, cell_centre, waypoint_id
from recon_opt.models.mission_log import (
    Leg,
    MissionLog,
    Outcome,
    Phase,
    Replan,
    RoundRecord,
    RoundStatus,
)
from recon_opt.models.problem import EndRule, Objective, OrienteeringProblem, Vehicle
from recon_opt.models.result import Incumbent, SolveResult, SolveStatus
from recon_opt.models.schedule import Happening, Rendezvous, Schedule, Separation, Window
from recon_opt.models.sonar import (
    DEFAULT_SONAR_RANGE_M,
    check_sonar_range,
    predated_sonar_range,
)

__all__ = [
    "DEFAULT_SIDE_M",
    "DEFAULT_SONAR_RANGE_M",
    "AnchorLayers",
    "Cell",
    "CellState",
    "Corridor",
    "EndRule",
    "Happening",
    "Hypothesis",
    "HypothesisStatus",
    "Incumbent",
    "Knowledge",
    "Leg",
    "MissionLog",
    "Objective",
    "OrienteeringProblem",
    "Outcome",
    "Phase",
    "ReconInputError",
    "ReconInstance",
    "Rendezvous",
    "Replan",
    "RoundRecord",
    "RoundStatus",
    "Schedule",
    "Seabed",
    "Separation",
    "SolveResult",
    "SolveStatus",
    "Vehicle",
    "Waypoint",
    "Window",
    "anchor_spacing",
    "cell_centre",
    "check_sonar_range",
    "predated_sonar_range",
    "waypoint_id",
]
