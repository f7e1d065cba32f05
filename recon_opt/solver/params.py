"""Every tunable of the solver, in one frozen object, each with what chose its value.

The figures quoted are from the solver studies in the README (2-core Intel
Xeon VM, HiGHS 1.16, one thread).

Examples
--------
>>> SolveParams().patience
400
>>> SolveParams(threads=0)
Traceback (most recent call last):
...
recon_opt.models.errors.ReconInputError: threads must be a whole number >= 1, got 0
"""

from __future__ import annotations

import importlib.util
import math
from dataclasses import dataclass, fields
from enum import Enum

from recon_opt.models import ReconInputError
from recon_opt.models.checks import check_choice

__all__ = ["SCIP_MISSING", "Backend", "OrderRows", "SolveParams", "scip_installed"]

SCIP_MISSING = "the scip backend needs pyscipopt: pip install 'recon-opt[scip]'"
"""The one line that says how to get SCIP."""


class Backend(Enum):
    """The engine of the exact methods' MIP (the LP cut loop and the search are the
    package's own, on HiGHS, either way)."""

    HIGHS = "highs"
    """HiGHS's branch-and-cut, connectivity rows added between solves."""
    SCIP = "scip"
    """SCIP's branch-and-cut with the connectivity rows separated at every node
    (:mod:`~recon_opt.solver.scip_mip`); needs the ``scip`` extra."""


def scip_installed() -> bool:
    """Whether PySCIPOpt can be imported (found on the path; nothing is imported)."""
    try:
        return importlib.util.find_spec("pyscipopt") is not None
    except ImportError:
        return False


class OrderRows(Enum):
    """The MIP rows that order a path on budget problems."""

    AUTO = "auto"
    """Flow rows where they paid (see :attr:`SolveParams.flow_rows_gap`), else distance rows."""
    DISTANCE = "distance"
    """Big-M rows on the distance travelled on arrival at each node."""
    FLOW = "flow"
    """The distance travelled as a flow on the arcs: a stronger LP at two rows and a column
    per arc."""


@dataclass(frozen=True, slots=True)
class SolveParams:
    """The solver's tunables; the run's limits are its stopping criteria, not these.

    Parameters
    ----------
    threads
        Threads HiGHS (and SCIP's LP solver) may use; default 1 (the studies' setting).
    backend
        The engine of the MIP of ``auto`` and ``mip`` (:class:`Backend`); default
        :attr:`Backend.HIGHS`. :attr:`Backend.SCIP` needs PySCIPOpt (the ``scip`` extra).
    order_rows
        Budget problems: the rows that order the MIP's paths; default
        :attr:`OrderRows.AUTO`.
    max_mip_arcs
        The MIP runs once reduced-cost fixing leaves at most this many arcs;
        beyond, it runs over the arcs of highest LP value only (bounded by the
        best left out) and widens while time is left. Default 5000: larger
        recon MIPs did not move HiGHS's dual bound within 10 s.
    neighbours
        The LP starts on the arcs to and from each node's this many nearest
        nodes; the others enter by pricing. Default 6.
    max_new_arcs
        Arcs that enter the LP per pricing round at most; default 2000.
    max_idle_rounds
        A cut whose slack stays basic for more LP solves than this is
        deleted (it is separated again if needed); default 2.
    ipm_first_lp_columns
        The LP cut loop's first solve, which has no basis to start from, is by HiGHS's
        interior point method with crossover (which leaves the basis the re-solves start
        from) once the LP has this many columns; default 15,000 (the first LP of a 50 × 50
        round, 20,951 columns: 6.2 s against 23 s by the dual simplex; of 30 × 30 and 40 × 40
        rounds, 4,159 and 10,520 columns: the same time either way).
    search_share
        While the LP cut loop runs, the search gets this many seconds per
        second of LP (``heuristic``); default 3 (at 1 s, Chao's 40 instances within 1 % of
        the best known on 40, 40 and 40 of three runs, against 39, 38 and 38 with 1: the
        search's perturbations find more than the LP's guided starts; 20 × 20 first rounds at
        the better value on 12 of 12 against 6).
    exact_search_share
        The same for ``auto`` and ``mip``, whose MIP needs the LP's bound and
        reduced costs early; default 0.25 (``auto`` gave the LP about 65 % and
        the search 15 % of a 10 s limit before).
    slice_perturbations
        When iterations bound the search (the solve then counts work, not
        seconds), the perturbations the search makes after each LP round;
        default 8.
    first_guided_s
        While the LP cut loop runs, the search starts from the path the LP's visits suggest
        once the LP has run this many seconds, and again at each doubling of them; default
        0.05 (on OPLib gen3 the LP-guided start after a complete LP lifted the 10 s values by
        4–12 %, and at 1 s the LP was not complete).
    first_guided_rounds
        The same in LP rounds when the solve counts work; default 4.
    patience
        The ``heuristic`` search ends after this many perturbations in a row
        without a better path; default 400.
    expected_patience
        Under the expected objective, which no bound ends, ``auto``'s search ends after
        this many perturbations in a row without a better path (or after
        :attr:`auto_stall_s`); default 25 (on the rounds of missions of seeds 1 and 4 it
        found what 200 perturbations found, in 0.4–2.5 s instead of 3.5–9.4 s).
    auto_stall_s
        ``auto``'s search hands over to the MIP after this many seconds of
        search without a better path; default 0.5 (5 % of the 10 s limit it was
        tuned at: 0.2 s lost incumbents on Chao, 0.5 s kept them).
    small_stall_ratio
        On problems of at most :attr:`small_problem_arcs` candidate arcs,
        whose MIP proves fast, ``auto``'s search ends already after this many
        times as long without a better path as it took to find its best;
        default 1 (Tsiligirides proofs within 1 s: 46 of 49 with it, 40
        without).
    min_stall_s
        ...but not before this many seconds without a better path; default 0.1.
    record_slack
        A perturbed path within this fraction of the best value becomes the
        current one (record-to-record travel); default 0.01 (on 60-node prize
        paths it beat strict descent at 1 s).
    restart_after
        After this many perturbations without a better current path the walk
        restarts; default 50.
    population
        How many good paths of different regions the search keeps
        (:mod:`recon_opt.solver.elites`), its restarts taking turns from a fresh
        path, from a child of two kept ones and from the best; 1 restarts from
        the best path alone. Default 8: at 1000 perturbations on Chao's 40
        instances, 40 at the best value known against 36 restarting from the
        best alone (a team's, on every 10th instance of TOP sets 4, 5 and 7:
        3.10 / 0.72 / 0.31 % short of the best known on average against 4.36 /
        1.22 / 0.77 %).
    small_problem_arcs
        Up to this many candidate arcs a problem is small: its MIP keeps
        HiGHS's defaults (presolve, reliability branching, sub-MIP heuristics
        when no search supplied the incumbent) and runs to the deadline; larger
        ones turn off what HiGHS does not interrupt. Default 1500.
    flow_rows_gap
        With :attr:`OrderRows.AUTO`, flow rows on problems of more than
        :attr:`small_problem_arcs` candidate arcs whose gap before the MIP (to a
        searched incumbent) is above this; default 0.02 (Chao set 66 small
        budgets: proofs in 1–2 s instead of 10 % gaps at 10 s; Tsiligirides twice
        slower with them; ``chao_set_66_1_030`` with ``mip``: no proof in 60 s with
        distance rows, 4.5 s with flow rows).
    flow_rows_min_s
        ...and at least this many seconds left: HiGHS does not interrupt the
        MIP's root LP, which flow rows make larger (0.7 s on a 2500-arc Chao
        MIP); default 3.
    root_lp_s_per_arc
        A large MIP starts only if its root LP, which HiGHS solves without
        polling its interrupt, is expected to end in time: this many seconds
        per arc (flow rows count :attr:`flow_root_lp_factor` times); default
        1e-4 (0.5 s for 5000 arcs here; 2e-4 skipped recon MIPs that proved
        within 1 s).
    flow_root_lp_factor
        Default 3.
    mip_margin
        A large MIP stops this fraction of the time limit early (at most
        :attr:`max_mip_margin_s`): HiGHS polls its interrupt only between steps.
        Default 0.1.
    max_mip_margin_s
        Default 1.
    max_mf_arcs
        The mf objective's model (:mod:`~recon_opt.solver.mf_model`, every arc at once, no
        pricing) is built only up to this many candidate arcs; larger problems are searched
        without a bound. Default 5000 (a 12 × 12 round of 3,782 arcs: its LP in 0.7 s here;
        a 20 × 20 one of 25,441 arcs took 9 s to build and solve).
    team_cut_rounds
        A team's LP (:mod:`~recon_opt.solver.team_model`) is solved again after adding the
        connectivity rows it breaks at most this many times before its MIP. Default 50.
    dense_incidence
        The search holds the node × set incidence dense up to this many
        entries (sparse row lookups dominated its time); default 4,000,000.
    """

    threads: int = 1
    backend: Backend = Backend.HIGHS
    order_rows: OrderRows = OrderRows.AUTO
    max_mip_arcs: int = 5000
    neighbours: int = 6
    max_new_arcs: int = 2000
    max_idle_rounds: int = 2
    ipm_first_lp_columns: int = 15_000
    search_share: float = 3.0
    exact_search_share: float = 0.25
    slice_perturbations: int = 8
    first_guided_s: float = 0.05
    first_guided_rounds: int = 4
    patience: int = 400
    expected_patience: int = 25
    auto_stall_s: float = 0.5
    small_stall_ratio: float = 1.0
    min_stall_s: float = 0.1
    record_slack: float = 0.01
    restart_after: int = 50
    population: int = 8
    small_problem_arcs: int = 1500
    flow_rows_gap: float = 0.02
    flow_rows_min_s: float = 3.0
    root_lp_s_per_arc: float = 1e-4
    flow_root_lp_factor: float = 3.0
    mip_margin: float = 0.1
    max_mip_margin_s: float = 1.0
    max_mf_arcs: int = 5000
    team_cut_rounds: int = 50
    dense_incidence: int = 4_000_000

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "order_rows", check_choice(OrderRows, self.order_rows, "order rows")
        )
        object.__setattr__(self, "backend", check_choice(Backend, self.backend, "backend"))
        if self.backend is Backend.SCIP and not scip_installed():
            raise ReconInputError(SCIP_MISSING)
        for f in fields(self):
            value = getattr(self, f.name)
            if f.type == "int":
                if not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
                    raise ReconInputError(
                        f"{f.name.replace('_', ' ')} must be a whole number >= 1, got {value!r}"
                    )
            elif f.type == "float" and not (
                isinstance(value, int | float) and math.isfinite(value) and value >= 0
            ):
                raise ReconInputError(
                    f"{f.name.replace('_', ' ')} must be a finite number >= 0, got {value!r}"
                )
