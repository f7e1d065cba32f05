"""Calibration of the flat-chance estimate on the mission study's seabeds, after the lawnmower.

For each of the 270 seabeds (20 × 20, flat 0.45 / 0.55 / 0.65 × correlation 1 / 2 / 3 × seeds
0–29) the lawnmower is flown, the estimate of :mod:`recon_opt.world.flat_chance` is made from what
it saw, and every cell it did not see is scored against the truth: a reliability table (predicted
chance against observed frequency), the Brier score beside that of the observed flat fraction
alone, and how often each correlation length was chosen.

Run: ``.venv/bin/python experiments/flat_chance_calibration.py`` (about 15 s).
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from recon_opt.formats.tables import markdown_table
from recon_opt.mission.loop import run_phase1
from recon_opt.world.flat_chance import fit_length, flat_chance, reliability
from recon_opt.world.seabed import random_seabed


def main() -> None:
    predicted, prior, truth = [], [], []
    lengths: Counter[tuple[float, float]] = Counter()
    for flat in (0.45, 0.55, 0.65):
        for corr in (1.0, 2.0, 3.0):
            for seed in range(30):
                seabed = random_seabed(20, flat, corr, seed)
                knowledge = run_phase1(seabed).knowledge
                length = fit_length(knowledge)
                lengths[(corr, length)] += 1
                unknown = knowledge.unknown_mask
                seen = knowledge.known_flat.sum() + knowledge.known_complex.sum()
                predicted.append(flat_chance(knowledge, length)[unknown])
                prior.append(np.full(unknown.sum(), knowledge.known_flat.sum() / seen))
                truth.append(seabed.flat[unknown])
    p, f, t = np.concatenate(predicted), np.concatenate(prior), np.concatenate(truth)
    rows = [
        [f"{b.low:.1f}–{b.high:.1f}", b.cells, f"{b.predicted:.3f}", f"{b.observed:.3f}"]
        for b in reliability(p, t)
    ]
    print(markdown_table(["predicted", "cells", "mean predicted", "flat in truth"], rows))
    print(
        f"\nBrier score on {t.size} unknown cells: {np.mean((p - t) ** 2):.4f} "
        f"(the observed flat fraction alone: {np.mean((f - t) ** 2):.4f})"
    )
    print("correlation length chosen (seabed correlation, length: seabeds):")
    print(", ".join(f"{c:g}, {length:g}: {k}" for (c, length), k in sorted(lengths.items())))


if __name__ == "__main__":
    main()
