"""The general world's documents (SPEC §9): four-class seabeds with their mines, sensor files
(TOML), and the sensing a mission flew with.

A four-class seabed is a ``recon_opt.seabed`` document whose ``rows`` use ``.~+#`` and whose
optional ``mines`` rows mark each mine with ``*``; a two-class reader refuses it (it cannot
fly it). A sensor file holds ``confusion`` (four rows of four), ``detection`` and
``false_alarm`` (four each), per class in the order flat, rippled, mixed, complex.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from recon_opt.formats.documents import Document, check_header, header, read_document, read_text
from recon_opt.models import DEFAULT_SIDE_M, ReconInputError
from recon_opt.models.classes import TODAYS_MINES, MinedSeabed
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.world.terrain import mined_seabed_from_ascii

__all__ = [
    "SENSOR_KEYS",
    "is_four_class",
    "mined_seabed_from_dict",
    "mined_seabed_to_dict",
    "read_mined_seabed",
    "read_sensor",
    "sensing_from_dict",
    "sensor_from_dict",
]

SENSOR_KEYS = ("confusion", "detection", "false_alarm")
"""The keys of a sensor file, each required."""


def mined_seabed_to_dict(truth: MinedSeabed) -> Document:
    """A four-class seabed as a JSON-ready dict: ``rows`` of classes, ``mines`` rows."""
    return {
        **header("seabed"),
        "side_m": truth.side_m,
        "rows": truth.to_ascii().splitlines(),
        "mines": truth.mines_ascii().splitlines(),
    }


def mined_seabed_from_dict(
    doc: object, mine_density: object = TODAYS_MINES, seed: int = 0
) -> MinedSeabed:
    """The four-class seabed of a ``recon_opt.seabed`` document; without ``mines`` rows the
    mines are drawn from ``mine_density`` with ``seed``."""
    d = check_header(doc, "seabed")
    side = d.get("side_m")
    if isinstance(side, bool) or not isinstance(side, int | float):
        raise ReconInputError(f"field 'side_m' must be a number, got {side!r}")
    rows, mines = d.get("rows"), d.get("mines")
    for name, value in (("rows", rows), ("mines", mines)):
        if value is not None and not (
            isinstance(value, list) and all(isinstance(r, str) for r in value)
        ):
            raise ReconInputError(f"field {name!r} must be a list of strings")
    if not rows:
        raise ReconInputError("field 'rows' must be a non-empty list of strings")
    text = "\n".join(rows) + ("\n\n" + "\n".join(mines) if mines else "")
    return mined_seabed_from_ascii(text, float(side), mine_density, seed)


def read_mined_seabed(
    path: str | Path,
    side_m: float = DEFAULT_SIDE_M,
    mine_density: object = TODAYS_MINES,
    seed: int = 0,
) -> MinedSeabed:
    """Read a four-class seabed: an ASCII map (``.~+#``, optionally a block of mines) of an
    area ``side_m`` metres across, or seabed JSON (which holds its side)."""
    p = Path(path)
    text = read_text(p, "map file")
    try:
        if text.lstrip().startswith("{"):
            return mined_seabed_from_dict(read_document(p), mine_density, seed)
        return mined_seabed_from_ascii(text, side_m, mine_density, seed)
    except ReconInputError as exc:
        raise ReconInputError(f"map file {str(p)!r}: {exc}") from None


def is_four_class(path: str | Path) -> bool:
    """Whether a map file uses a rippled or mixed class, or marks mines: it needs the general
    world to fly."""
    text = read_text(path, "map file")
    if text.lstrip().startswith("{"):
        doc = read_document(path)
        rows = doc.get("rows")
        marks = (
            "".join(rows)
            if isinstance(rows, list) and all(isinstance(r, str) for r in rows)
            else ""
        )
        return "mines" in doc or any(ch in marks for ch in "~+")
    body = text.strip()
    return any(ch in body for ch in "~+*") or "\n\n" in body.replace("\r", "")


def sensor_from_dict(doc: Any, where: str = "sensor") -> Sensor:
    """A sensor from a table of :data:`SENSOR_KEYS`; an unknown or missing key is an error."""
    if not isinstance(doc, dict):
        raise ReconInputError(f"{where} must be a table of {', '.join(SENSOR_KEYS)}")
    unknown = sorted(set(doc) - set(SENSOR_KEYS))
    if unknown:
        raise ReconInputError(
            f"{where}: unknown key {unknown[0]!r} (keys: {', '.join(SENSOR_KEYS)})"
        )
    missing = [k for k in SENSOR_KEYS if k not in doc]
    if missing:
        raise ReconInputError(f"{where}: missing key {missing[0]!r}")
    try:
        return Sensor(doc["confusion"], doc["detection"], doc["false_alarm"])
    except ReconInputError as exc:
        raise ReconInputError(f"{where}: {exc}") from None


def read_sensor(path: str | Path) -> Sensor:
    """Read a sensor file (TOML)."""
    p = Path(path)
    text = read_text(p, "sensor file")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ReconInputError(f"sensor file {str(p)!r} is not valid TOML: {exc}") from None
    return sensor_from_dict(doc, f"sensor file {str(p)!r}")


def sensing_from_dict(doc: object, where: str = "sensing") -> Sensing:
    """The sensing of :func:`sensing_to_dict`'s document."""
    keys = ("sensor", "mine_density", "max_risk", "pass_cap")
    if not isinstance(doc, dict) or not set(keys) <= set(doc) <= {*keys, "look_worth_m"}:
        raise ReconInputError(
            f"field {where!r} must be an object of {', '.join(keys)} (and look_worth_m)"
        )
    try:
        return Sensing(
            sensor_from_dict(doc["sensor"], f"field '{where}.sensor'"),
            doc["mine_density"],
            doc["max_risk"],
            doc["pass_cap"],
            doc.get("look_worth_m", 0.0),
        )
    except ReconInputError as exc:
        raise ReconInputError(f"field {where!r}: {exc}") from None
