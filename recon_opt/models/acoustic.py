"""Acoustic messages between a fleet's vehicles under water: the modem and what it carried."""

from __future__ import annotations

import math
from dataclasses import dataclass

from recon_opt.models.errors import ReconInputError
from recon_opt.models.grid import Cell

__all__ = ["DEFAULT_MODEM_RANGE_M", "DEFAULT_MODEM_RATE", "MESSAGE_FATES", "Message", "Modem"]

DEFAULT_MODEM_RANGE_M = 1500.0
"""Range of an acoustic modem in metres (commercial AUV modems reach 1–6 km)."""
DEFAULT_MODEM_RATE = 6.0
"""Messages a modem sends per minute (a cell's class is a few bytes; a modem's slots of
seconds, shared by the fleet, limit it)."""

MESSAGE_FATES = ("received", "lost", "out of range")
"""What became of a message at a receiver: merged into what it knows, lost on the way (with
the modem's loss rate), or sent while the receiver was beyond the range."""


@dataclass(frozen=True, slots=True)
class Modem:
    """Every vehicle's acoustic modem.

    Parameters
    ----------
    range_m
        Metres within which a message can be received; default :data:`DEFAULT_MODEM_RANGE_M`.
    per_minute
        Messages a vehicle sends per minute (one cell's class each), in the order it observed
        the cells; default :data:`DEFAULT_MODEM_RATE`.
    loss
        Chance that a message in range is lost at a receiver, in [0, 1]; default 0.
    """

    range_m: float = DEFAULT_MODEM_RANGE_M
    per_minute: float = DEFAULT_MODEM_RATE
    loss: float = 0.0

    def __post_init__(self) -> None:
        for name, what in (("range_m", "range (m)"), ("per_minute", "messages per minute")):
            value = getattr(self, name)
            ok = isinstance(value, int | float) and not isinstance(value, bool)
            if not (ok and math.isfinite(value) and value > 0):
                raise ReconInputError(f"modem {what} must be a positive number, got {value!r}")
        loss = self.loss
        if not (isinstance(loss, int | float) and not isinstance(loss, bool) and 0 <= loss <= 1):
            raise ReconInputError(f"modem loss must be a chance in [0, 1], got {loss!r}")

    @property
    def interval_s(self) -> float:
        """Seconds between two messages of one vehicle."""
        return 60.0 / self.per_minute


@dataclass(frozen=True, slots=True)
class Message:
    """One acoustic message at one receiver.

    Parameters
    ----------
    time_s
        When it was sent.
    sender, receiver
        The vehicles, by name.
    cell
        The cell whose class it carried.
    fate
        One of :data:`MESSAGE_FATES`.
    """

    time_s: float
    sender: str
    receiver: str
    cell: Cell
    fate: str
