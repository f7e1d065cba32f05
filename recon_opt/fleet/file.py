"""Fleet files: heterogeneous assets in TOML, one ``[[vehicle]]`` table each.

.. code-block:: toml

    [[vehicle]]
    name = "remus-1"
    speed = 1.5          # m/s (default 1.5)
    endurance = 60000    # metres (default 100 km)
    start = [0, 0]       # launch cell [row, col] (default: the start of its lawnmower piece)
    sonar_range = 50     # metres each side of its track its sonar observes (default 50)

    [[vehicle]]
    name = "remus-2"
    speed = 2.0
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from recon_opt.formats.documents import read_text
from recon_opt.models import DEFAULT_SONAR_RANGE_M, ReconInputError
from recon_opt.models.fleet import DEFAULT_ENDURANCE_M, DEFAULT_SPEED_MPS, Asset

__all__ = ["fleet_from_toml", "read_fleet"]

_KEYS = {"name", "speed", "endurance", "start", "sonar_range"}


def read_fleet(path: str | Path) -> tuple[Asset, ...]:
    """The vehicles of a fleet file (errors name the file, the vehicle and the field)."""
    text = read_text(path, "fleet file")
    try:
        return fleet_from_toml(text)
    except ReconInputError as exc:
        raise ReconInputError(f"{path}: {exc}") from None


def fleet_from_toml(text: str) -> tuple[Asset, ...]:
    """The vehicles of a fleet file's text.

    Examples
    --------
    >>> fleet_from_toml('[[vehicle]]\\nname = "a"\\nspeed = 2.0\\nstart = [0, 3]')
    (Asset(name='a', speed_mps=2.0, endurance_m=100000.0, start=(0, 3), sonar_range_m=50.0),)
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ReconInputError(f"not valid TOML: {exc}") from None
    unknown = sorted(set(doc) - {"vehicle"})
    if unknown:
        raise ReconInputError(f"unknown table or key {unknown[0]!r} (a fleet file has [[vehicle]])")
    tables = doc.get("vehicle")
    if not isinstance(tables, list) or not tables:
        raise ReconInputError("a fleet file needs at least one [[vehicle]] table")
    return tuple(_asset(t, k) for k, t in enumerate(tables, start=1))


def _asset(table: dict[str, Any], k: int) -> Asset:
    where = f"vehicle {k}"
    unknown = sorted(set(table) - _KEYS)
    if unknown:
        keys = ", ".join(sorted(_KEYS))
        raise ReconInputError(f"{where}: unknown field {unknown[0]!r} (fields: {keys})")
    if "name" not in table:
        raise ReconInputError(f"{where}: field 'name' is missing")
    start = table.get("start")
    if start is not None:
        if not (isinstance(start, list) and len(start) == 2):
            raise ReconInputError(f"{where}: field 'start' must be [row, col], got {start!r}")
        start = tuple(start)
    return Asset(
        name=table["name"],
        speed_mps=table.get("speed", DEFAULT_SPEED_MPS),
        endurance_m=table.get("endurance", DEFAULT_ENDURANCE_M),
        start=start,
        sonar_range_m=table.get("sonar_range", DEFAULT_SONAR_RANGE_M),
    )
