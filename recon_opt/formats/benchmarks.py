"""Readers of the classic orienteering benchmarks (Tsiligirides/Chao ``.txt``, OPLib ``.oplib``).

Tsiligirides and Chao files: line 1 is ``Tmax P``; then one point per line, ``x y score``;
point 0 is the start and point 1 the end; distances are exact Euclidean.  Team orienteering
(TOP) files of Chao, Golden & Wasil: ``n``, ``m`` and ``tmax`` lines, then the ``n`` points;
``m`` identical vehicles from the first point to the last, each within ``tmax``
(:func:`read_top`; :func:`read_op` refuses them with that advice).  OPLib files follow
TSPLIB: a header of ``KEY : value`` lines, then sections; node 1 is the depot of a closed tour
whose score counts; distances follow the TSPLIB rule of ``EDGE_WEIGHT_TYPE`` (EUC_2D, ATT,
GEO, EXPLICIT with LOWER_DIAG_ROW or UPPER_ROW).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from recon_opt.formats.documents import read_text
from recon_opt.models import EndRule, OrienteeringProblem, ReconInputError, Vehicle
from recon_opt.world.sizes import check_problem_fits

__all__ = ["read_op", "read_oplib", "read_top", "tsplib_distances"]


def _text(path: str | Path) -> str:
    return read_text(path, "benchmark file")


def _number(token: str, where: str) -> float:
    try:
        value = float(token)
    except ValueError:
        raise ReconInputError(f"{where}: {token!r} is not a number") from None
    if not math.isfinite(value):
        raise ReconInputError(f"{where}: {token!r} is not a finite number")
    return value


def read_op(path: str | Path) -> OrienteeringProblem:
    """A Tsiligirides or Chao instance: start 0, end 1, budget Tmax, node prizes.

    Examples
    --------
    >>> import tempfile, os
    >>> f = tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False)
    >>> _ = f.write("10\\t1\\n0\\t0\\t0\\n3\\t0\\t0\\n1\\t1\\t5\\n"); f.close()
    >>> p = read_op(f.name); os.unlink(f.name)
    >>> p.n_nodes, p.budget, p.end.value, p.end_node
    (3, 10.0, 'fixed', 1)
    """
    name = Path(path).name
    lines = [ln for ln in _text(path).splitlines() if ln.strip()]
    if len(lines) < 3:
        raise ReconInputError(f"{name}: truncated: a Tmax line and at least 2 points are needed")
    head = lines[0].split()
    if head[:1] == ["n"]:
        m_line = lines[1].split()
        vehicles = m_line[1] if len(m_line) == 2 and m_line[0] == "m" else "?"
        raise ReconInputError(
            f"{name}: a team orienteering (TOP) file ('n', 'm', 'tmax' lines) for "
            f"m = {vehicles} vehicles: read it with --format top (read_top)"
        )
    if len(head) != 2:
        raise ReconInputError(f"{name} line 1: expected 'Tmax P', got {lines[0]!r}")
    tmax = _number(head[0], f"{name} line 1")
    if tmax < 0:
        raise ReconInputError(f"{name} line 1: budget Tmax must be >= 0, got {tmax}")
    paths = _number(head[1], f"{name} line 1")
    if paths != 1:
        raise ReconInputError(
            f"{name} line 1: P = {head[1]} paths; a single-path orienteering file has P = 1 "
            "(several paths are a team problem)"
        )
    dist, score = _points(lines[1:], name, first_line=2)
    return OrienteeringProblem.from_node_prizes(
        dist, score, 0, budget=tmax, end=EndRule.FIXED, end_node=1, name=Path(path).stem
    )


def _points(
    lines: list[str], name: str, first_line: int
) -> tuple[NDArray[np.float64], list[float]]:
    """Exact Euclidean distances and scores of ``x y score`` lines (numbered from
    ``first_line`` in messages)."""
    check_problem_fits(len(lines), name)
    xy, score = [], []
    for i, line in enumerate(lines, start=first_line):
        parts = line.split()
        if len(parts) != 3:
            raise ReconInputError(f"{name} line {i}: expected 'x y score', got {line!r}")
        x, y, sc = (_number(t, f"{name} line {i}") for t in parts)
        xy.append((x, y))
        score.append(sc)
    pts = np.array(xy)
    with np.errstate(over="ignore", invalid="ignore"):
        dist = np.sqrt(((pts[:, None, :] - pts[None, :, :]) ** 2).sum(axis=2))
    return _finite(dist, pts, lambda k: f"{name} line {first_line + k}"), score


def _finite(
    dist: NDArray[np.float64], coords: NDArray[np.float64], where: Callable[[int], str]
) -> NDArray[np.float64]:
    """``dist``, if every distance is finite; otherwise an error naming (``where(k)``) the
    point of largest coordinates among those whose distances overflow."""
    bad = ~np.isfinite(dist).all(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[np.abs(coords[bad]).max(axis=1).argmax()])
        shown = ", ".join(f"{v:g}" for v in coords[k])
        raise ReconInputError(f"{where(k)}: coordinates {shown} are too large for a distance")
    return dist


def read_top(path: str | Path) -> OrienteeringProblem:
    """A team orienteering (TOP) file of Chao, Golden & Wasil: ``m`` identical vehicles from
    the first point to the last, each path within ``tmax``, every score counted once.

    Examples
    --------
    >>> import tempfile, os
    >>> f = tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False)
    >>> _ = f.write("n 3\\nm 2\\ntmax 5\\n0\\t0\\t0\\n1\\t1\\t7\\n2\\t0\\t0\\n"); f.close()
    >>> p = read_top(f.name); os.unlink(f.name)
    >>> p.n_vehicles, p.budget, p.vehicle_problem(1).end_node
    (2, 5.0, 2)
    """
    name = Path(path).name
    lines = [ln for ln in _text(path).splitlines() if ln.strip()]
    head: dict[str, float] = {}
    for i, key in enumerate(("n", "m", "tmax")):
        parts = lines[i].split() if i < len(lines) else []
        if len(parts) != 2 or parts[0] != key:
            got = lines[i] if i < len(lines) else "the end of the file"
            raise ReconInputError(f"{name} line {i + 1}: expected '{key} <number>', got {got!r}")
        head[key] = _number(parts[1], f"{name} line {i + 1}")
    n, m, tmax = head["n"], head["m"], head["tmax"]
    if n != int(n) or n < 2:
        raise ReconInputError(f"{name} line 1: n must be a whole number >= 2, got {n:g}")
    if m != int(m) or m < 1:
        raise ReconInputError(f"{name} line 2: m must be a whole number >= 1, got {m:g}")
    if tmax < 0:
        raise ReconInputError(f"{name} line 3: tmax must be >= 0, got {tmax:g}")
    points = lines[3:]
    if len(points) != int(n):
        raise ReconInputError(f"{name}: n = {int(n)} points announced, {len(points)} given")
    dist, score = _points(points, name, first_line=4)
    end = int(n) - 1
    single = OrienteeringProblem.from_node_prizes(
        dist, score, 0, budget=tmax, end=EndRule.FIXED, end_node=end, name=Path(path).stem
    )
    vehicle = Vehicle(0, EndRule.FIXED, end, tmax)
    return OrienteeringProblem.team(single, [vehicle] * int(m))


def _nint(x: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.floor(x + 0.5)


def tsplib_distances(kind: str, coords: NDArray[np.float64]) -> NDArray[np.float64]:
    """TSPLIB distances of ``EDGE_WEIGHT_TYPE`` ``kind`` (EUC_2D, CEIL_2D, ATT or GEO)."""
    dx = coords[:, None, 0] - coords[None, :, 0]
    dy = coords[:, None, 1] - coords[None, :, 1]
    if kind == "EUC_2D":
        return _nint(np.sqrt(dx**2 + dy**2))
    if kind == "CEIL_2D":
        return np.ceil(np.sqrt(dx**2 + dy**2))
    if kind == "ATT":
        r = np.sqrt((dx**2 + dy**2) / 10.0)
        t = _nint(r)
        return np.where(t < r, t + 1, t)
    if kind == "GEO":
        pi = 3.141592
        deg = np.trunc(coords)
        rad = pi * (deg + 5.0 * (coords - deg) / 3.0) / 180.0
        lat, lon = rad[:, 0], rad[:, 1]
        q1 = np.cos(lon[:, None] - lon[None, :])
        q2 = np.cos(lat[:, None] - lat[None, :])
        q3 = np.cos(lat[:, None] + lat[None, :])
        arg = np.clip(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0)
        d = np.floor(6378.388 * np.arccos(arg) + 1.0)
        np.fill_diagonal(d, 0.0)
        return d
    raise ReconInputError(f"EDGE_WEIGHT_TYPE {kind!r} is not supported")


def _tsplib_parts(name: str, lines: list[str]) -> tuple[dict[str, str], dict[str, list[str]]]:
    """A TSPLIB-style file's header fields and its sections' lines."""
    header: dict[str, str] = {}
    sections: dict[str, list[str]] = {}
    current: str | None = None
    for raw in lines:
        line = raw.strip()
        if not line or line == "EOF":
            continue
        key = line.split(":")[0].strip() if ":" in line else line.split()[0]
        if key.endswith("_SECTION"):
            current = key
            sections[current] = []
            continue
        if ":" in line and current is None:
            header[key] = line.split(":", 1)[1].strip()
            continue
        if current is None:
            raise ReconInputError(f"{name}: unexpected line {line!r} before any section")
        sections[current].append(line)
    return header, sections


def read_oplib(path: str | Path) -> OrienteeringProblem:
    """An OPLib instance: a closed tour from node 1 (index 0, its score counts), ≤ COST_LIMIT."""
    name = Path(path).name
    header, sections = _tsplib_parts(name, _text(path).splitlines())
    for field in ("DIMENSION", "COST_LIMIT", "EDGE_WEIGHT_TYPE"):
        if field not in header:
            raise ReconInputError(f"{name}: header field {field} is missing")
    n = int(_number(header["DIMENSION"], f"{name} DIMENSION"))
    budget = _number(header["COST_LIMIT"], f"{name} COST_LIMIT")
    if n < 1:
        raise ReconInputError(f"{name}: DIMENSION must be >= 1, got {n}")
    check_problem_fits(n, name)
    if budget < 0:
        raise ReconInputError(f"{name}: COST_LIMIT must be >= 0, got {budget}")
    kind = header["EDGE_WEIGHT_TYPE"]

    def table(section: str, width: int) -> NDArray[np.float64]:
        rows = sections.get(section)
        if rows is None:
            raise ReconInputError(f"{name}: {section} is missing")
        if len(rows) < n:
            raise ReconInputError(f"{name}: {section} is truncated: {len(rows)} of {n} rows")
        out = np.zeros((n, width))
        for i, row in enumerate(rows[:n]):
            parts = row.split()
            if len(parts) != width + 1:
                raise ReconInputError(f"{name}: {section} row {i + 1} is malformed: {row!r}")
            if int(_number(parts[0], f"{name} {section}")) != i + 1:
                raise ReconInputError(f"{name}: {section} row {i + 1} has id {parts[0]}")
            out[i] = [_number(t, f"{name} {section} row {i + 1}") for t in parts[1:]]
        return out

    if kind == "EXPLICIT":
        fmt = header.get("EDGE_WEIGHT_FORMAT", "")
        values = [
            _number(t, f"{name} EDGE_WEIGHT_SECTION")
            for row in sections.get("EDGE_WEIGHT_SECTION", [])
            for t in row.split()
        ]
        dist = np.zeros((n, n))
        if fmt == "LOWER_DIAG_ROW":
            idx = [(i, j) for i in range(n) for j in range(i + 1)]
        elif fmt == "UPPER_ROW":
            idx = [(i, j) for i in range(n) for j in range(i + 1, n)]
        else:
            raise ReconInputError(f"{name}: EDGE_WEIGHT_FORMAT {fmt!r} is not supported")
        if len(values) < len(idx):
            raise ReconInputError(
                f"{name}: EDGE_WEIGHT_SECTION is truncated: {len(values)} of {len(idx)} weights"
            )
        for (i, j), v in zip(idx, values, strict=False):
            dist[i, j] = dist[j, i] = v
    else:
        coords = table("NODE_COORD_SECTION", 2)
        try:
            with np.errstate(over="ignore", invalid="ignore"):
                dist = tsplib_distances(kind, coords)
        except ReconInputError as exc:
            raise ReconInputError(f"{name}: {exc}") from None
        dist = _finite(dist, coords, lambda k: f"{name}: NODE_COORD_SECTION row {k + 1}")
    scores = table("NODE_SCORE_SECTION", 1)[:, 0]
    return OrienteeringProblem.from_node_prizes(
        dist, scores, 0, budget=budget, end=EndRule.CLOSED, name=header.get("NAME", Path(path).stem)
    )
