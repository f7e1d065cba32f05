"""The code version a study's rows record."""

from __future__ import annotations

from recon_opt import __version__
from recon_opt.studies.provenance import code_version
from tests.paths import ROOT


def test_the_code_version_names_the_commit_of_a_checkout() -> None:
    """In a git checkout (as CI runs the tests) the version carries its commit; else it is
    the package version."""
    checkout = (ROOT / ".git").exists()
    assert (
        code_version().startswith(__version__ + "+g") if checkout else code_version() == __version__
    )
