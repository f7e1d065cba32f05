"""Whole-number prizes: the objective step, the margin a MIP's proof keeps from it, and bounds
rounded down to a multiple of it."""

from __future__ import annotations

import numpy as np
import pytest

from recon_opt.models import OrienteeringProblem
from recon_opt.models.problem import STEP_MARGIN


def _problem(prizes: list[float], alpha: float = 0.0) -> OrienteeringProblem:
    n = len(prizes)
    d = np.ones((n, n)) - np.eye(n)
    return OrienteeringProblem.from_node_prizes(d, prizes, 0, budget=10.0, alpha=alpha)


@pytest.mark.parametrize(
    ("prizes", "step", "margin"),
    [
        ([0, 5, 10, 15], 5.0, 5 * STEP_MARGIN),  # a thousandth of a step
        ([0] + [1] * 4000, 1.0, 4e-3),  # 1e-6 of the prizes' sum is more
        ([0, 2.5, 5], 0.0, 0.0),  # not whole numbers: no step
    ],
)
def test_the_step_and_its_margin(prizes: list[float], step: float, margin: float) -> None:
    p = _problem(prizes)
    assert p.objective_step == step
    assert p.step_margin == pytest.approx(margin)
    assert p.step_gap == pytest.approx(max(1e-6, step - margin))


def test_a_length_term_has_no_step() -> None:
    assert _problem([0, 5, 10], alpha=1.0).objective_step == 0


@pytest.mark.parametrize(
    ("bound", "rounded"),
    [
        (204.9999, 205.0),  # a rounding error under 205 still reaches it
        (205.0, 205.0),
        (204.99, 200.0),  # a bound that stopped within the MIP's gap proves 200
        (200.0 + 5 - 5 * STEP_MARGIN, 200.0),
        (float("inf"), float("inf")),
    ],
)
def test_bounds_round_down_to_a_multiple(bound: float, rounded: float) -> None:
    assert _problem([0, 5, 10, 15]).round_down(bound) == rounded
