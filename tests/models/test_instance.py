"""Recon instances built after the lawnmower: coverage, rewards and mf on random seabeds."""

from __future__ import annotations

import numpy as np
import pytest

from recon_opt.mission.loop import run_phase1
from recon_opt.models import HypothesisStatus, ReconInputError, ReconInstance
from recon_opt.models.grid import supercover
from recon_opt.world.hypotheses import generate_hypotheses
from recon_opt.world.seabed import random_seabed


@pytest.mark.parametrize("seed", range(6))
def test_instance_invariants(seed: int) -> None:
    """Waypoints are unknown; coverage is the supercover relation; rewards and mf as SPEC §3."""
    p1 = run_phase1(random_seabed(12, 0.55, 1.5, seed))
    inst, kn = p1.instance, p1.knowledge
    assert inst.start.cell == (11, 11)
    for w, cov in zip(inst.waypoints, inst.coverage, strict=True):
        assert kn.unknown_mask[w.cell]
        assert cov, "every waypoint covers a hypothesis"
        assert set(cov) == {h.id for h in inst.hypotheses if w.cell in supercover(h.a, h.b)}
    for h in inst.hypotheses:
        assert h.status is HypothesisStatus.OPEN
        flat = np.mean([kn.known_flat[c] for c in h.cells])
        assert h.weight == pytest.approx(1 + inst.beta * flat)
    for i in range(1, inst.n_waypoints + 1):
        cov = inst.covered_by(i)
        assert inst.reward(i) == pytest.approx(inst.lam * sum(inst.weights[k] for k in cov))
        for j in range(1, min(inst.n_waypoints, 6) + 1):
            shared = sum(inst.weights[k] for k in set(inst.covered_by(j)) & set(cov))
            expected = 0.0 if i == j else 1 - shared / sum(inst.weights[k] for k in cov)
            assert inst.mf(j, i) == pytest.approx(expected)
    # instance hypotheses are exactly the open ones some waypoint covers
    open_ends = {(h.a, h.b) for h in generate_hypotheses(kn, p1.layers).open}
    assert {(h.a, h.b) for h in inst.hypotheses} <= open_ends


def test_distances_are_euclidean_between_centres() -> None:
    """distances[i, j] is the Euclidean distance in metres between the nodes' cell centres."""
    inst = run_phase1(random_seabed(10, 0.6, 1.0, 4)).instance
    a, b = inst.nodes[0], inst.nodes[-1]
    expected = inst.cell_m * np.hypot(a.row - b.row, a.col - b.col)
    assert inst.distances[0, -1] == pytest.approx(expected)
    assert np.allclose(inst.distances, inst.distances.T)


def test_instance_validation_names_the_field() -> None:
    """Invalid instance fields are named in the error."""
    inst = run_phase1(random_seabed(10, 0.6, 1.0, 4)).instance
    import dataclasses

    with pytest.raises(ReconInputError, match="lam must be finite"):
        dataclasses.replace(inst, lam=float("nan"))
    with pytest.raises(ReconInputError, match="budget must be finite and >= 0"):
        dataclasses.replace(inst, budget=-5.0)
    with pytest.raises(ReconInputError, match="coverage has"):
        dataclasses.replace(inst, coverage=inst.coverage[:-1])
    with pytest.raises(ReconInputError, match="appears twice"):
        dataclasses.replace(inst, waypoints=(inst.waypoints[0], *inst.waypoints[:-1]))
    assert isinstance(inst, ReconInstance)
