"""Between paths and the model's columns: the path in an integer point, the point of a path."""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import EndRule
from recon_opt.solver.model import ArcModel

__all__ = ["columns_of", "path_from"]


def path_from(
    model: ArcModel, col_values: NDArray[np.float64]
) -> tuple[list[int], list[list[int]]]:
    """The path from the start in an integer point of ``model``, and the cycles beside it.

    The path is in the problem's convention: the end node last (fixed end),
    the start again last (closed tour of more than the start).
    """
    arcs = model.arcs
    x = model.arc_values(col_values)
    chosen = np.nonzero(x > 0.5)[0]
    succ = {int(arcs.tail[a]): int(arcs.head[a]) for a in chosen}
    p = model.problem
    path, v, seen = [p.start], p.start, {p.start}
    while v in succ and succ[v] != model.terminal:
        v = succ[v]
        if v in seen:
            break
        path.append(v)
        seen.add(v)
    if p.end is EndRule.FIXED:
        path.append(model.terminal)
    elif p.end is EndRule.CLOSED and len(path) > 1:
        path.append(p.start)
    seen.add(model.terminal)
    cycles: list[list[int]] = []
    for u in list(succ):
        if u in seen:
            continue
        cyc, w = [], u
        while w not in seen:
            seen.add(w)
            cyc.append(w)
            w = succ.get(w, w)
        cycles.append(cyc)
    return path, cycles


def columns_of(model: ArcModel, path: list[int]) -> NDArray[np.float64]:
    """The column values of a feasible path (a MIP warm start); its arcs enter the model."""
    p = model.problem
    nodes = list(path)
    if p.end is EndRule.FREE:
        nodes.append(model.terminal)
    elif p.end is EndRule.CLOSED:
        nodes = [*(nodes[:-1] if len(nodes) > 1 else nodes), model.terminal]
    index = model.arc_index
    arcs = np.array([index[(a, b)] for a, b in itertools.pairwise(nodes)], dtype=np.int64)
    model.add_arcs(arcs)
    col = np.zeros(model.n_cols)
    col[model.arc_col[arcs]] = 1.0
    if model.order is not None:
        model.order.warm(col, arcs)
    on = set(path)
    for v, j in model.y_of.items():
        col[j] = 1.0 if v in on else 0.0
    for m, (cov, _) in enumerate(model.merged):
        col[model.z0 + m] = 1.0 if on.intersection(cov) else 0.0
    return col
