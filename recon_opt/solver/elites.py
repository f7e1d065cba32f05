"""The search's population: a few good states that differ, kept as the search meets them.

A restart of the iterated local search (:mod:`recon_opt.solver.search`) recombines two of
them.  A state is measured by the nodes it visits: two states are alike when at most
:data:`ALIKE` of the nodes either visits are not visited by both.  A new state joins while there
is room and it is not alike any kept one; else it replaces the kept state it is alike, or
failing one the worst, if it is better; a state that visits the same nodes as a kept one is not
kept (another order of them is the descent's to find).  So the population keeps several
regions of the problem's good states rather than the best state's neighbours alone.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

import numpy as np

__all__ = ["ALIKE", "Elites"]

S = TypeVar("S")

ALIKE = 0.1
"""Two states are alike when at most this fraction of their nodes (those either visits) is
visited by one alone."""


class Elites(Generic[S]):
    """At most ``size`` good and different states.

    Parameters
    ----------
    size
        How many states are kept (at least 2).
    """

    def __init__(self, size: int):
        if size < 2:
            raise ValueError(f"a population keeps at least 2 states, got size {size}")
        self.size = size
        self.kept: list[tuple[float, frozenset[int], S]] = []
        """Each kept state with its value and nodes."""

    def admit(self, value: float, nodes: frozenset[int], state: S, copy: Callable[[S], S]) -> None:
        """Keep ``state`` (of ``value``, visiting ``nodes``; kept as ``copy(state)``) by the
        module's rule: not if a kept state visits the same nodes."""
        near, apart = -1, 2.0
        for i, (_, other, _) in enumerate(self.kept):
            share = len(nodes ^ other) / max(1, len(nodes | other))
            if share < apart:
                near, apart = i, share
        if apart == 0.0:
            return
        if apart > ALIKE:
            if len(self.kept) < self.size:
                self.kept.append((value, nodes, copy(state)))
                return
            near = min(range(len(self.kept)), key=lambda i: self.kept[i][0])
        if value > self.kept[near][0]:
            self.kept[near] = (value, nodes, copy(state))

    def pair(self, rng: np.random.Generator) -> tuple[S, S] | None:
        """Two kept states drawn at random (None while fewer than two are kept)."""
        if len(self.kept) < 2:
            return None
        i, j = rng.choice(len(self.kept), size=2, replace=False)
        return self.kept[int(i)][2], self.kept[int(j)][2]
