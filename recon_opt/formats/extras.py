"""The optional parts of the package and the extra that installs each.

The core (``pip install recon-opt``) solves, flies missions and exports PDDL; figures need the
``plot`` extra, studies the ``studies`` extra and mission files on the globe the ``geo``
extra.  :func:`require` checks for a feature's
modules without importing them and, when one is missing, raises :class:`MissingExtraError`
with one line naming the extra to install; the command line prints that line and exits 2.
"""

from __future__ import annotations

import importlib.util
from typing import NamedTuple

__all__ = ["FEATURES", "Feature", "MissingExtraError", "require"]


class Feature(NamedTuple):
    """An optional part of the package: the extra that installs it and the modules it needs."""

    extra: str
    modules: tuple[str, ...]


FEATURES: dict[str, Feature] = {
    "figures": Feature("plot", ("matplotlib",)),
    "studies": Feature("studies", ("dask.distributed", "pyarrow")),
    "mission files": Feature("geo", ("pyproj",)),
    "seabed products": Feature("geo", ("pyproj", "rasterio", "shapely")),
    "operating areas": Feature("geo", ("pyproj", "shapely")),
}
"""The optional features by name (the name is what the error message says needs them)."""


class MissingExtraError(ImportError):
    """A feature was asked for whose extra is not installed; the message is one line that
    names the modules missing and the ``pip install`` that brings them."""


def _installed(module: str) -> bool:
    """Whether ``module`` can be imported (found on the path; nothing is imported but its
    parent packages)."""
    try:
        return importlib.util.find_spec(module) is not None
    except ImportError:  # a parent package is missing
        return False


def require(*features: str) -> None:
    """Raise :class:`MissingExtraError` unless the modules of every named feature (keys of
    :data:`FEATURES`) are installed.

    Parameters
    ----------
    *features
        The features about to be used, e.g. ``"figures"``.

    Raises
    ------
    MissingExtraError
        One line for all the features missing a module, e.g. ``figures need matplotlib: pip
        install 'recon-opt[plot]'``.

    Examples
    --------
    >>> require("figures", "studies")  # installed: nothing happens
    """
    missing: list[tuple[str, list[str]]] = []
    for name in features:
        absent = [m for m in FEATURES[name].modules if not _installed(m)]
        if absent:
            missing.append((name, absent))
    if missing:
        needs = "; ".join(f"{name} need {' and '.join(mods)}" for name, mods in missing)
        extras = ",".join(FEATURES[name].extra for name, _ in missing)
        raise MissingExtraError(f"{needs}: pip install 'recon-opt[{extras}]'")
