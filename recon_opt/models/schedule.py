"""Timed plans: happenings, windows, rendezvous, and the schedule the temporal LP returns."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

from recon_opt.models.errors import ReconInputError
from recon_opt.models.result import SolveStatus

__all__ = ["Happening", "Rendezvous", "Schedule", "Separation", "Window"]


class Happening(Enum):
    """Which end of a leg."""

    START = "start"
    END = "end"


def _check_bounds(name: str, earliest: float | None, latest: float | None) -> None:
    for label, v in (("earliest", earliest), ("latest", latest)):
        if v is not None and not math.isfinite(v):
            raise ReconInputError(f"{name}: {label} must be finite, got {v}")
    if earliest is None and latest is None:
        raise ReconInputError(f"{name}: give an earliest time, a latest time, or both")


@dataclass(frozen=True, slots=True)
class Window:
    """A window on one happening: leg ``leg`` of ``vehicle`` starts (or ends) in it."""

    vehicle: str
    leg: int
    happening: Happening
    earliest: float | None = None
    latest: float | None = None
    name: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            object.__setattr__(
                self, "name", f"window {self.vehicle}[{self.leg}].{self.happening.value}"
            )
        _check_bounds(self.name, self.earliest, self.latest)


@dataclass(frozen=True, slots=True)
class Rendezvous:
    """Two vehicles' happenings, both inside one common window (e.g. surfacing together)."""

    a: tuple[str, int, Happening]
    b: tuple[str, int, Happening]
    earliest: float | None = None
    latest: float | None = None
    max_apart: float | None = None
    """How far apart the two may be in time (None: anywhere in the window)."""
    name: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            object.__setattr__(
                self, "name", f"rendezvous {self.a[0]}[{self.a[1]}]~{self.b[0]}[{self.b[1]}]"
            )
        _check_bounds(self.name, self.earliest, self.latest)
        if self.max_apart is not None and not (
            math.isfinite(self.max_apart) and self.max_apart >= 0
        ):
            raise ReconInputError(f"{self.name}: max_apart must be >= 0, got {self.max_apart}")


@dataclass(frozen=True, slots=True)
class Separation:
    """Two happenings of different vehicles that interfere (both touch one fact or fluent):
    ``after`` at least ``gap`` later than ``before`` (PDDL 2.1's ε separation across
    vehicles)."""

    before: tuple[str, int, Happening]
    after: tuple[str, int, Happening]
    gap: float
    name: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            a, b = self.before, self.after
            object.__setattr__(
                self, "name", f"separation {a[0]}[{a[1]}].{a[2].value}<{b[0]}[{b[1]}].{b[2].value}"
            )
        if not (math.isfinite(self.gap) and self.gap >= 0):
            raise ReconInputError(f"{self.name}: gap must be >= 0, got {self.gap}")


@dataclass(frozen=True, slots=True)
class Schedule:
    """Start times of every vehicle's legs, or the constraints that make it impossible.

    Parameters
    ----------
    status
        ``OPTIMAL`` or ``INFEASIBLE`` (or ``ERROR``).
    starts
        Per vehicle, the start time of each leg.
    durations
        Per vehicle, each leg's duration.
    makespan
        Latest end of any leg.
    conflicts
        With ``INFEASIBLE``: the names of an irreducible set of constraints in conflict.
    runtime
        Seconds.
    """

    status: SolveStatus
    starts: dict[str, tuple[float, ...]] = field(default_factory=dict)
    durations: dict[str, tuple[float, ...]] = field(default_factory=dict)
    makespan: float = math.nan
    conflicts: tuple[str, ...] = ()
    runtime: float = 0.0
