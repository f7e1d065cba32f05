"""Small recon rounds for the PDDL tests: the first round after the lawnmower on a seeded
seabed of 7 to 10 cells a side."""

from __future__ import annotations

import numpy as np

from recon_opt.mission.loop import run_phase1
from recon_opt.models import ReconInstance
from recon_opt.world.seabed import random_seabed


def round_instance(seed: int) -> ReconInstance:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(7, 11))
    return run_phase1(random_seabed(n, float(rng.uniform(0.4, 0.7)), 1.5, seed)).instance
