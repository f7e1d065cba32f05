"""A fleet: its assets, the surfacing rendezvous that share knowledge, and what the fleet flew."""

from __future__ import annotations

import math
from dataclasses import dataclass

from recon_opt.models.acoustic import MESSAGE_FATES, Message
from recon_opt.models.corridor import Corridor
from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import Cell
from recon_opt.models.mission_log import MissionLog, Outcome, RoundRecord
from recon_opt.models.risk_report import RiskReport
from recon_opt.models.sonar import DEFAULT_SONAR_RANGE_M, check_sonar_range

__all__ = [
    "DEFAULT_ENDURANCE_M",
    "DEFAULT_RENDEZVOUS_EVERY_S",
    "DEFAULT_SPEED_MPS",
    "DEFAULT_WINDOW_S",
    "Asset",
    "Decision",
    "FleetLog",
    "Surfacing",
    "default_period",
]

DEFAULT_SPEED_MPS = 1.5
"""An AUV's cruising speed, about three knots."""
DEFAULT_ENDURANCE_M = 100_000.0
"""Distance a vehicle can travel, in metres."""
DEFAULT_RENDEZVOUS_EVERY_S = 1800.0
"""Period of the surfacing windows, in seconds, per vehicle beyond the first (a fleet of
two surfaces every 30 minutes, of three every hour: the medians of 10 seabeds in the README,
"Fleet missions", chose it)."""
DEFAULT_WINDOW_S = 300.0
"""How long a surfacing window stays open, in seconds, for the default period of 1800 s:
a sixth of the period."""


def default_period(vehicles: int) -> float:
    """The default period of the surfacing windows of a fleet of ``vehicles``."""
    return DEFAULT_RENDEZVOUS_EVERY_S * max(1, vehicles - 1)


def _positive(value: object, what: str) -> float:
    ok = isinstance(value, int | float) and not isinstance(value, bool)
    if not (ok and math.isfinite(float(value)) and float(value) > 0):  # type: ignore[arg-type]
        raise ReconInputError(f"{what} must be a positive number, got {value!r}")
    return float(value)  # type: ignore[arg-type]


@dataclass(frozen=True, slots=True)
class Asset:
    """One vehicle of a fleet.

    Parameters
    ----------
    name
        Its name (unique in the fleet).
    speed_mps
        Cruising speed in metres per second; default :data:`DEFAULT_SPEED_MPS`.
    endurance_m
        Distance it can travel; default :data:`DEFAULT_ENDURANCE_M`.
    start
        Its launch cell, or None (default): a corner of the area for the path search
        (:func:`~recon_opt.fleet.path_search.launches`), the start of its share of the
        lawnmower for team rounds.
    sonar_range_m
        Metres each side of its track its sonar observes; default
        :data:`~recon_opt.models.sonar.DEFAULT_SONAR_RANGE_M` (checked against the area
        when it flies).
    """

    name: str
    speed_mps: float = DEFAULT_SPEED_MPS
    endurance_m: float = DEFAULT_ENDURANCE_M
    start: Cell | None = None
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M

    def __post_init__(self) -> None:
        if not (isinstance(self.name, str) and self.name.strip()):
            raise ReconInputError(f"a vehicle's name must be a non-empty text, got {self.name!r}")
        who = f"vehicle {self.name!r}"
        object.__setattr__(self, "speed_mps", _positive(self.speed_mps, f"{who}: speed"))
        object.__setattr__(self, "endurance_m", _positive(self.endurance_m, f"{who}: endurance"))
        sonar = check_sonar_range(self.sonar_range_m, name=f"{who}: sonar range")
        object.__setattr__(self, "sonar_range_m", sonar)
        s = self.start
        if s is not None and not (
            isinstance(s, tuple)
            and len(s) == 2
            and all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in s)
        ):
            raise ReconInputError(f"{who}: start must be a cell [row, col], got {s!r}")


@dataclass(frozen=True, slots=True)
class Surfacing:
    """A surfacing rendezvous: when and where the fleet met, and whether it exchanged.

    Parameters
    ----------
    time_s
        When every vehicle was on the surface (the exchange's time).
    place
        The rendezvous cell.
    window
        The window it was planned in, ``(opens, closes)`` in seconds.
    who
        The vehicles that surfaced, by name.
    exchanged
        Whether the exchange of knowledge worked (False: lost).
    legs
        Per vehicle (in fleet order), how many legs it had flown when it surfaced.
    places
        Per vehicle, where it surfaced, for a fleet that surfaces in place (each where it is,
        talking by radio); empty when every vehicle surfaced at ``place``.
    """

    time_s: float
    place: Cell
    window: tuple[float, float]
    who: tuple[str, ...]
    exchanged: bool
    legs: tuple[int, ...]
    places: tuple[Cell, ...] = ()

    @property
    def where(self) -> tuple[Cell, ...]:
        """Per vehicle, where it surfaced."""
        return self.places or tuple(self.place for _ in self.who)


@dataclass(frozen=True, slots=True)
class Decision:
    """When and how a fleet decided, and which vehicle did (None: the pooled knowledge at a
    rendezvous)."""

    time_s: float
    outcome: Outcome
    vehicle: int | None = None
    corridor: Corridor | None = None


@dataclass(frozen=True, slots=True)
class FleetLog:
    """Everything a fleet did and how its mission ended.

    Parameters
    ----------
    method
        The planner.
    assets
        The fleet.
    vehicles
        Per asset, what it flew, as a single vehicle's log: its legs, its own path of each
        plan it flew, its replans; outcome and corridor are the fleet's.
    rounds
        Every planning round once: a team round (its record's plan the first vehicle's
        path, its note who planned), or one vehicle's replan alone.
    leg_starts
        Per asset, the start time of each of its legs in seconds, from the temporal LP.
    surfacings
        Every rendezvous in order.
    outcome
        How the mission ended.
    makespan_s
        Time from the start to the decision, the vehicles moving in parallel.
    observed_fraction
        Fraction of the area observed by any vehicle at the end.
    wall_time_s
        Seconds the simulation took.
    risk
        In the general world (SPEC §9), the risk account of what the deciding vehicle knew
        (the first vehicle's without a decision by one); None in the two-class world.
    messages
        With acoustic messages, each message's fate at each receiver until the decision.
    lead_alone
        Whether the first vehicle flew the single vehicle's mission alone
        (:mod:`~recon_opt.fleet.lead`).
    """

    method: str
    assets: tuple[Asset, ...]
    vehicles: tuple[MissionLog, ...]
    rounds: tuple[RoundRecord, ...]
    leg_starts: tuple[tuple[float, ...], ...]
    surfacings: tuple[Surfacing, ...]
    outcome: Outcome
    makespan_s: float
    observed_fraction: float
    wall_time_s: float = 0.0
    risk: RiskReport | None = None
    messages: tuple[Message, ...] = ()
    lead_alone: bool = False

    @property
    def idle_s(self) -> tuple[float, ...]:
        """Per vehicle, the seconds before the decision it did not fly: waiting for a window
        with its work done, or done before the others."""
        return tuple(
            max(0.0, self.makespan_s - v.distance_m / a.speed_mps)
            for a, v in zip(self.assets, self.vehicles, strict=True)
        )

    @property
    def message_fates(self) -> dict[str, int]:
        """How many acoustic messages met each fate of
        :data:`~recon_opt.models.acoustic.MESSAGE_FATES`, counted at each receiver."""
        return {fate: sum(m.fate == fate for m in self.messages) for fate in MESSAGE_FATES}

    @property
    def distance_m(self) -> float:
        """The fleet's total distance in metres."""
        return float(sum(v.distance_m for v in self.vehicles))

    @property
    def replans(self) -> int:
        """Plans abandoned, over the fleet."""
        return sum(len(v.replans) for v in self.vehicles)

    @property
    def planning_time_s(self) -> float:
        """Seconds spent planning, over the fleet."""
        return float(sum(r.planning_time_s for r in self.rounds))

    @property
    def corridor(self) -> tuple[Cell, ...]:
        """The confirmed corridor's vertices (empty unless the outcome is a corridor)."""
        return self.vehicles[0].corridor
