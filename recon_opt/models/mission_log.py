"""What a mission did: legs, rounds, replans and the outcome."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from recon_opt.models.grid import Cell
from recon_opt.models.result import SolveStatus
from recon_opt.models.risk_report import RiskReport
from recon_opt.models.sonar import DEFAULT_SONAR_RANGE_M

__all__ = ["Leg", "MissionLog", "Outcome", "Phase", "Replan", "RoundRecord", "RoundStatus"]


class Phase(Enum):
    """What the vehicle was doing on a leg."""

    SURVEY = "survey"
    """Phase 1, the lawnmower, or a fallback column survey."""
    PLAN = "plan"
    """Phase 2, executing a plan."""
    CONFIRM = "confirm"
    """Phase 3, traversing a candidate corridor."""
    COVERAGE = "coverage"
    """A baseline's coverage pattern."""


class Outcome(Enum):
    """How a mission ended."""

    CORRIDOR = "corridor"
    NO_PASSAGE = "no_passage"
    ENDURANCE = "endurance"
    INTERRUPTED = "interrupted"
    """A signal stopped the mission before a decision; the log holds what was flown."""


@dataclass(frozen=True, slots=True)
class Leg:
    """A straight leg between two cell centres and the cells it observed for the first time."""

    start: Cell
    end: Cell
    length_m: float
    phase: Phase
    round: int
    observed: tuple[Cell, ...]


class RoundStatus(Enum):
    """How a phase-2 round ended: its solve's status, or a barrier check or path attempt instead
    of a plan."""

    OPTIMAL = "OPTIMAL"
    FEASIBLE = "FEASIBLE"
    """Also a greedy round (one waypoint, no proof)."""
    TIME_LIMIT = "TIME_LIMIT"
    INTERRUPTED = "INTERRUPTED"
    INFEASIBLE = "INFEASIBLE"
    ERROR = "ERROR"
    BARRIER = "BARRIER"
    """The round checked a barrier instead of planning."""
    PATH = "PATH"
    """The round attempted the likeliest path instead of planning (the path search)."""

    @classmethod
    def of(cls, status: SolveStatus) -> RoundStatus:
        """The round status of a solve status."""
        return cls(status.value)


@dataclass(frozen=True, slots=True)
class RoundRecord:
    """One phase-2 round: the instance it planned and what the solver said."""

    round: int
    waypoints: int
    hypotheses: int
    status: RoundStatus
    objective: float
    bound: float | None
    gap: float | None
    planning_time_s: float
    plan: tuple[Cell, ...]
    note: str = ""


@dataclass(frozen=True, slots=True)
class Replan:
    """A plan abandoned, and why."""

    round: int
    cause: str
    cell: Cell


@dataclass(frozen=True, slots=True)
class MissionLog:
    """Everything a mission did and how it ended.

    Parameters
    ----------
    method
        The planner (``auto``, ``mip``, ``heuristic``, ``greedy``) or baseline (``full``,
        ``seebyte``, ``oracle``).
    n, side_m
        The grid.
    legs
        Every leg in order.
    rounds
        The phase-2 rounds.
    replans
        The plans abandoned.
    outcome
        How it ended.
    corridor
        The confirmed corridor's vertices (with ``CORRIDOR``), else empty.
    corridor_cells
        Every cell the corridor touches.
    corridor_length_m
        Its length.
    observed_fraction
        Fraction of the area observed at the end.
    phase3_attempts
        How many candidate corridors were attempted: traversed in phase 3 (the last one
        confirmed), or with the path search its rounds of status ``PATH`` (a probed attempt
        among them; the corridor known flat that confirms one is not counted again).
    known_corridor
        After a confirmed corridor: the turning points of the shortest corridor (fewest
        cells, 4-connected) through cells known flat at the end — what a ship would take,
        often shorter than the one confirmed; else empty.
    known_corridor_length_m
        Its length.
    sonar_range_m
        Metres each side of the track the vehicle's sonar observed.
    wall_time_s
        Seconds from start to end.
    risk
        In the general world (SPEC §9), its risk account; None in the two-class world.
    flown_phase1
        What phase 1 flew, ``lawnmower`` or ``none``: a planner's mission's and an oracle's
        (None: a coverage baseline's pattern, a fleet's vehicle's share of the lawnmower).
    """

    method: str
    n: int
    side_m: float
    legs: tuple[Leg, ...]
    rounds: tuple[RoundRecord, ...]
    replans: tuple[Replan, ...]
    outcome: Outcome
    corridor: tuple[Cell, ...] = ()
    corridor_cells: tuple[Cell, ...] = ()
    corridor_length_m: float = 0.0
    observed_fraction: float = 0.0
    phase3_attempts: int = 0
    known_corridor: tuple[Cell, ...] = ()
    known_corridor_length_m: float = 0.0
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M
    wall_time_s: float = field(default=0.0, compare=False)
    risk: RiskReport | None = None
    flown_phase1: str | None = None

    @property
    def distance_m(self) -> float:
        """Total distance travelled in metres."""
        return float(sum(leg.length_m for leg in self.legs))

    @property
    def planning_time_s(self) -> float:
        """Total time spent planning."""
        return float(sum(r.planning_time_s for r in self.rounds))

    def distance_by_phase(self) -> dict[str, float]:
        """Distance travelled in each phase."""
        out: dict[str, float] = {}
        for leg in self.legs:
            out[leg.phase.value] = out.get(leg.phase.value, 0.0) + leg.length_m
        return out
