"""Calibration of the chained chance on the path search's attempts.

On each seabed (the mission study's seeds 0–14 at flat 0.45 / 0.55 / 0.65 × correlation
1 / 2 / 3, and the development block, seeds 100–159 with flat (0.5, 0.55, 0.6, 0.65)[i mod 4] and
correlation (1, 2, 3)[i mod 3] for seed 100 + i) the lawnmower is flown, then up to three
attempts of the path search (:func:`recon_opt.mission.paths.path_step`, barrier checks off),
each flown until it confirms its corridor or fails.  Each attempt's corridor is scored against
the truth: the chance that all its unknown cells are flat, chained
(:class:`~recon_opt.world.chained_chance.ChainedChance`) with the chain weight fitted per
attempt and with each fixed weight, against whether they all were.  Printed: the mean
log-likelihood of the outcomes per correlation and in all, a reliability table of the fitted
weight, and the weights it chose.

Run: ``.venv/bin/python experiments/chained_chance_calibration.py`` (about a minute).
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from recon_opt.formats.tables import markdown_table
from recon_opt.mission.paths import fly_attempt, path_step
from recon_opt.mission.vehicle import AUV
from recon_opt.models import Phase
from recon_opt.world.chained_chance import ChainedChance
from recon_opt.world.flat_chance import reliability
from recon_opt.world.seabed import random_seabed
from recon_opt.world.survey import lawnmower_route

FIXED = (0.0, 1.0, 2.0, 4.0, 8.0)
ATTEMPTS = 3


def seabeds() -> list[tuple[float, float, int]]:
    """(flat, correlation, seed) of every seabed scored."""
    out = [(f, c, s) for f in (0.45, 0.55, 0.65) for c in (1.0, 2.0, 3.0) for s in range(15)]
    out += [((0.5, 0.55, 0.6, 0.65)[i % 4], (1.0, 2.0, 3.0)[i % 3], 100 + i) for i in range(60)]
    return out


def main() -> None:
    rows: list[tuple[float, dict[str, float], bool]] = []
    chosen: Counter[tuple[float, float]] = Counter()
    for flat, corr, seed in seabeds():
        seabed = random_seabed(20, flat, corr, seed)
        v = AUV(seabed, 1e6)
        v.fly_route(lawnmower_route(20)[1:], Phase.SURVEY)
        for _ in range(ATTEMPTS):
            attempt = path_step(v.knowledge, v.pos, v.swath, barrier_check=False).attempt
            if attempt is None:
                break
            cells = attempt.corridor.cells
            fitted = ChainedChance(v.knowledge)
            chosen[(corr, fitted.weight)] += 1
            chances = {"fitted": fitted.chance(cells, True)}
            for w in FIXED:
                chances[f"{w:g}"] = ChainedChance(v.knowledge, fitted.length, w).chance(cells, True)
            rows.append((corr, chances, all(seabed.flat[c] for c in cells)))
            if fly_attempt(v, attempt):
                break
    names = ["fitted", *(f"{w:g}" for w in FIXED)]
    table = []
    for corr in (1.0, 2.0, 3.0, None):
        part = [r for r in rows if corr is None or r[0] == corr]
        held = np.array([r[2] for r in part])
        scores = []
        for name in names:
            p = np.clip([r[1][name] for r in part], 1e-4, 1 - 1e-4)
            scores.append(f"{np.mean(np.where(held, np.log(p), np.log(1 - p))):.3f}")
        table.append(["all" if corr is None else f"{corr:g}", len(part), *scores])
    print(markdown_table(["correlation", "attempts", *(f"c = {n}" for n in names)], table))
    p = np.array([r[1]["fitted"] for r in rows])
    held = np.array([r[2] for r in rows])
    bins = [
        [f"{b.low:.1f}–{b.high:.1f}", b.cells, f"{b.predicted:.3f}", f"{b.observed:.3f}"]
        for b in reliability(p, held)
    ]
    print()
    print(markdown_table(["chance (fitted)", "attempts", "mean chance", "held"], bins))
    print("\nchain weight chosen (correlation, weight: attempts):")
    print(", ".join(f"{c:g}, {w:g}: {k}" for (c, w), k in sorted(chosen.items())))


if __name__ == "__main__":
    main()
