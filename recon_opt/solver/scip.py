"""SCIP (through PySCIPOpt) as the solver uses it: a copy of a HiGHS model, runs that stop when
asked, one status map.

A model built on HiGHS (the arc model, the team model) is copied column by column and row by
row into a SCIP instance, so that SCIP solves the same formulation; columns fixed at 0 (the
arcs reduced-cost fixing left out) are not copied.  Values of SCIP solutions come back as
vectors in HiGHS's column order, so the code that reads HiGHS points reads them unchanged.

SCIP runs single-threaded, seeded (``randomization/randomseedshift``), silent, on the wall
clock, with its time limit from the time left.  It does not catch Ctrl-C itself
(``misc/catchctrlc`` off): a signal sets the solve's stop flag as for HiGHS, and the run stops
through :meth:`ScipModel.run`'s checks — an event handler at every LP and node, and a watchdog
thread while SCIP runs without holding the interpreter — which call ``interruptSolve``.
PySCIPOpt is an optional extra (``recon-opt[scip]``); asking for the backend without it is
refused by :class:`~recon_opt.solver.params.SolveParams` with one line that says so.
"""

from __future__ import annotations

import contextlib
import math
import threading
import time
from collections.abc import Callable
from typing import Any

import highspy
import numpy as np
from numpy.typing import NDArray
from scipy.sparse import csc_matrix, csr_matrix

from recon_opt.models import OrienteeringProblem
from recon_opt.solver.mip import MipOutcome, MipStatus

__all__ = ["SCIP_STATUS", "ScipModel"]

SCIP_STATUS: dict[str, MipStatus] = {
    "optimal": MipStatus.OPTIMAL,
    "gaplimit": MipStatus.OPTIMAL,
    "infeasible": MipStatus.NO_BETTER,
    "timelimit": MipStatus.STOPPED,
    "userinterrupt": MipStatus.STOPPED,
    "nodelimit": MipStatus.STOPPED,
    "totalnodelimit": MipStatus.STOPPED,
    "stallnodelimit": MipStatus.STOPPED,
    "memlimit": MipStatus.STOPPED,
}
"""SCIP's statuses as the MIP stages read them; any other is :attr:`MipStatus.ERROR`.
``infeasible`` means that no point reaches the objective limit (the incumbent's value, or
half a step above it where values are multiples of a step): nothing in the model beats the
incumbent."""

_POLL_S = 0.05
"""How often the watchdog asks whether to stop."""


def _bound(value: float) -> float | None:
    """A HiGHS row or column bound as SCIP takes it (None for infinite)."""
    return None if abs(value) >= highspy.kHighsInf else float(value)


class ScipModel:
    """A SCIP copy of a HiGHS model, maximising, with its runs' stop machinery.

    Parameters
    ----------
    highs
        The HiGHS instance whose model (columns, integrality, rows, objective) is copied.
    seed
        SCIP's random seed shift; default 0.
    threads
        Threads of SCIP's LP solver; default 1.
    """

    def __init__(self, highs: highspy.Highs, seed: int = 0, threads: int = 1):
        import pyscipopt
        from pyscipopt.scip import PY_SCIP_EVENTTYPE as SCIP_EVENTTYPE

        self.scip = scip = pyscipopt.Model()
        scip.hideOutput()
        _set_parameters(scip, seed, threads)
        lp = highs.getLp()
        self.n_cols = int(lp.num_col_)
        lower, upper = np.asarray(lp.col_lower_), np.asarray(lp.col_upper_)
        self.copied = np.nonzero(~((lower == 0) & (upper == 0)))[0]
        """The HiGHS columns that have a SCIP variable (the others are fixed at 0)."""
        integer = np.zeros(self.n_cols, dtype=bool)
        if len(lp.integrality_):
            integer = np.asarray([int(k) for k in lp.integrality_]) == 1
        cost = np.asarray(lp.col_cost_)
        self.vars: list[Any] = []
        for j in self.copied.tolist():
            lo, up = float(lower[j]), _bound(float(upper[j]))
            kind = "C" if not integer[j] else ("B" if lo == 0 and up == 1 else "I")
            self.vars.append(scip.addVar(f"c{j}", vtype=kind, lb=lo, ub=up, obj=float(cost[j])))
        self._add_rows(lp)
        scip.addObjoffset(float(lp.offset_))
        scip.setMaximize()
        self.var_of = dict(zip(self.copied.tolist(), self.vars, strict=True))
        """The SCIP variable of each copied HiGHS column."""
        self.error = ""
        """What failed inside a callback (empty if nothing did)."""
        self.ran = False
        """Whether SCIP was started."""
        self._deadline = math.inf
        self._should_stop: Callable[[], bool] = lambda: False
        self._stopping = False
        self.on_solution: Callable[[NDArray[np.float64]], object] | None = None
        """Called with the values of each new best solution SCIP finds."""
        kinds = SCIP_EVENTTYPE
        scip.attachEventHandlerCallback(
            self._on_event, [kinds.LPSOLVED, kinds.NODESOLVED], name="stop"
        )
        scip.attachEventHandlerCallback(self._on_best, [kinds.BESTSOLFOUND], name="best")

    def _add_rows(self, lp: Any) -> None:
        """The HiGHS rows over the copied columns."""
        from pyscipopt import quicksum

        a = lp.a_matrix_
        n_rows = int(lp.num_row_)
        parts = (np.asarray(a.value_), np.asarray(a.index_), np.asarray(a.start_))
        by_rows = a.format_ == highspy.MatrixFormat.kRowwise  # HiGHS keeps either
        kind = csr_matrix if by_rows else csc_matrix
        matrix = kind(parts, shape=(n_rows, self.n_cols)).tocsc()
        rows = matrix[:, self.copied].tocsr()
        lower, upper = np.asarray(lp.row_lower_), np.asarray(lp.row_upper_)
        for r in range(n_rows):
            lo, hi = rows.indptr[r], rows.indptr[r + 1]
            cols, coefs = rows.indices[lo:hi].tolist(), rows.data[lo:hi].tolist()
            expr = quicksum(c * self.vars[k] for k, c in zip(cols, coefs, strict=True))
            lhs, rhs = _bound(float(lower[r])), _bound(float(upper[r]))
            if lhs is None and rhs is None:
                continue
            if lhs is not None and rhs is not None and lhs == rhs:
                self.scip.addCons(expr == lhs, name=f"r{r}")
            elif lhs is None:
                self.scip.addCons(expr <= rhs, name=f"r{r}")
            elif rhs is None:
                self.scip.addCons(expr >= lhs, name=f"r{r}")
            else:
                self.scip.addCons((lhs <= expr) <= rhs, name=f"r{r}")

    # -------------------------------------------------------------- values
    def values(self, solution: Any = None) -> NDArray[np.float64]:
        """The values of a SCIP solution (None: the current LP or pseudo solution) in HiGHS's
        column order (0 for the columns not copied)."""
        out = np.zeros(self.n_cols)
        get = self.scip.getSolVal
        out[self.copied] = [get(solution, v) for v in self.vars]
        return out

    def start_from(self, col_values: NDArray[np.float64]) -> None:
        """Give SCIP a start point (HiGHS's column order); one that breaks a row or a fixed
        column is dropped by SCIP's own check."""
        if np.any(np.abs(np.delete(col_values, self.copied)) > 1e-9):
            return  # it uses a column that is not copied: fixed at 0
        sol = self.scip.createSol()
        for j, v in zip(self.copied.tolist(), self.vars, strict=True):
            self.scip.setSolVal(sol, v, float(col_values[j]))
        self.scip.addSol(sol, free=True)

    def solutions(self) -> list[NDArray[np.float64]]:
        """Every solution SCIP kept, best first, in HiGHS's column order."""
        return [self.values(sol) for sol in self.scip.getSols()]

    # ------------------------------------------------------------- running
    def run(self, deadline: float, should_stop: Callable[[], bool]) -> str:
        """Solve until ``deadline`` (``time.perf_counter``) or until ``should_stop()`` holds;
        returns SCIP's status (``"optimal"``, ``"timelimit"``, ``"userinterrupt"``, …), or
        ``"notrun"`` if there was no time to start."""
        self._deadline, self._should_stop = deadline, should_stop
        self._stopping = False
        remaining = deadline - time.perf_counter()
        if remaining <= 0 or should_stop():
            return "notrun"
        if math.isfinite(remaining):
            self.scip.setParam("limits/time", max(remaining, 1e-3))
        done = threading.Event()
        watchdog = threading.Thread(target=self._watch, args=(done,), daemon=True)
        watchdog.start()
        self.ran = True
        try:
            self.scip.optimizeNogil()
        finally:
            done.set()
            watchdog.join()
        return str(self.scip.getStatus())

    def _stop_now(self) -> bool:
        try:
            return time.perf_counter() > self._deadline or self._should_stop()
        except BaseException:
            return True

    def _interrupt(self) -> None:
        """Ask SCIP to stop at its next check (once)."""
        if not self._stopping:
            self._stopping = True
            self.scip.interruptSolve()

    def _on_event(self, model: Any, event: Any) -> None:
        # runs inside SCIP: nothing may be raised
        try:
            if self._stop_now():
                self._interrupt()
        except BaseException as exc:
            self.fail(exc)

    def _on_best(self, model: Any, event: Any) -> None:
        # runs inside SCIP: nothing may be raised
        try:
            if self.on_solution is not None:
                self.on_solution(self.values(self.scip.getBestSol()))
        except BaseException as exc:
            self.fail(exc)

    def _watch(self, done: threading.Event) -> None:
        """Interrupt SCIP once the deadline passes or the stop predicate holds, while SCIP runs
        in C without calling back (a long LP)."""
        from pyscipopt.scip import PY_SCIP_STAGE as SCIP_STAGE

        solving = (SCIP_STAGE.PRESOLVING, SCIP_STAGE.SOLVING)
        while not done.wait(_POLL_S):
            if self._stop_now() and self.scip.getStage() in solving:
                try:
                    self._interrupt()
                except Exception:
                    self._stopping = False  # its stage changed under it: ask again
                else:
                    return

    def fail(self, exc: BaseException) -> None:
        """Record a failure inside a callback and stop SCIP."""
        if not self.error:
            self.error = f"{type(exc).__name__}: {exc}"
        with contextlib.suppress(Exception):
            self._interrupt()

    @property
    def dual_bound(self) -> float:
        """SCIP's dual bound (``inf`` if it has none)."""
        bound = float(self.scip.getDualbound())
        return bound if math.isfinite(bound) and abs(bound) < 1e19 else math.inf

    def aim(self, incumbent: float, problem: OrienteeringProblem, rel_gap: float) -> None:
        """Stop at the relative gap ``rel_gap`` or at the ``problem``'s
        :attr:`~recon_opt.models.OrienteeringProblem.step_gap` (values are multiples of its
        objective step when it has one), and accept only points worth at least the
        ``incumbent``'s value or, with a step, more than half a step above it.

        The limit stays half a step from the next value a path can have: with it a
        thousandth of a step or less below that value, SCIP 10 declared Tsiligirides's set 1
        budget 55 infeasible above 200 after a restart, where a path of 205 exists."""
        self.scip.setParam("limits/gap", max(1e-7, rel_gap))
        self.scip.setParam("limits/absgap", problem.step_gap)
        if math.isfinite(incumbent):
            step = problem.objective_step
            limit = incumbent + step / 2 if step else incumbent - 1e-6 * max(1.0, abs(incumbent))
            self.scip.setObjlimit(limit)

    def outcome(self, status: str) -> MipOutcome:
        """The outcome of a run that ended with ``status``: its dual bound only if SCIP ran
        and ended without an error."""
        if not self.ran:
            return MipOutcome(MipStatus.STOPPED, math.inf, 0)
        kind = SCIP_STATUS.get(status, MipStatus.ERROR)
        if self.error or kind is MipStatus.ERROR:
            return MipOutcome(
                MipStatus.ERROR, math.inf, 1, self.error or f"SCIP ended with status {status}"
            )
        return MipOutcome(kind, self.dual_bound, 1)

    def close(self) -> None:
        """Release SCIP."""
        self.scip.freeProb()


def _set_parameters(scip: Any, seed: int, threads: int) -> None:
    """Seed, threads, wall clock, no Ctrl-C handler of its own; a shorter root.

    SCIP's defaults spent most of the root node in its aggregation (c-MIR) separator and in
    separation rounds that no longer moved the bound (TOP ``p1.3.k``, 341 arcs: 4.2 s of an
    8.5 s MIP in that separator, no proof in 10 s; with it off and at most 10 rounds at the
    root, proven in 7.5 s, one run on a loaded machine); the connectivity rows come from the
    constraint handler either way.
    """
    scip.setParam("randomization/randomseedshift", int(seed))
    scip.setParam("lp/threads", int(threads))
    scip.setParam("timing/clocktype", 2)  # wall clock
    scip.setParam("misc/catchctrlc", False)
    scip.setParam("separating/aggregation/freq", -1)
    scip.setParam("separating/maxroundsroot", 10)
