"""Fleet files (TOML): a fleet read, and bad files refused naming what is wrong."""

from __future__ import annotations

import pytest

from recon_opt.fleet.file import fleet_from_toml
from recon_opt.models import ReconInputError


def test_a_fleet_file() -> None:
    text = """
        [[vehicle]]
        name = "remus-1"
        start = [0, 0]

        [[vehicle]]
        name = "remus-2"
        speed = 2.0
        endurance = 50000
    """
    a, b = fleet_from_toml(text)
    assert (a.name, a.speed_mps, a.start) == ("remus-1", 1.5, (0, 0))
    assert (b.name, b.speed_mps, b.endurance_m, b.start) == ("remus-2", 2.0, 50000.0, None)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[[vehicle]\nname = 'a'", "not valid TOML"),
        ("speed = 2", "unknown table or key 'speed'"),
        ("", "at least one \\[\\[vehicle\\]\\]"),
        ("[[vehicle]]\nspeed = 2.0", "vehicle 1: field 'name' is missing"),
        ("[[vehicle]]\nname = 'a'\n[[vehicle]]\nname = 'b'\nsped = 1", "vehicle 2: unknown field"),
        ("[[vehicle]]\nname = 'a'\nspeed = 'fast'", "vehicle 'a': speed must be a positive"),
        ("[[vehicle]]\nname = 'a'\nstart = [1]", "vehicle 1: field 'start' must be"),
        ("[[vehicle]]\nname = 'a'\nstart = [1, 2.5]", "vehicle 'a': start must be a cell"),
    ],
)
def test_bad_fleet_files(text: str, message: str) -> None:
    with pytest.raises(ReconInputError, match=message):
        fleet_from_toml(text)
