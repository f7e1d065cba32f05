"""The problem every solver takes: coverage or node prizes, a length term, an end rule, and
one vehicle or a team of them."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from recon_opt.models.checks import check_choice
from recon_opt.models.errors import ReconInputError
from recon_opt.models.instance import ReconInstance

__all__ = ["STEP_MARGIN", "EndRule", "Objective", "OrienteeringProblem", "Vehicle"]

STEP_MARGIN = 1e-3
"""The least share of an objective step that a MIP's proof keeps from the next multiple (see
:attr:`OrienteeringProblem.step_margin`)."""


class Objective(Enum):
    """What a path is worth (SPEC §4)."""

    COVERAGE = "coverage"
    """The values of the sets its nodes cover, each counted once, minus α · length: exact
    and linear (the default)."""
    MF = "mf"
    """The paper's metric (its Figure 8): each node's reward — the value of the sets it covers
    — decayed by the factor ``mf(v, w) = 1 − value(C(v) ∩ C(w)) / value(C(w))`` of every node
    ``v`` visited before it, minus α · length; order-dependent."""
    EXPECTED = "expected"
    """What the path is expected to be worth when it is abandoned at the first node where it
    stops (a recon plan at its first waypoint found flat): each node's reward — the value of
    the sets it covers first along the path — and the leg to it, ``reward − α · leg``,
    weighted by the chance that the path still runs when it sets out for it, the product of
    ``1 − abandon_chance`` over the nodes before it; order-dependent.  Not for closed tours
    or teams."""


class EndRule(Enum):
    """Where a path may end."""

    FREE = "free"
    """Anywhere (the recon rounds)."""
    FIXED = "fixed"
    """At a given end node (Tsiligirides and Chao instances)."""
    CLOSED = "closed"
    """Back at the start: a closed tour (OPLib instances)."""


@dataclass(frozen=True, slots=True)
class Vehicle:
    """One vehicle of a team: where its path starts and ends, and how long it may be.

    Parameters
    ----------
    start
        Its start node.
    end
        Its end rule; default :attr:`EndRule.FREE`.
    end_node
        Its end node when ``end`` is :attr:`EndRule.FIXED`.
    budget
        Bound on its path's length, or None (default).
    name
        A name for people (default: its position in the team, from 0).
    """

    start: int
    end: EndRule = EndRule.FREE
    end_node: int | None = None
    budget: float | None = None
    name: str = ""


def _abandon_chance(
    chance: ArrayLike | None, n: int, objective: Objective, end: EndRule
) -> NDArray[np.float64] | None:
    """A problem's ``abandon_chance``, checked (``n`` chances in [0, 1]) and read-only, or
    None; the expected objective needs it, on an open path."""
    checked = None
    if chance is not None:
        checked = np.array(chance, dtype=np.float64).reshape(-1)
        if checked.size != n:
            raise ReconInputError(f"abandon_chance has {checked.size} entries for {n} nodes")
        bad = np.flatnonzero(~((checked >= 0) & (checked <= 1)))
        if bad.size:
            i = int(bad[0])
            raise ReconInputError(f"abandon_chance[{i}] = {checked[i]} is not a chance in [0, 1]")
        checked.setflags(write=False)
    if objective is Objective.EXPECTED:
        if checked is None:
            raise ReconInputError("the expected objective needs abandon_chance per node")
        if end is EndRule.CLOSED:
            raise ReconInputError("the expected objective is for open paths, not closed tours")
    return checked


@dataclass(frozen=True, slots=True)
class OrienteeringProblem:
    """A prize-collecting path problem with coverage prizes.

    A path starts at ``start``, visits distinct nodes, ends as ``end`` says,
    and is at most ``budget`` long.  Node ``i`` covers the sets
    ``covers[i]``; a path is worth the values of the sets covered by any of
    its nodes (each set counted once, the start's included) minus
    ``alpha`` times its length.  Plain node prizes are the case where node
    ``i`` alone covers a set of its own.

    Parameters
    ----------
    distances
        ``N × N`` matrix of finite, non-negative distances.
    start
        The start node.
    covers
        ``covers[i]`` lists the sets node ``i`` covers.
    set_values
        Value of each set, non-negative.
    alpha
        Weight of the path length in the objective; default 0.
    budget
        Bound on the path length, or None (default).
    end
        The end rule; default :attr:`EndRule.FREE`.
    end_node
        The end node when ``end`` is :attr:`EndRule.FIXED`.
    labels
        A name for each node (default ``"0"``, ``"1"``, ...).
    name
        Name of the instance.
    objective
        What a path is worth: :attr:`Objective.COVERAGE` (default) or :attr:`Objective.MF`
        (or their names).
    abandon_chance
        Per node, the chance that the path is abandoned there (a recon waypoint found flat),
        in [0, 1]; needed by :attr:`Objective.EXPECTED` (default None).
    vehicles
        A team (team orienteering): one :class:`Vehicle` each, every one with its own start,
        end and budget, and every set counted once over all their paths (the plan's value is
        the sets covered by any path minus ``alpha`` times their total length).  Empty
        (default): one vehicle, given by ``start``, ``end``, ``end_node`` and ``budget``; a
        team's problem carries its first vehicle's there (see :meth:`team`).
    """

    distances: NDArray[np.float64]
    start: int
    covers: tuple[tuple[int, ...], ...]
    set_values: NDArray[np.float64]
    alpha: float = 0.0
    budget: float | None = None
    end: EndRule = EndRule.FREE
    end_node: int | None = None
    labels: tuple[str, ...] = ()
    name: str = ""
    objective: Objective = Objective.COVERAGE
    vehicles: tuple[Vehicle, ...] = ()
    abandon_chance: NDArray[np.float64] | None = None
    objective_step: float = field(init=False, repr=False, compare=False)
    """Every path's value is a whole multiple of this (0 if no such step is known): the
    greatest common divisor of the set values when they are whole numbers and ``alpha`` is 0."""

    def __post_init__(self) -> None:
        d = np.array(self.distances, dtype=np.float64)
        if d.ndim != 2 or d.shape[0] != d.shape[1] or d.shape[0] < 1:
            raise ReconInputError(f"distances must be a square N x N matrix, got shape {d.shape}")
        n = d.shape[0]
        if not np.isfinite(d).all():
            r, c = (int(v) for v in np.argwhere(~np.isfinite(d))[0])
            raise ReconInputError(f"distances[{r}, {c}] = {d[r, c]} is not finite")
        if (d < 0).any():
            r, c = (int(v) for v in np.argwhere(d < 0)[0])
            raise ReconInputError(f"distances[{r}, {c}] = {d[r, c]} is negative")
        d.setflags(write=False)
        object.__setattr__(self, "distances", d)
        if not (isinstance(self.start, int | np.integer) and 0 <= self.start < n):
            raise ReconInputError(
                f"start {self.start!r} is not a node of the instance (0..{n - 1})"
            )
        object.__setattr__(self, "start", int(self.start))
        values = np.array(self.set_values, dtype=np.float64).reshape(-1)
        if not np.isfinite(values).all() or (values < 0).any():
            raise ReconInputError("set values must be finite and >= 0")
        values.setflags(write=False)
        object.__setattr__(self, "set_values", values)
        if len(self.covers) != n:
            raise ReconInputError(f"covers has {len(self.covers)} entries for {n} nodes")
        for i, cov in enumerate(self.covers):
            for k in cov:
                if not 0 <= k < values.size:
                    raise ReconInputError(
                        f"covers[{i}] names set {k}; there are {values.size} sets"
                    )
        if not (math.isfinite(self.alpha) and self.alpha >= 0):
            raise ReconInputError(f"alpha must be finite and >= 0, got {self.alpha}")
        if self.budget is not None and not (math.isfinite(self.budget) and self.budget >= 0):
            raise ReconInputError(f"budget must be finite and >= 0, got {self.budget}")
        if self.end is EndRule.FIXED:
            if self.end_node is None or not 0 <= self.end_node < n:
                raise ReconInputError(f"end node {self.end_node!r} is not a node (0..{n - 1})")
            if self.end_node == self.start:
                raise ReconInputError("a fixed end equal to the start is a closed tour: use CLOSED")
        elif self.end_node is not None:
            raise ReconInputError(f"end_node is only for a FIXED end, not {self.end.value}")
        if self.labels and len(self.labels) != n:
            raise ReconInputError(f"labels has {len(self.labels)} entries for {n} nodes")
        if not self.labels:
            object.__setattr__(self, "labels", tuple(str(i) for i in range(n)))
        object.__setattr__(self, "objective", check_choice(Objective, self.objective, "objective"))
        chance = _abandon_chance(self.abandon_chance, n, self.objective, self.end)
        object.__setattr__(self, "abandon_chance", chance)
        self._check_team()
        step = 0
        whole = bool(np.all((values == np.round(values)) & (values < 2**53)))
        if self.alpha == 0 and whole and self.objective is Objective.COVERAGE:
            step = math.gcd(*(int(v) for v in values))
        object.__setattr__(self, "objective_step", float(step))

    def _check_team(self) -> None:
        vehicles = tuple(self.vehicles)
        if len(vehicles) == 1:
            raise ReconInputError(
                "vehicles holds one vehicle: a single vehicle is start/end/budget"
            )
        for k, v in enumerate(vehicles):
            if not isinstance(v, Vehicle):
                raise ReconInputError(f"vehicles[{k}] must be a Vehicle, got {v!r}")
            try:
                self.vehicle_problem(k, vehicles)
            except ReconInputError as exc:
                raise ReconInputError(f"vehicle {k} ({v.name or k}): {exc}") from None
        if vehicles:
            if self.objective is not Objective.COVERAGE:
                raise ReconInputError(
                    f"a team is planned on the coverage objective, not {self.objective.value}"
                )
            first = vehicles[0]
            if (self.start, self.end, self.end_node, self.budget) != (
                first.start,
                first.end,
                first.end_node,
                first.budget,
            ):
                raise ReconInputError("a team's start, end and budget must be its first vehicle's")
        object.__setattr__(self, "vehicles", vehicles)

    @classmethod
    def team(cls, problem: OrienteeringProblem, vehicles: Sequence[Vehicle]) -> OrienteeringProblem:
        """``problem``'s nodes, sets and objective for a team of ``vehicles`` (one vehicle:
        the single-vehicle problem of that vehicle).

        Examples
        --------
        >>> p = OrienteeringProblem.from_node_prizes([[0, 1], [1, 0]], [0, 5], budget=2)
        >>> t = OrienteeringProblem.team(p, [Vehicle(0, budget=2), Vehicle(1, budget=0)])
        >>> t.n_vehicles, t.vehicle_problem(1).start
        (2, 1)
        """
        vehicles = tuple(vehicles)
        if not vehicles:
            raise ReconInputError("a team needs at least one vehicle")
        return problem._as(vehicles[0], vehicles if len(vehicles) > 1 else ())

    def _as(self, vehicle: Vehicle, vehicles: tuple[Vehicle, ...]) -> OrienteeringProblem:
        """This problem with ``vehicle``'s start, end and budget and the team ``vehicles``."""
        v = vehicle
        return dataclasses.replace(
            self, start=v.start, end=v.end, end_node=v.end_node, budget=v.budget, vehicles=vehicles
        )

    @property
    def n_vehicles(self) -> int:
        """Number of vehicles (1 without a team)."""
        return max(1, len(self.vehicles))

    def vehicle_problem(
        self, k: int, vehicles: tuple[Vehicle, ...] | None = None
    ) -> OrienteeringProblem:
        """The single-vehicle problem of vehicle ``k``: its start, end and budget, the
        team's nodes and sets (the problem itself without a team)."""
        team = self.vehicles if vehicles is None else vehicles
        if not team:
            if k != 0:
                raise ReconInputError(f"vehicle {k}: the problem has one vehicle")
            return self
        return self._as(team[k], ())

    @property
    def step_margin(self) -> float:
        """How far short of a step a MIP's bound may stop and prove nothing beats its
        incumbent (twice how far under a multiple a bound still reaches it): a thousandth of
        a step (:data:`STEP_MARGIN`), or 1e-6 of the prizes' sum (the engines' tolerance)
        where that is more, at most half a step; 0 without an :attr:`objective_step`."""
        step = self.objective_step
        if step == 0:
            return 0.0
        scale = max(1.0, float(np.abs(self.set_values).sum()))
        return min(step / 2, max(STEP_MARGIN * step, 1e-6 * scale))

    @property
    def step_gap(self) -> float:
        """The absolute gap at which a MIP may stop: a step less its :attr:`step_margin`
        (1e-6 without a step)."""
        return max(1e-6, self.objective_step - self.step_margin)

    def round_down(self, bound: float) -> float:
        """The largest value a path may have that is at most ``bound``.

        With an :attr:`objective_step` the bound is rounded down to a whole multiple of it,
        a bound within half the :attr:`step_margin` under a multiple counting as that
        multiple (the engines' rounding); otherwise it is returned unchanged.
        """
        step = self.objective_step
        if step == 0 or not math.isfinite(bound):
            return bound
        return step * math.floor((bound + self.step_margin / 2) / step)

    @property
    def n_nodes(self) -> int:
        """Number of nodes, the start included."""
        return int(self.distances.shape[0])

    @property
    def n_sets(self) -> int:
        """Number of sets."""
        return int(self.set_values.size)

    @classmethod
    def from_node_prizes(
        cls,
        distances: ArrayLike,
        prizes: ArrayLike,
        start: int = 0,
        *,
        alpha: float = 0.0,
        budget: float | None = None,
        end: EndRule = EndRule.FREE,
        end_node: int | None = None,
        labels: tuple[str, ...] = (),
        name: str = "",
    ) -> OrienteeringProblem:
        """A problem with a prize on each node (node ``i`` covers set ``i``).

        Examples
        --------
        >>> p = OrienteeringProblem.from_node_prizes([[0, 1], [1, 0]], [0, 5], budget=2)
        >>> p.n_nodes, p.n_sets
        (2, 2)
        """
        values = np.asarray(prizes, dtype=np.float64).reshape(-1)
        dist = np.asarray(distances, dtype=np.float64)
        if values.size != dist.shape[0]:
            raise ReconInputError(f"{values.size} prizes for {dist.shape[0]} nodes")
        if not np.isfinite(values).all() or (values < 0).any():
            bad = next(i for i, v in enumerate(values) if not (math.isfinite(v) and v >= 0))
            raise ReconInputError(f"prize of node {bad} must be finite and >= 0, got {values[bad]}")
        return cls(
            dist,
            start,
            tuple((i,) for i in range(values.size)),
            values,
            alpha,
            budget,
            end,
            end_node,
            labels,
            name,
        )

    @classmethod
    def from_recon(
        cls,
        instance: ReconInstance,
        objective: Objective | str = Objective.COVERAGE,
        flat_chance: ArrayLike | None = None,
    ) -> OrienteeringProblem:
        """The recon round as a problem: node 0 the vehicle, sets the hypotheses worth λ·weight,
        α = 1, a free end and the instance's budget; ``objective`` coverage (default), mf or
        expected (which needs ``flat_chance``, per node the chance that it is found flat: the
        chance that the plan is abandoned there)."""
        objective = check_choice(Objective, objective, "objective")
        if objective is Objective.EXPECTED and flat_chance is None:
            raise ReconInputError(
                "the expected objective needs each waypoint's chance of being found flat, "
                "which a mission estimates from what it knows (mission --objective expected)"
            )
        return cls(
            distances=instance.distances,
            start=0,
            covers=((), *instance.coverage),
            set_values=instance.lam * instance.weights,
            alpha=1.0,
            budget=instance.budget,
            end=EndRule.FREE,
            labels=tuple(w.id for w in instance.nodes),
            name="recon",
            objective=objective,
            abandon_chance=None if flat_chance is None else np.asarray(flat_chance, float),
        )
