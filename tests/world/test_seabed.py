"""Seabed generators, maps and arrays."""

from __future__ import annotations

import numpy as np
import pytest

from recon_opt.models import ReconInputError, Seabed
from recon_opt.world.seabed import random_seabed, seabed_from_array, seabed_from_ascii


def test_same_seed_same_seabed() -> None:
    """One seed fixes the seabed; another seed gives another."""
    a = random_seabed(20, 0.5, 2.0, seed=7)
    assert a == random_seabed(20, 0.5, 2.0, seed=7)
    assert a != random_seabed(20, 0.5, 2.0, seed=8)


@pytest.mark.parametrize("fraction", [0.0, 0.13, 0.5, 0.77, 1.0])
def test_flat_fraction_is_exact(fraction: float) -> None:
    """The generator makes round(f · n²) cells flat."""
    sb = random_seabed(17, fraction, 1.5, seed=1)
    assert int(sb.flat.sum()) == round(fraction * 17 * 17)


def test_correlation_makes_neighbours_alike() -> None:
    """Longer correlation lengths make 4-neighbours agree more often."""

    def agreement(sb: Seabed) -> float:
        f = sb.flat
        return float(((f[1:] == f[:-1]).mean() + (f[:, 1:] == f[:, :-1]).mean()) / 2)

    white = np.mean([agreement(random_seabed(30, 0.5, 0.0, s)) for s in range(5)])
    smooth = np.mean([agreement(random_seabed(30, 0.5, 3.0, s)) for s in range(5)])
    assert white < 0.6 < 0.8 < smooth


def test_ascii_round_trip() -> None:
    """An ASCII map reads back to the same text."""
    text = "..#\n#..\n.#."
    assert seabed_from_ascii(text).to_ascii() == text
    assert seabed_from_ascii("\n\n" + text + "\n\n").to_ascii() == text


def test_array_source() -> None:
    """Nonzero entries of an array are flat."""
    sb = seabed_from_array([[1, 0, 1], [0, 0, 0], [2.5, 0, 1]])
    assert sb.to_ascii() == ".#.\n###\n.#."


def test_seabed_is_read_only() -> None:
    """The truth cannot be changed in place."""
    sb = random_seabed(5, 0.5, 1.0, 0)
    with pytest.raises(ValueError, match="read-only"):
        sb.flat[0, 0] = True


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: random_seabed(2), "n must be an integer of at least 3, got n=2"),
        (lambda: random_seabed(-4), "n=-4"),
        (lambda: random_seabed(10, 1.5), "flat fraction must lie in \\[0, 1\\], got 1.5"),
        (lambda: random_seabed(10, -0.1), "got -0.1"),
        (lambda: random_seabed(10, 0.5, -1.0), "correlation length must be finite and >= 0"),
        (lambda: random_seabed(10, 0.5, float("nan")), "correlation length"),
        (lambda: random_seabed(10, side_m=0.0), "side_m must be a positive"),
        (lambda: seabed_from_ascii("..\n...\n..."), "ragged: row 2 has 3 cells, row 1 has 2"),
        (lambda: seabed_from_ascii("...\n.x.\n..."), "unknown character 'x' at row 2, column 2"),
        (lambda: seabed_from_ascii(""), "empty"),
        (lambda: seabed_from_ascii("\n  \n"), "empty"),
        (lambda: seabed_from_ascii("....\n....\n...."), "must be square"),
        (lambda: seabed_from_ascii("..\n.."), "n must be at least 3"),
        (lambda: seabed_from_array([[1.0, np.nan, 1], [1, 1, 1], [1, 1, 1]]), "non-finite"),
        (lambda: seabed_from_array(np.ones((3, 4))), "square"),
        (lambda: seabed_from_array([["a", "b", "c"]] * 3), "numeric or boolean"),
    ],
)
def test_bad_input(make: object, message: str) -> None:
    """Each bad input raises ReconInputError naming the field and value."""
    with pytest.raises(ReconInputError, match=message):
        make()  # type: ignore[operator]
