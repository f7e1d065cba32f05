"""Where the tests' files are, whichever folder of ``tests/`` a test module sits in."""

from __future__ import annotations

from pathlib import Path

TESTS = Path(__file__).resolve().parent
"""The ``tests/`` folder."""

ROOT = TESTS.parent
"""The repository (the package, ``experiments/``, ``README.md``)."""

DATA = TESTS / "data"
"""The benchmark files the tests read (``tests/data/README.md`` says where they come from)."""
