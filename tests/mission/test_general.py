"""The mission in the general world: the two-class world as its exact special case (the
committed study rows fly again through it), corridors certified at r*, the audit of every risk,
determinism, and the sensing vehicle's passes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from recon_opt.mission.audit import AuditError
from recon_opt.mission.general import audit_risk, is_two_class, run_general_mission
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.mission.proofs import FIXED_BARRIER_RULES
from recon_opt.mission.sensing import SensingAUV
from recon_opt.models import Outcome, Phase
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.world.posterior import posterior
from recon_opt.world.risk import corridor_risk
from recon_opt.world.seabed import random_seabed
from recon_opt.world.terrain import mined_seabed_from_ascii, random_mined_seabed
from tests.marks import fast_first

RESULTS = Path(__file__).resolve().parents[2] / "experiments/results/proofs/results.parquet"
RHO = (0.02, 0.02, 0.02, 0.02)


def _committed_rows() -> list[dict]:  # type: ignore[type-arg]
    pq = pytest.importorskip("pyarrow.parquet")
    rows = [r for r in pq.read_table(RESULTS).to_pylist() if r["rounds"] <= 30]
    step = len(rows) // 12
    return [rows[k * step] for k in range(12)]  # both loops, both blocks of seabeds


@pytest.mark.parametrize("k", fast_first(range(12), 4))
def test_the_two_class_world_flies_the_committed_rows(k: int) -> None:
    """``(f, 0, 0, 1 − f)``, a perfect sensor and today's mines fly the committed proofs-study
    rows again (planned rounds, legs flown to their ends: the settings those rows were flown
    with), leg for leg the two-class mission."""
    row = _committed_rows()[k]
    rules = {key: row[key] for key in FIXED_BARRIER_RULES}
    cfg = MissionConfig(seed=row["seed"], leg_stop="end", search="plan", **rules)
    f, corr, seed = row["flat"], row["corr"], row["seed"]
    truth = random_mined_seabed(20, (f, 0.0, 0.0, 1.0 - f), corr, seed)
    log = run_general_mission(truth, Sensing(), cfg)
    assert log.distance_m == pytest.approx(row["distance_m"], abs=1e-6)
    assert log.outcome.value == row["outcome"]
    today = run_mission(random_seabed(20, f, corr, seed), cfg)
    assert log.legs == today.legs
    assert log.corridor == today.corridor
    assert log.risk is not None
    assert log.risk.risk == (0.0 if log.outcome is Outcome.CORRIDOR else None)


@pytest.mark.parametrize(("seed", "search"), [(1, "plan"), (3, "plan"), (1, "paths"), (5, "paths")])
def test_the_two_class_world_stops_at_a_find_in_the_special_case(seed: int, search: str) -> None:
    """With the default settings (legs that decide stop where the find is seen) the special
    case flies the two-class mission leg for leg, legs cut at a find included."""
    cfg = MissionConfig(seed=seed, search=search)
    truth = random_mined_seabed(20, (0.55, 0.0, 0.0, 0.45), 1.0, seed)
    log = run_general_mission(truth, Sensing(), cfg)
    today = run_mission(random_seabed(20, 0.55, 1.0, seed), cfg)
    assert log.legs == today.legs
    assert log.corridor == today.corridor
    assert log.outcome is today.outcome


@pytest.mark.parametrize("seed", range(6))
def test_four_class_missions_accept_within_r_star(seed: int) -> None:
    """Every accepted corridor's risk, recomputed from the posterior at the end, is at most r*
    and is the one reported; no corridor cell has a contact or is unseen."""
    truth = random_mined_seabed(16, (0.45, 0.25, 0.15, 0.15), 2.0, seed, mine_density=RHO)
    sensing = Sensing(Sensor.default(), RHO, 0.08)
    log = run_general_mission(truth, sensing, MissionConfig(seed=seed, planner="greedy"))
    report = log.risk
    assert report is not None
    assert log.outcome in (Outcome.CORRIDOR, Outcome.NO_PASSAGE, Outcome.ENDURANCE)
    if log.outcome is Outcome.CORRIDOR:
        from recon_opt.models.evidence import Evidence

        ev = Evidence.none(16).with_looks(report.looks)
        mine = posterior(ev, sensing.sensor, RHO).mine
        assert corridor_risk(log.corridor_cells, mine) == pytest.approx(report.risk, rel=1e-12)
        assert report.risk <= sensing.max_risk
        assert not any(ev.detected[c] for c in log.corridor_cells)
        assert all(ev.seen[c] for c in log.corridor_cells)
        assert report.missed_mines == sum(truth.mines[c] for c in log.corridor_cells)


def test_missions_repeat_exactly() -> None:
    truth = random_mined_seabed(14, (0.45, 0.25, 0.15, 0.15), 2.0, 4, mine_density=RHO)
    sensing = Sensing(Sensor.default(), RHO, 0.08)
    a = run_general_mission(truth, sensing, MissionConfig(seed=4))
    b = run_general_mission(truth, sensing, MissionConfig(seed=4))
    assert a.legs == b.legs
    assert a.risk == b.risk


def test_a_tampered_risk_fails_the_audit() -> None:
    truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=(0.01,) * 4)
    log = run_general_mission(truth, Sensing(Sensor.default(), (0.01,) * 4))
    assert log.outcome is Outcome.CORRIDOR
    import dataclasses

    assert log.risk is not None
    lowered = dataclasses.replace(log, risk=dataclasses.replace(log.risk, risk=log.risk.risk / 2))
    with pytest.raises(AuditError, match="risk"):
        audit_risk(lowered, truth)
    hidden = dataclasses.replace(log, risk=dataclasses.replace(log.risk, looks=log.risk.looks[:10]))
    with pytest.raises(AuditError, match=r"unseen|risk"):
        audit_risk(hidden, truth)


def test_a_corridor_above_r_star_is_looked_at_again() -> None:
    """A row of rippled cells with a high prior density: one quiet look does not clear a cell,
    so phase 3 looks again until the corridor is within r*."""
    text = "~~~~~\n#####\n#####\n#####\n#####"
    truth = mined_seabed_from_ascii(text, 500.0, (0, 0, 0, 0))
    sensing = Sensing(Sensor.default(), (0.0, 0.05, 0.05, 0.05), 0.05)
    log = run_general_mission(truth, sensing, MissionConfig(planner="greedy"))
    assert log.outcome is Outcome.CORRIDOR
    assert log.risk is not None
    assert log.risk.risk is not None
    assert log.risk.risk <= 0.05
    passes = {}
    for look in log.risk.looks:
        passes[look.cell] = passes.get(look.cell, 0) + 1
    assert max(passes[c] for c in log.corridor_cells) >= 2


def test_no_corridor_when_mines_block_every_row() -> None:
    """A column of mines a perfect sensor reports: no corridor, the blocked cells separate."""
    classes = np.zeros((5, 5), dtype=np.int8)
    mines = np.zeros((5, 5), dtype=bool)
    mines[:, 2] = True
    truth = MinedSeabed(classes, mines, 500.0)
    sensing = Sensing(Sensor.perfect(), (0.0, 0.0, 0.0, 0.0), 0.05)
    with pytest.raises(Exception, match="impossible"):
        # a perfect sensor's report where the prior says no mine can be is impossible evidence
        run_general_mission(truth, sensing)
    sensing = Sensing(Sensor.perfect(), (0.1, 0.1, 0.1, 0.1), 0.05)
    log = run_general_mission(truth, sensing)
    assert log.outcome is Outcome.NO_PASSAGE
    assert log.risk is not None
    assert log.risk.contacts == 5
    assert log.risk.mines_detected == 5


def test_the_vehicle_looks_again_where_it_is() -> None:
    """Flying to the undecided cell the vehicle is over is a pass out to a neighbour and back:
    the cell is looked at once more each time until the cap decides it."""
    truth = mined_seabed_from_ascii("~~~\n~~~\n~~~", 300.0, (0, 0, 0, 0))
    sensing = Sensing(Sensor.default(), (0.3,) * 4, 0.05, pass_cap=3)
    v = SensingAUV(truth, sensing, 10_000.0)
    assert v.undecided((0, 0))
    for _ in range(5):
        v.fly((0, 0), Phase.PLAN)
    assert v.evidence.passes[0, 0] == 3
    assert not v.undecided((0, 0))
    assert [leg.end for leg in v.legs][:2] == [(0, 1), (0, 0)]


def test_is_two_class() -> None:
    f = 0.5
    two = random_mined_seabed(10, (f, 0, 0, 1 - f), 2.0, 0)
    four = random_mined_seabed(10, (0.4, 0.2, 0.2, 0.2), 2.0, 0)
    assert is_two_class(two, Sensing())
    assert not is_two_class(four, Sensing())
    assert not is_two_class(two, Sensing(Sensor.default()))


@pytest.mark.parametrize("seed", fast_first(range(6), 2))
def test_looks_worth_their_metres_buy_the_accepted_risk_down(seed: int) -> None:
    """With a look worth: the mission flies the same legs until its corridor is within r*,
    then looks again; on the same corridor its risk is lower. A perfect sensor looks no more."""
    truth = random_mined_seabed(14, (0.45, 0.25, 0.15, 0.15), 2.0, seed, mine_density=RHO)
    cfg = MissionConfig(seed=seed)
    plain = run_general_mission(truth, Sensing(Sensor.default(), RHO), cfg)
    worth = run_general_mission(truth, Sensing(Sensor.default(), RHO, look_worth_m=20000.0), cfg)
    assert worth.legs[: len(plain.legs)] == plain.legs
    assert plain.risk is not None
    assert worth.risk is not None
    if plain.corridor == worth.corridor and plain.risk.risk is not None:
        assert worth.risk.risk is not None
        assert worth.risk.risk <= plain.risk.risk
    perfect = Sensing(Sensor.perfect(), RHO, look_worth_m=20000.0)
    assert (
        run_general_mission(truth, perfect, cfg).legs
        == run_general_mission(truth, Sensing(Sensor.perfect(), RHO), cfg).legs
    )
