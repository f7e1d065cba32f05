"""The options of ``recon-opt survey``: the seabed, the rewards, and the files to write."""

from __future__ import annotations

import argparse
from pathlib import Path

from recon_opt.options.arguments import (
    anchor_spacing_arg,
    reward_args,
    save_map_arg,
    seabed_args,
    sonar_arg,
)

__all__ = ["add_survey_options"]


def add_survey_options(survey: argparse.ArgumentParser) -> None:
    """The seabed, the sonar's range, the hypotheses' rewards, ``--out``, ``--figure``,
    ``--save-map``, ``--force``."""
    seabed_args(survey)
    sonar_arg(survey)
    anchor_spacing_arg(survey)
    reward_args(survey)
    survey.add_argument("--out", type=Path, help="write the instance as JSON to this file")
    survey.add_argument(
        "--figure", type=Path, help="write the survey figure (.png, .svg or .pdf) to this file"
    )
    save_map_arg(survey)
    survey.add_argument("--force", action="store_true", help="overwrite existing output files")
