"""The sonar of the general world (SPEC §9.2): class readings that may be wrong, mines it may miss.

A pass over a cell of true class ``i`` reads class ``j`` with probability ``confusion[i, j]``
and reports a detection with probability ``detection[i]`` if a mine is there, ``false_alarm[i]``
if none is. Passes are independent given the truth.

The defaults (:meth:`Sensor.default`) are a documented reading, not measurements of one sonar:
classification and detection are best on flat seabed and worst on complex seabed, where clutter
hides mines and raises false alarms, as the MCM literature reports qualitatively (D. P. Williams,
ICRA 2010: detection depends on range and seabed type; J. McMahon et al.: seabed-dependent false
positives). A class is confused mostly with its neighbours in the order F, R, M, C, as seabeds
grade. ``docs/general.md`` lists the values and the reasoning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from recon_opt.models.classes import N_CLASSES, TODAYS_MINES, SeabedClass, check_class_vector
from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import frozen_array

__all__ = [
    "DEFAULT_MAX_RISK",
    "DEFAULT_PASS_CAP",
    "Sensing",
    "Sensor",
    "check_max_risk",
    "check_pass_cap",
]

DEFAULT_PASS_CAP = 4
"""Passes over one cell at most: a first look and up to three more (SPEC §9.4's ``K``, the more
passes a proof allows for, is this cap less the passes so far). More looks at one spot rarely
pay in practice: a contact that three passes could not resolve is left to a diver or an ROV."""

DEFAULT_MAX_RISK = 0.05
"""The acceptable risk ``r*`` by default: one chance in twenty that an accepted corridor holds
an undetected mine."""


def check_max_risk(value: object) -> float:
    """``r*``: a number in [0, 1).

    Examples
    --------
    >>> check_max_risk(0.1)
    0.1
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ReconInputError(f"max risk must lie in [0, 1), got {value!r}")
    if not (math.isfinite(value) and 0.0 <= value < 1.0):
        raise ReconInputError(f"max risk must lie in [0, 1), got {value!r}")
    return float(value)


def check_pass_cap(value: object) -> int:
    """The passes over one cell at most: a whole number >= 1."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ReconInputError(f"the pass cap must be a whole number >= 1, got {value!r}")
    return value


def check_look_worth(value: object) -> float:
    """Metres of travel a fall of 0.01 in a corridor's risk is worth: a finite number >= 0."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ReconInputError(f"look worth must be metres >= 0, got {value!r}")
    if not (math.isfinite(value) and value >= 0.0):
        raise ReconInputError(f"look worth must be metres >= 0, got {value!r}")
    return float(value)


_DEFAULT_CONFUSION = (
    (0.90, 0.07, 0.02, 0.01),
    (0.08, 0.80, 0.10, 0.02),
    (0.02, 0.10, 0.78, 0.10),
    (0.01, 0.02, 0.12, 0.85),
)
_DEFAULT_DETECTION = (0.95, 0.85, 0.70, 0.50)
_DEFAULT_FALSE_ALARM = (0.01, 0.03, 0.05, 0.10)


@dataclass(frozen=True, slots=True, eq=False)
class Sensor:
    """A sonar's errors, per true seabed class.

    Parameters
    ----------
    confusion
        4 × 4 matrix, ``confusion[i][j]`` the chance of reading class ``j`` over class ``i``;
        each row sums to 1.
    detection
        Per class, the chance that a pass reports a mine that is there.
    false_alarm
        Per class, the chance that a pass reports a mine that is not there.

    Examples
    --------
    >>> s = Sensor.perfect()
    >>> s.confusion.tolist()[0], s.detection.tolist(), s.is_perfect
    ([1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0], True)
    """

    confusion: NDArray[np.float64]
    detection: NDArray[np.float64]
    false_alarm: NDArray[np.float64]

    def __post_init__(self) -> None:
        rows = self.confusion
        if isinstance(rows, np.ndarray):
            rows = rows.tolist()
        if isinstance(rows, str) or not hasattr(rows, "__len__") or len(rows) != N_CLASSES:
            raise ReconInputError("confusion must be a 4 × 4 matrix (one row per true class)")
        matrix = [
            check_class_vector(row, f"confusion row {cls.name.lower()}", total=1.0)
            for cls, row in zip(SeabedClass, rows, strict=True)
        ]
        for name in ("detection", "false_alarm"):
            values = getattr(self, name)
            values = values.tolist() if isinstance(values, np.ndarray) else values
            object.__setattr__(self, name, frozen_array(check_class_vector(values, name), float))
        object.__setattr__(self, "confusion", frozen_array(matrix, float))
        for cls in SeabedClass:
            d, f = self.detection[cls], self.false_alarm[cls]
            if not d > f:
                raise ReconInputError(
                    f"detection must exceed false_alarm on every class: on "
                    f"{cls.name.lower()}, detection {d:g} <= false_alarm {f:g}"
                )

    @classmethod
    def perfect(cls) -> Sensor:
        """One look tells the truth: the identity matrix, every mine detected, no false alarm."""
        return cls(np.eye(N_CLASSES), np.ones(N_CLASSES), np.zeros(N_CLASSES))

    @classmethod
    def default(cls) -> Sensor:
        """The documented default sonar (see the module's docstring)."""
        return cls(
            np.array(_DEFAULT_CONFUSION),
            np.array(_DEFAULT_DETECTION),
            np.array(_DEFAULT_FALSE_ALARM),
        )

    @property
    def is_perfect(self) -> bool:
        """Whether one look tells the class and the mine for certain."""
        return bool(
            np.array_equal(self.confusion, np.eye(N_CLASSES))
            and np.all(self.detection == 1.0)
            and np.all(self.false_alarm == 0.0)
        )

    def to_dict(self) -> dict[str, list[list[float]] | list[float]]:
        """The sensor as plain lists, as a sensor file holds it."""
        return {
            "confusion": self.confusion.tolist(),
            "detection": self.detection.tolist(),
            "false_alarm": self.false_alarm.tolist(),
        }

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sensor):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, k), getattr(other, k))
            for k in ("confusion", "detection", "false_alarm")
        )

    def __hash__(self) -> int:
        return hash(
            tuple(getattr(self, k).tobytes() for k in ("confusion", "detection", "false_alarm"))
        )


@dataclass(frozen=True, slots=True)
class Sensing:
    """How a vehicle senses the general world and what it must decide (SPEC §9).

    Parameters
    ----------
    sensor
        The sonar's errors; default :meth:`Sensor.perfect`.
    mine_density
        The prior chance of a mine per class, as the threat assessment gives it (the truth's
        mines are drawn from the same); default :data:`~recon_opt.models.classes.TODAYS_MINES`.
    max_risk
        ``r*``, the acceptable risk of an accepted corridor; default :data:`DEFAULT_MAX_RISK`.
    pass_cap
        Passes over one cell at most; default :data:`DEFAULT_PASS_CAP`.
    look_worth_m
        Metres of travel that a fall of 0.01 in an accepted corridor's risk is worth: once a
        corridor is within ``r*``, its cells are looked at again while a look's fall in its
        risk (if the pass is quiet) is worth the metres to fly it; default 0 (a corridor is
        accepted the moment it is within ``r*``).

    The defaults are the two-class world of SPEC §1: one look decides a cell.
    """

    sensor: Sensor = field(default_factory=Sensor.perfect)
    mine_density: tuple[float, float, float, float] = TODAYS_MINES
    max_risk: float = DEFAULT_MAX_RISK
    pass_cap: int = DEFAULT_PASS_CAP
    look_worth_m: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.sensor, Sensor):
            raise ReconInputError(f"sensor must be a Sensor, got {type(self.sensor).__name__}")
        rho = check_class_vector(self.mine_density, "mine density")
        object.__setattr__(self, "mine_density", rho)
        check_max_risk(self.max_risk)
        check_pass_cap(self.pass_cap)
        object.__setattr__(self, "look_worth_m", check_look_worth(self.look_worth_m))

    def clear_level(self, n: int) -> float:
        """``τ``: the mine chance at or below which a cell is cleared on an ``n × n`` grid,
        ``1 − (1 − r*)^(1 / 2n)``, so that any corridor of at most ``2n`` cleared cells is
        within ``r*``."""
        return float(-math.expm1(math.log1p(-self.max_risk) / (2 * n))) + 0.0  # no −0
