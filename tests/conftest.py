"""Shared fixtures and helpers: tiny worlds with known answers."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from recon_opt.models import CellState, Knowledge

_CODES = {"?": CellState.UNKNOWN, ".": CellState.FLAT, "#": CellState.COMPLEX}


def knowledge_from_text(text: str, side_m: float = 2000.0) -> Knowledge:
    """Knowledge from a map of ``?`` unknown, ``.`` flat, ``#`` complex."""
    rows = [r for r in textwrap.dedent(text).strip().splitlines()]
    state = np.array([[_CODES[ch] for ch in row] for row in rows], dtype=np.int8)
    return Knowledge(state, side_m)


def mission_refusal(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """``recon-opt mission --n 8 ARGV`` exits 2 without a traceback; what it says."""
    from recon_opt.cli import main

    assert main(["mission", "--n", "8", *argv]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator, the same in every test."""
    return np.random.default_rng(12345)
