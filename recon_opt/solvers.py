"""The solver's earlier home, kept so that ``from recon_opt.solvers import solve`` works.

Everything lives in :mod:`recon_opt.orienteering` now.
"""

from recon_opt.orienteering import METHODS, solve

__all__ = ["METHODS", "solve"]
