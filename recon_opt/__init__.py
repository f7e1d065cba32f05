"""recon_opt: plan autonomous underwater reconnaissance for a safe corridor.

The data flows one way: seabed → survey → hypotheses → instance → solver →
plan → schedule → PDDL / mission.
"""

import logging

__version__ = "0.1.0"

logging.getLogger("recon_opt").addHandler(logging.NullHandler())

__all__ = ["__version__"]
