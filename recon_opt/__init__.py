"""recon_opt: plan autonomous underwater reconnaissance for a safe corridor.

The data flows one way: seabed → survey → hypotheses → instance → solver →
plan → schedule → PDDL / mission.
"""

import logging

__version__ = "0.2.0"
"""The package version; it changes whenever what an unset option means does (0.2.0: issue 16's
defaults), so that a study's task key never names flights of two different defaults."""

logging.getLogger("recon_opt").addHandler(logging.NullHandler())

__all__ = ["__version__"]
