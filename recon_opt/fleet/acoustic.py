"""Acoustic messages between surfacings: each vehicle sends the class of every cell it observes,
one message per modem slot, to every vehicle then within range; each receiver merges what
arrives.

A message is sent when its cell was observed (the end of the leg that observed it) or, with
the modem busy, one slot (:attr:`~recon_opt.models.acoustic.Modem.interval_s`) after the
vehicle's previous message.  Each receiver hears it if the two vehicles are within the modem's
range at that moment (where each was along its leg then) and a seeded draw does not lose it;
every message's fate at every receiver is logged.  Vehicles are flown in the order of their
clocks (:func:`~recon_opt.fleet.path_search.fly_fleet_paths`), so a receiver merges, before its
next leg, what was sent to it up to its clock: by then the sender has flown past that moment.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence

import numpy as np

from recon_opt.fleet.vehicle import FleetVehicle
from recon_opt.models import Cell
from recon_opt.models.acoustic import Message, Modem

__all__ = ["Channel", "position_at"]


def position_at(v: FleetVehicle, t: float) -> tuple[float, float]:
    """Where ``v`` was at time ``t`` (row and column, along the leg it was flying; where it
    stopped after its last leg, or its launch before its first)."""
    for leg, began in zip(reversed(v.legs), reversed(v.leg_clock), strict=True):
        if began <= t:
            seconds = leg.length_m / v.asset.speed_mps
            f = 1.0 if seconds <= 0 else min(1.0, (t - began) / seconds)
            (r0, c0), (r1, c1) = leg.start, leg.end
            return r0 + f * (r1 - r0), c0 + f * (c1 - c0)
    return float(v.launch[0]), float(v.launch[1])


class Channel:
    """The fleet's acoustic channel: every vehicle's messages sent so far and where each
    receiver has read up to.

    Parameters
    ----------
    modem
        Every vehicle's modem.
    vehicles
        The fleet.
    seed
        Seeds the draws of lost messages.
    """

    def __init__(self, modem: Modem, vehicles: Sequence[FleetVehicle], seed: int):
        self.modem, self.vehicles = modem, list(vehicles)
        k = len(vehicles)
        self.rng = np.random.default_rng([seed, 17])
        self.sent: list[list[tuple[float, Cell]]] = [[] for _ in range(k)]
        self.posted = [0] * k
        self.read = [[0] * k for _ in range(k)]
        self.ahead: set[int] = set()
        self.log: list[Message] = []

    def post(self, k: int) -> None:
        """Send what vehicle ``k`` observed on its legs since it last posted."""
        v, sent = self.vehicles[k], self.sent[k]
        for leg, began in zip(v.legs[self.posted[k] :], v.leg_clock[self.posted[k] :], strict=True):
            ended = began + leg.length_m / v.asset.speed_mps
            for cell in leg.observed:
                t = ended if not sent else max(ended, sent[-1][0] + self.modem.interval_s)
                sent.append((t, cell))
        self.posted[k] = len(v.legs)

    def post_ahead(self, k: int) -> None:
        """Send now everything vehicle ``k`` observed, flown ahead of the others (a lead,
        :mod:`~recon_opt.fleet.lead`): each message is read only once a receiver's clock has
        reached its time."""
        self.post(k)
        self.ahead.add(k)

    def pooled(self, t: float) -> None:
        """The fleet has pooled at time ``t`` what it knows: every message sent so far is read
        (it would tell nothing), unlogged; those of a vehicle flown ahead only up to ``t``."""
        for k in range(len(self.vehicles)):
            self.read[k] = [
                bisect.bisect_right(sent, t, key=lambda m: m[0]) if j in self.ahead else len(sent)
                for j, sent in enumerate(self.sent)
            ]

    def deliver(self, k: int) -> None:
        """Vehicle ``k`` merges what was sent to it up to its clock; raise
        :class:`~recon_opt.fleet.vehicle.DecidedError` if what it then knows decides
        (:meth:`~recon_opt.fleet.vehicle.FleetVehicle.decide_on`)."""
        v = self.vehicles[k]
        heard: list[Cell] = []
        for j, sender in enumerate(self.vehicles):
            if j == k:
                continue
            messages, i = self.sent[j], self.read[k][j]
            while i < len(messages) and messages[i][0] <= v.clock:
                t, cell = messages[i]
                i += 1
                apart = math.dist(position_at(sender, t), position_at(v, t)) * v.seabed.cell_m
                if apart > self.modem.range_m:
                    fate = "out of range"
                elif self.rng.random() < self.modem.loss:
                    fate = "lost"
                else:
                    fate = "received"
                    heard.append(cell)
                self.log.append(Message(t, sender.asset.name, v.asset.name, cell, fate))
            self.read[k][j] = i
        new = [c for c in dict.fromkeys(heard) if v.knowledge.unknown_mask[c]]
        if not new:
            return
        v.knowledge = v.knowledge.observe(new, v.seabed)
        v.decide_on(new)
