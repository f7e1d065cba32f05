"""A study's tasks: a fleet's row carries its makespan and rendezvous."""

from __future__ import annotations

from pathlib import Path

import pytest

from recon_opt.models.fleet import DEFAULT_SPEED_MPS
from recon_opt.studies.spec import read_spec
from recon_opt.studies.tasks import run_task
from tests.studies.specs import spec


def test_fleet_rows_carry_the_makespan_and_the_rendezvous(tmp_path: Path) -> None:
    """An option that needs another (``comms_loss`` needs ``vehicles``) is checked beside it;
    a fleet's row has its makespan, size, rendezvous and lost exchanges, and one vehicle's
    makespan is its distance at the default speed."""
    text = """
[[grid]]
seed = [1]
n = [12]
flat = [0.55]
vehicles = [1]
time_limit = [0.5]

[[grid]]
seed = [1]
n = [12]
flat = [0.55]
vehicles = [2]
comms_loss = [0.0, 1.0]
rendezvous_every = [900]
window = [120]
time_limit = [0.5]
"""
    one, two, lost = (run_task(t) for t in read_spec(spec(tmp_path, text)))
    assert [r["error"] for r in (one, two, lost)] == [None, None, None]
    assert (one["fleet_size"], one["rendezvous"]) == (1, 0)
    assert one["makespan_s"] == pytest.approx(one["distance_m"] / DEFAULT_SPEED_MPS)
    assert (two["fleet_size"], two["exchanges_lost"]) == (2, 0)
    assert two["rendezvous"] >= 1
    assert two["makespan_s"] < two["distance_m"] / DEFAULT_SPEED_MPS
    assert lost["exchanges_lost"] == lost["rendezvous"] >= 1


def test_rows_say_which_phase_1_flew_and_keep_specs_oracle(tmp_path: Path) -> None:
    """A default mission's row: no phase 1 flown, its oracle without one either, SPEC §7's
    oracle (the lawnmower first) beside it; a planned mission's row: the lawnmower, the two
    oracles the same; a general row of a sonar that errs likewise; a fleet's: no phase 1 of
    its own recorded."""
    text = """
[[grid]]
seed = [2]
n = [12]
flat = [0.55]

[[grid]]
seed = [2]
n = [12]
flat = [0.55]
search = ["plan"]

[[grid]]
seed = [2]
n = [12]
fractions = ["0.5,0.2,0.1,0.2"]
mines = ["0.02"]
sensor = ["default"]

[[grid]]
seed = [2]
n = [12]
flat = [0.55]
vehicles = [2]
"""
    paths, plan, general, fleet = (run_task(t) for t in read_spec(spec(tmp_path, text)))
    assert [r["error"] for r in (paths, plan, general, fleet)] == [None] * 4
    assert paths["flown_phase1"] == "none"
    assert paths["lawnmower_oracle_distance_m"] > paths["oracle_distance_m"]
    assert paths["lawnmower_oracle_distance_m"] == plan["oracle_distance_m"]
    assert plan["flown_phase1"] == "lawnmower"
    assert plan["lawnmower_oracle_distance_m"] == plan["oracle_distance_m"]
    assert general["flown_phase1"] == "lawnmower"
    assert general["lawnmower_oracle_distance_m"] == general["oracle_distance_m"]
    assert fleet["flown_phase1"] is None
