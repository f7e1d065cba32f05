"""``python -m recon_opt``: the command line."""

from recon_opt.cli import entry

entry()
