"""A vehicle whose sonar errs (SPEC §9.2–9.3): each pass over an undecided cell is a look drawn
from the sensor, and what it knows is the mission's view of each cell from the exact posterior.

The view (:func:`~recon_opt.world.risk.cell_verdicts`) holds a cell cleared (flat), blocked
(complex) or undecided (unknown). The two-class loop flies on it unchanged: an undecided cell is
still a waypoint of interest, and flying over it again is another look. Once a cell is decided
the view of it is final, and later passes over it are not recorded, except the looks that
certify a corridor (:meth:`SensingAUV.look_again`). A pass is a leg over the cells it observes,
less the cell it starts from (arrival and departure there are one pass).

With a perfect sensor and today's mines one look decides every cell as the truth has it, so the
vehicle knows what the two-class vehicle knows, leg for leg.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence

import numpy as np

from recon_opt.mission.vehicle import AUV, Decided
from recon_opt.models import DEFAULT_SONAR_RANGE_M, Cell, CellState, Knowledge, Phase
from recon_opt.models.checks import check_seed
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.evidence import Evidence, Look
from recon_opt.models.sensor import Sensing
from recon_opt.world.looks import look_at
from recon_opt.world.posterior import Posterior, posterior
from recon_opt.world.risk import best_case_mine, cell_verdicts, corridor_risk

__all__ = ["LOOK_STREAM", "SensingAUV"]

LOOK_STREAM = 2
"""The looks' random stream: the seed sequence ``(seed, 2)``, apart from the planners' and the
seabed's."""


class SensingAUV(AUV):
    """The simulated AUV of the general world.

    It holds two maps of the grid. Its *verdicts* (:attr:`verdicts`): each cell cleared,
    blocked or undecided (unseen, or seen and not yet decided). Its *knowledge*, the view the
    two-class loop plans on: blocked cells complex; cleared cells, and undecided ones that one
    more quiet pass could clear, flat; the rest unknown. So hypotheses anchor on cells that look
    clear, phase 3 certifies them (:meth:`certifies`), and cells that need several more looks stay
    waypoints of interest.

    Parameters
    ----------
    truth
        The ground truth: classes and mines.
    sensing
        The sensor, the prior mine densities, ``r*`` and the pass cap.
    endurance_m, start, stop, sonar_range_m
        As :class:`~recon_opt.mission.vehicle.AUV`'s.
    seed
        Seed of the looks' random stream.
    leg_stop
        As :class:`~recon_opt.mission.vehicle.AUV`'s: with ``"find"`` a leg that decides is
        flown and looked along a step at a time, so its looks come in the order they are in
        view.
    """

    def __init__(
        self,
        truth: MinedSeabed,
        sensing: Sensing,
        endurance_m: float,
        start: Cell | None = None,
        stop: threading.Event | None = None,
        sonar_range_m: float = DEFAULT_SONAR_RANGE_M,
        seed: int = 0,
        leg_stop: str = "end",
    ):
        self.start_sensing(truth, sensing, (check_seed(seed), LOOK_STREAM))
        super().__init__(truth.seabed, endurance_m, start, stop, sonar_range_m, leg_stop)

    def start_sensing(self, truth: MinedSeabed, sensing: Sensing, stream: Sequence[int]) -> None:
        """Know nothing yet, the looks to come drawn from the seed sequence ``stream``; runs
        before :class:`~recon_opt.mission.vehicle.AUV`'s ``__init__``, which looks at the
        launch cell (a subclass that is also another kind of vehicle calls it first)."""
        self.truth, self.sensing = truth, sensing
        self.rng = np.random.default_rng(list(stream))
        self.evidence = Evidence.none(truth.n)
        self.verdicts = np.zeros((truth.n, truth.n), dtype=np.int8)
        self.likely = np.zeros((truth.n, truth.n), dtype=bool)
        self.held: set[Cell] = set(truth.no_fly_cells)
        """Cells held blocked: no pass can clear them (a no-fly cell from the start)."""
        for cell in self.held:
            self.verdicts[cell] = CellState.COMPLEX
        self.looks: list[Look] = []
        self.leg_looked: list[Cell] | None = None
        """The cells looked at so far on a leg flown a step at a time (None between such
        legs)."""

    def posterior(self) -> Posterior:
        """The exact posterior of every cell on every pass so far."""
        return posterior(self.evidence, self.sensing.sensor, self.sensing.mine_density)

    def undecided(self, cell: Cell) -> bool:
        """Whether ``cell`` is neither cleared nor blocked."""
        return bool(self.verdicts[cell] == CellState.UNKNOWN)

    def observe(self, cells: Sequence[Cell], leg_start: Cell | None = None) -> tuple[Cell, ...]:
        """Look at the undecided cells of ``cells`` (not ``leg_start``) and decide what the
        looks allow; returns the cells looked at."""
        new = tuple(c for c in cells if self.undecided(c) and c != leg_start)
        if self.leg_looked is None:
            self._look(new)
        else:
            self.leg_looked.extend(new)
            self._look(new, self.leg_looked)
        return new

    def fly_until(self, a: Cell, b: Cell, until: Decided) -> tuple[Cell, tuple[Cell, ...]]:
        """As :meth:`AUV.fly_until`, each step's looks deciding afresh every cell looked at on
        the leg so far, so that a leg flown whole decides as one looked along at once (the
        same looks, drawn in the same order)."""
        self.leg_looked = []
        try:
            return super().fly_until(a, b, until)
        finally:
            self.leg_looked = None

    def proves_no_passage(self) -> bool:
        """Whether the blocked cells separate the sides, every one of them still blocked on
        what is known now: a cell the neighbours' prior has since made clearable is undecided
        again first (:meth:`reopen`), and the cells still blocked must separate the sides
        without it (else the mission goes on)."""
        if not super().proves_no_passage():
            return False
        return not self.reopen() or super().proves_no_passage()

    def certifies(self, cells: Sequence[Cell], fits: Callable[[Cell], bool] | None = None) -> bool:
        """Look again at a corridor's ``cells`` until its risk is within ``r*`` (True) or
        cannot be (False): its undecided cells nearest first until each is decided, then its
        riskiest cell with passes left under the cap; a blocked cell, or a risk no pass left
        can bring to ``r*`` (its riskiest cell then held blocked), fails. With ``fits``, it
        stops (False, nothing held) before a look at a cell for which ``fits`` is False."""
        s = self.sensing
        can = fits or (lambda _: True)
        while not any(self.verdicts[c] == CellState.COMPLEX for c in cells):
            undecided = [c for c in cells if self.undecided(c)]
            if undecided:
                pos = self.pos
                nearest = min(undecided, key=lambda c: (math.dist(c, pos), c))
                if not can(nearest):
                    return False
                self.pass_over(nearest, Phase.CONFIRM)
                continue
            post = self.posterior()
            mine = post.mine
            if corridor_risk(cells, mine) <= s.max_risk:
                worth = self._worth_a_look(cells, post)
                if worth is None or not can(worth):
                    return True
                self.look_again(worth)
                continue
            left = [c for c in cells if self.evidence.passes[c] < s.pass_cap]
            worst = max(left or cells, key=lambda c: (mine[c], -math.dist(c, self.pos), c))
            if not left:
                self.block(worst)
                return False
            if not can(worst):
                return False
            self.look_again(worst)
        return False

    def _worth_a_look(self, cells: Sequence[Cell], post: Posterior) -> Cell | None:
        """The cell of a corridor within ``r*`` whose next look, if quiet, lowers its risk
        most per metre flown to it, if that fall is worth the metres
        (:attr:`~recon_opt.models.sensor.Sensing.look_worth_m` per 0.01); else None."""
        s = self.sensing
        left = [c for c in cells if self.evidence.passes[c] < s.pass_cap]
        if s.look_worth_m <= 0 or not left:
            return None
        quiet = best_case_mine(post, s.sensor, 1)
        safe = math.prod(1.0 - float(post.mine[c]) for c in cells)
        best, best_rate = None, 0.0
        for c in left:
            after = safe / (1.0 - float(post.mine[c])) * (1.0 - float(quiet[c]))
            fall = after - safe  # the corridor's risk before less after
            metres = self.truth.cell_m * (2.0 if c == self.pos else math.dist(c, self.pos))
            if fall * s.look_worth_m / 0.01 >= metres and fall / metres > best_rate:
                best, best_rate = c, fall / metres
        return best

    def look_again(self, cell: Cell) -> None:
        """One more pass over a decided ``cell``, to certify a corridor: fly to it (out to a
        neighbour and back if the vehicle is over it), the pass recorded and the cell decided
        afresh."""
        if self.pos == cell:
            super().fly(self._neighbour(cell), Phase.CONFIRM)
        super().fly(cell, Phase.CONFIRM)
        self.verdicts[cell] = CellState.UNKNOWN
        self._look((cell,))

    def reopen(self) -> list[Cell]:
        """The blocked cells without a reported mine that the passes left under the cap could
        now clear (the neighbours' prior moves as the mission learns), made undecided again;
        not those :meth:`block` holds."""
        post = self.posterior()
        more = np.maximum(self.sensing.pass_cap - self.evidence.passes, 0)
        best = best_case_mine(post, self.sensing.sensor, more)
        tau = self.sensing.clear_level(self.truth.n)
        blocked = (self.verdicts == CellState.COMPLEX) & ~self.evidence.detected
        cells = [
            (int(r), int(c))
            for r, c in np.argwhere(blocked & (best <= tau))
            if (int(r), int(c)) not in self.held
        ]
        for cell in cells:
            self.verdicts[cell] = CellState.UNKNOWN
        self._mark_likely(post, cells)
        self._show(cells)
        return cells

    def block(self, cell: Cell) -> None:
        """Hold ``cell`` blocked: no pass left can bring it low enough for the corridor
        through it."""
        self.verdicts[cell] = CellState.COMPLEX
        self.held.add(cell)
        self._show((cell,))

    def fly(self, target: Cell, phase: Phase, until: Decided | None = None) -> None:
        """Fly to ``target``, a pass over it (:meth:`pass_over`)."""
        self.pass_over(target, phase, until)

    def pass_over(self, target: Cell, phase: Phase, until: Decided | None = None) -> None:
        """Fly to ``target`` (until ``until`` holds, as :meth:`AUV.fly`); where the vehicle
        already is over an undecided ``target``, fly out to a neighbour and back, another pass
        over it."""
        if target == self.pos and self.undecided(target):
            super().fly(self._neighbour(target), phase)
        super().fly(target, phase, until)

    def _neighbour(self, cell: Cell) -> Cell:
        """A neighbour of ``cell`` to fly out to and back from: east, west, south or north,
        the first on the grid and free."""
        r, c = cell
        n = self.truth.n
        around = [(r, c + 1), (r, c - 1), (r + 1, c), (r - 1, c)]
        return next(q for q in around if 0 <= q[0] < n and 0 <= q[1] < n and self.waters.flyable(q))

    def _look(self, cells: Sequence[Cell], decide: Sequence[Cell] | None = None) -> None:
        if not cells:
            return
        looks = [look_at(c, self.truth, self.sensing.sensor, self.rng) for c in cells]
        self.learn(looks, decide)

    def learn(self, looks: Sequence[Look], decide: Sequence[Cell] | None = None) -> None:
        """Take ``looks`` into what it knows and decide their cells (or the cells ``decide``)
        afresh (those :meth:`block` holds stay blocked)."""
        if not looks:
            return
        cells = tuple(dict.fromkeys(look.cell for look in looks) if decide is None else decide)
        self.looks.extend(looks)
        self.evidence = self.evidence.with_looks(looks)
        post = self.posterior()
        for cell, verdict in cell_verdicts(post, self.evidence, self.sensing, cells).items():
            self.verdicts[cell] = CellState.COMPLEX if cell in self.held else verdict
        self._mark_likely(post, cells)
        self._show(cells)

    def _mark_likely(self, post: Posterior, cells: Sequence[Cell]) -> None:
        """Whether one more quiet pass could clear each of ``cells`` (then the view holds it
        flat while it is undecided)."""
        best = best_case_mine(post, self.sensing.sensor, 1)
        tau = self.sensing.clear_level(self.truth.n)
        for cell in cells:
            self.likely[cell] = best[cell] <= tau

    def _show(self, cells: Sequence[Cell]) -> None:
        """The view of ``cells`` from their verdicts: blocked complex, any other seen cell
        flat."""
        states = np.array(self.knowledge.state)
        for cell in cells:
            verdict = self.verdicts[cell]
            if verdict == CellState.UNKNOWN:
                states[cell] = CellState.FLAT if self.likely[cell] else CellState.UNKNOWN
            else:
                states[cell] = verdict
        self.knowledge = Knowledge(states, self.knowledge.side_m)
