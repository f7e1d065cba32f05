"""The team model's MIP on SCIP, with the connectivity rows of every class separated at every node.

The team model (:mod:`~recon_opt.solver.team_model`) as its LP rounds left it — its flow
columns and rows, which keep every path within its budget and forbid cycles of positive
length, and the connectivity rows its LP rounds added — is copied into SCIP
(:mod:`~recon_opt.solver.scip`).  The flow rows already make every integer point a plan (up
to cycles of zero length, which the model can only overstate by), so the constraint handler,
:class:`TeamConnectivity`, only separates: on the fractional LP point of every node it adds
the rows ``x_c(δ⁻(S)) ≥ in_c(i)`` that point breaks (the same minimum cuts as the LP rounds),
and it accepts every point in its check.  Its rows are valid for every plan, so SCIP's dual
bound stays a bound on the best plan.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pyscipopt
from numpy.typing import NDArray
from pyscipopt.scip import PY_SCIP_RESULT as SCIP_RESULT

from recon_opt.solver.cuts import Row
from recon_opt.solver.mip import MipOutcome
from recon_opt.solver.scip import ScipModel
from recon_opt.solver.team_model import TeamModel, connectivity_rows

__all__ = ["TeamConnectivity", "solve_team_scip"]

_TOLERANCE = 1e-3
"""A row is added when the point breaks it by more than this (as in the LP rounds)."""


class TeamConnectivity(pyscipopt.Conshdlr):
    """The team's connectivity rows as a separating SCIP constraint handler (see the module
    docstring).

    Parameters
    ----------
    model
        The team model.
    copy
        Its SCIP copy.
    """

    def __init__(self, model: TeamModel, copy: ScipModel):
        super().__init__()
        self.team_model, self.copy = model, copy
        self._transformed: dict[int, Any] = {}
        self.n_cuts = 0
        """Rows added to SCIP's LP."""

    def _add(self, rows: list[Row]) -> bool:
        """Add ``rows`` (HiGHS's columns) to SCIP's LP; whether one is infeasible here."""
        scip, var_of = self.model, self.copy.var_of
        infeasible = False
        for lower, _, cols, values in rows:
            row = scip.createEmptyRowUnspec(
                f"team{self.n_cuts}", lhs=lower, rhs=None, local=False, removable=True
            )
            scip.cacheRowExtensions(row)
            for col, value in zip(cols, values, strict=True):
                if col in var_of:
                    if col not in self._transformed:
                        self._transformed[col] = scip.getTransformedVar(var_of[col])
                    scip.addVarToRow(row, self._transformed[col], value)
            scip.flushRowExtensions(row)
            infeasible |= bool(scip.addCut(row, forcecut=False))
            scip.releaseRow(row)
            self.n_cuts += 1
        return infeasible

    def conssepalp(self, constraints: Any, nusefulconss: int) -> dict[str, Any]:
        """A fractional LP point of any node: add the rows it breaks."""
        try:
            point = self.copy.values(None)
            rows = [
                row
                for c in self.team_model.classes
                for row in connectivity_rows(c, point[c.x0 : c.x0 + c.keep.size], _TOLERANCE)
            ]
            if not rows:
                return {"result": SCIP_RESULT.DIDNOTFIND}
            return {"result": SCIP_RESULT.CUTOFF if self._add(rows) else SCIP_RESULT.SEPARATED}
        except BaseException as exc:
            self.copy.fail(exc)
            return {"result": SCIP_RESULT.DIDNOTRUN}

    def conscheck(
        self,
        constraints: Any,
        solution: Any,
        checkintegrality: bool,
        checklprows: bool,
        printreason: bool,
        completely: bool,
    ) -> dict[str, Any]:
        """Every integer point of the flow model is a plan."""
        return {"result": SCIP_RESULT.FEASIBLE}

    def consenfolp(
        self, constraints: Any, nusefulconss: int, solinfeasible: bool
    ) -> dict[str, Any]:
        """Nothing to enforce (the flow rows do)."""
        return {"result": SCIP_RESULT.FEASIBLE}

    def consenfops(
        self, constraints: Any, nusefulconss: int, solinfeasible: bool, objinfeasible: bool
    ) -> dict[str, Any]:
        """Nothing to enforce (the flow rows do)."""
        return {"result": SCIP_RESULT.FEASIBLE}

    def conslock(self, constraint: Any, locktype: Any, nlockspos: int, nlocksneg: int) -> None:
        """No locks: the rows hold for every plan, whatever SCIP's dual reductions keep."""


def solve_team_scip(
    model: TeamModel,
    deadline: float,
    should_stop: Callable[[], bool],
    offer: Callable[[NDArray[np.float64]], object],
    incumbent: tuple[NDArray[np.float64] | None, float],
    rel_gap: float = 0.0,
    seed: int = 0,
    threads: int = 1,
) -> tuple[MipOutcome, dict[str, Any]]:
    """Solve the team model as a MIP on SCIP until ``deadline`` or ``should_stop()``.

    ``incumbent`` is the columns of the best plan (a start for SCIP) and its value (SCIP
    accepts only plans worth at least that); each point SCIP finds goes to ``offer``.
    Returns the outcome (its bound ``inf`` unless SCIP ran) and SCIP's statistics.
    """
    model.set_integrality(True)
    copy = ScipModel(model.highs, seed, threads)
    handler = TeamConnectivity(model, copy)
    copy.scip.includeConshdlr(
        handler,
        "team_connectivity",
        "x_c(δ⁻(S)) ≥ in_c(i) for S without the class's start",
        sepapriority=100,
        enfopriority=-100,
        chckpriority=-100,
        sepafreq=1,
        needscons=True,
    )
    copy.scip.addPyCons(copy.scip.createCons(handler, "team_connected"))
    try:
        status = _run(model, copy, deadline, should_stop, offer, incumbent, rel_gap)
        stats: dict[str, Any] = {"scip_status": status, "scip_cuts": handler.n_cuts}
        if copy.ran:
            stats["scip_nodes"] = int(copy.scip.getNNodes())
        return copy.outcome(status), stats
    finally:
        copy.close()


def _run(
    model: TeamModel,
    copy: ScipModel,
    deadline: float,
    should_stop: Callable[[], bool],
    offer: Callable[[NDArray[np.float64]], object],
    incumbent: tuple[NDArray[np.float64] | None, float],
    rel_gap: float,
) -> str:
    """Limits, the start and the run; every point SCIP kept is offered."""
    warm, value = incumbent
    copy.aim(value, model.problem, rel_gap)
    if warm is not None:
        copy.start_from(warm)
    copy.on_solution = offer
    status = copy.run(deadline, should_stop)
    if copy.ran:
        for sol in copy.solutions():
            offer(sol)
    return status
