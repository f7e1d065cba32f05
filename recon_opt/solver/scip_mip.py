"""The arc model's MIP on SCIP: branch-and-cut with the connectivity rows separated at every node.

The model is the HiGHS arc model as the LP cut loop and reduced-cost fixing left it (its
degree, budget, conflict and set rows, the cuts in its pool, and flow rows where the HiGHS MIP
would take them), copied into SCIP (:mod:`~recon_opt.solver.scip`).  A constraint handler,
:class:`Connectivity`, holds the rows ``y_i ≤ x(δ⁻(S))`` and ``z_m ≤ x(δ⁻(S))`` for every
``S`` without the start:

- *check* (every candidate incumbent, whoever found it) and *enforce* (an integral LP or
  pseudo solution) run the package's minimum-cut separation
  (:func:`~recon_opt.solver.separation.fractional_cuts`) on the point: a point that breaks a
  row — an integer point with a cycle beside the path — is rejected, and on an LP point the
  rows it breaks are added;
- *separate* runs the same on the fractional LP point of every node.

Every solution SCIP accepts has passed *check*, so every solution is a path and SCIP's dual
bound bounds the paths over the arcs in the model.  The handler locks its columns as its rows
do (``x`` may not go down, ``y`` and ``z`` may not go up), so SCIP's dual reductions respect
the rows it does not see.  No distance rows are needed: the handler is what forbids cycles.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pyscipopt
from numpy.typing import NDArray
from pyscipopt.scip import PY_SCIP_RESULT as SCIP_RESULT

from recon_opt.solver.cuts import Cut
from recon_opt.solver.mip import MipOutcome
from recon_opt.solver.model import ArcModel
from recon_opt.solver.order_rows import add_order_rows
from recon_opt.solver.scip import ScipModel
from recon_opt.solver.separation import fractional_cuts
from recon_opt.solver.solutions import columns_of, path_from

__all__ = ["Connectivity", "broken_rows", "solve_scip_mip"]

VIOLATION = 1e-5
"""A row counts as broken (in the check and in enforcement alike) by more than this."""


def broken_rows(model: ArcModel, point: NDArray[np.float64]) -> list[Cut]:
    """The connectivity rows ``point`` (HiGHS's column order) breaks by more than
    :data:`VIOLATION`."""
    cuts = fractional_cuts(model, point)
    if not cuts:
        return []
    x = model.arc_values(point)
    tail, head = model.arcs.tail, model.arcs.head
    return [
        (inside, col)
        for inside, col in cuts
        if point[col] - float(x[~inside[tail] & inside[head]].sum()) > VIOLATION
    ]


class Connectivity(pyscipopt.Conshdlr):
    """The connectivity rows of an arc model as a SCIP constraint handler (see the module
    docstring).

    Parameters
    ----------
    model
        The arc model whose separation the handler runs.
    copy
        Its SCIP copy.
    """

    def __init__(self, model: ArcModel, copy: ScipModel):
        super().__init__()
        self.arc_model, self.copy = model, copy
        copied = model.arc_col >= 0
        copied[copied] = np.isin(model.arc_col[copied], copy.copied)
        self.arcs = np.nonzero(copied)[0]
        """The candidate arcs that have a SCIP variable."""
        self.x_cols = model.arc_col[self.arcs]
        self.cols = [j for j in range(model.n_visit + model.n_sets) if j in copy.var_of]
        """The ``y`` and ``z`` columns that have a SCIP variable."""
        self._transformed: dict[int, Any] = {}
        self.n_cuts = 0
        """Rows added to SCIP's LP."""
        self.n_rejected = 0
        """Candidate solutions rejected by the check."""

    # -------------------------------------------------------------- rows
    def _var(self, col: int) -> Any:
        """SCIP's transformed variable of a HiGHS column."""
        if col not in self._transformed:
            self._transformed[col] = self.model.getTransformedVar(self.copy.var_of[col])
        return self._transformed[col]

    def _add(self, cuts: list[Cut], force: bool) -> bool:
        """Add ``cuts`` to SCIP's LP; returns whether one is infeasible at this node."""
        m, scip = self.arc_model, self.model
        tail, head = m.arcs.tail[self.arcs], m.arcs.head[self.arcs]
        infeasible = False
        for inside, col in cuts:
            row = scip.createEmptyRowUnspec(
                f"conn{self.n_cuts}", lhs=0.0, rhs=None, local=False, removable=True
            )
            scip.cacheRowExtensions(row)
            for c in self.x_cols[~inside[tail] & inside[head]].tolist():
                scip.addVarToRow(row, self._var(int(c)), 1.0)
            if col in self.copy.var_of:
                scip.addVarToRow(row, self._var(col), -1.0)
            scip.flushRowExtensions(row)
            infeasible |= bool(scip.addCut(row, forcecut=force))
            scip.releaseRow(row)
            self.n_cuts += 1
        return infeasible

    def _separate(self, force: bool, found: Any, none: Any) -> dict[str, Any]:
        """Separate the current LP point: ``found`` if rows were added, ``none`` if it breaks
        none; a failure stops SCIP."""
        try:
            cuts = broken_rows(self.arc_model, self.copy.values(None))
            if not cuts:
                return {"result": none}
            return {"result": SCIP_RESULT.CUTOFF if self._add(cuts, force) else found}
        except BaseException as exc:
            self.copy.fail(exc)
            return {"result": SCIP_RESULT.CUTOFF}

    # --------------------------------------------------------- callbacks
    def conscheck(
        self,
        constraints: Any,
        solution: Any,
        checkintegrality: bool,
        checklprows: bool,
        printreason: bool,
        completely: bool,
    ) -> dict[str, Any]:
        """Reject a candidate solution that breaks a connectivity row."""
        try:
            broken = bool(broken_rows(self.arc_model, self.copy.values(solution)))
        except BaseException as exc:
            self.copy.fail(exc)
            broken = True
        self.n_rejected += broken
        return {"result": SCIP_RESULT.INFEASIBLE if broken else SCIP_RESULT.FEASIBLE}

    def consenfolp(
        self, constraints: Any, nusefulconss: int, solinfeasible: bool
    ) -> dict[str, Any]:
        """An integral LP point: add the rows it breaks."""
        return self._separate(True, SCIP_RESULT.SEPARATED, SCIP_RESULT.FEASIBLE)

    def consenfops(
        self, constraints: Any, nusefulconss: int, solinfeasible: bool, objinfeasible: bool
    ) -> dict[str, Any]:
        """A pseudo point that breaks a row needs the LP."""
        try:
            broken = bool(broken_rows(self.arc_model, self.copy.values(None)))
        except BaseException as exc:
            self.copy.fail(exc)
            broken = True
        return {"result": SCIP_RESULT.SOLVELP if broken else SCIP_RESULT.FEASIBLE}

    def conssepalp(self, constraints: Any, nusefulconss: int) -> dict[str, Any]:
        """A fractional LP point of any node: add the rows it breaks."""
        return self._separate(False, SCIP_RESULT.SEPARATED, SCIP_RESULT.DIDNOTFIND)

    def conslock(self, constraint: Any, locktype: Any, nlockspos: int, nlocksneg: int) -> None:
        """The rows ``x(δ⁻(S)) − y ≥ 0``: ``x`` locked down, ``y`` and ``z`` up."""
        scip, var_of = self.model, self.copy.var_of
        for c in self.x_cols.tolist():
            scip.addVarLocksType(var_of[int(c)], locktype, nlockspos, nlocksneg)
        for c in self.cols:
            scip.addVarLocksType(var_of[c], locktype, nlocksneg, nlockspos)


def _copy_with_handler(model: ArcModel, seed: int, threads: int) -> tuple[ScipModel, Connectivity]:
    """The model's SCIP copy with the connectivity handler and its one constraint."""
    copy = ScipModel(model.highs, seed, threads)
    handler = Connectivity(model, copy)
    copy.scip.includeConshdlr(
        handler,
        "connectivity",
        "x(δ⁻(S)) ≥ y_i and ≥ z_m for S without the start",
        sepapriority=100,
        enfopriority=-100,
        chckpriority=-100,
        sepafreq=1,
        needscons=True,
    )
    copy.scip.addPyCons(copy.scip.createCons(handler, "connected", modifiable=False))
    return copy, handler


def solve_scip_mip(
    model: ArcModel,
    deadline: float,
    should_stop: Callable[[], bool],
    offer: Callable[[list[int]], bool],
    incumbent: tuple[list[int] | None, float],
    rel_gap: float = 0.0,
    flow_rows: bool = False,
    seed: int = 0,
    threads: int = 1,
) -> tuple[MipOutcome, dict[str, Any]]:
    """Solve the arc model as it stands on SCIP, connectivity separated at every node.

    ``incumbent`` is the best path and its value: the path starts SCIP, and SCIP accepts only
    paths worth at least the value (a whole objective step more when prizes are whole numbers).
    Every path SCIP finds goes to ``offer``.  ``rel_gap``: SCIP may stop at this relative gap;
    ``flow_rows``: budget problems get the flow rows of :mod:`~recon_opt.solver.order_rows`
    (a stronger LP), never distance rows.  Returns the outcome and SCIP's statistics.
    """
    if flow_rows:
        add_order_rows(model, flow=True)
    model.set_integrality(True)
    path, value = incumbent
    warm = columns_of(model, path) if path is not None else None  # its arcs enter first
    copy, handler = _copy_with_handler(model, seed, threads)
    try:
        return _run(model, copy, handler, deadline, should_stop, offer, warm, value, rel_gap)
    finally:
        copy.close()


def _run(
    model: ArcModel,
    copy: ScipModel,
    handler: Connectivity,
    deadline: float,
    should_stop: Callable[[], bool],
    offer: Callable[[list[int]], bool],
    warm: NDArray[np.float64] | None,
    value: float,
    rel_gap: float,
) -> tuple[MipOutcome, dict[str, Any]]:
    """Limits, the start and the run; every path SCIP kept is offered."""
    copy.aim(value, model.problem, rel_gap)
    if warm is not None:
        copy.start_from(warm)
    copy.on_solution = lambda sol: offer(path_from(model, sol)[0])
    status = copy.run(deadline, should_stop)
    stats: dict[str, Any] = {"scip_status": status, "scip_cuts": handler.n_cuts}
    if copy.ran:
        stats.update(scip_nodes=int(copy.scip.getNNodes()), scip_rejected=handler.n_rejected)
        for sol in copy.solutions():
            offer(path_from(model, sol)[0])
    return copy.outcome(status), stats
