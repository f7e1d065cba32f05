"""``python -m recon_opt``: the command line."""

import sys

from recon_opt.cli import main

sys.exit(main())
