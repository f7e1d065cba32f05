"""Every mission is checked against the ground truth: a wrong outcome is a bug, never a result."""

from __future__ import annotations

import itertools

from recon_opt.models import Cell, MissionLog, Outcome, Seabed
from recon_opt.models.grid import supercover
from recon_opt.world.corridors import flat_corridor_exists

__all__ = ["AuditError", "audit"]


class AuditError(RuntimeError):
    """A mission's outcome disagrees with the ground truth: a bug, never a result."""


def audit(log: MissionLog, seabed: Seabed) -> None:
    """Check a mission's outcome against the ground truth; raise :class:`AuditError` if it is wrong.

    A confirmed corridor, and the shortest known one reported beside it, must join
    column 0 to column n − 1 and every cell their segments touch must be flat in truth;
    "no passage" must be true.
    """
    if log.outcome is Outcome.CORRIDOR:
        _check_corridor(log.corridor, seabed, "the confirmed corridor")
        if log.known_corridor:
            _check_corridor(log.known_corridor, seabed, "the shortest known corridor")
    elif log.outcome is Outcome.NO_PASSAGE and flat_corridor_exists(seabed):
        raise AuditError("the mission reported no passage, but a flat corridor exists")


def _check_corridor(verts: tuple[Cell, ...], seabed: Seabed, what: str) -> None:
    n = seabed.n
    if not verts or {verts[0][1], verts[-1][1]} != {0, n - 1}:
        raise AuditError(f"{what} does not join column 0 to column {n - 1}: {verts}")
    touched = {c for a, b in itertools.pairwise(verts) for c in supercover(a, b)}
    touched.add(verts[0])
    bad = sorted(c for c in touched if not seabed.flat[c])
    if bad:
        raise AuditError(f"{what} touches complex cells {bad[:5]}")
