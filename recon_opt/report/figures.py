"""Figures of seabeds, surveys, hypotheses and waypoints. Matplotlib (the ``plot`` extra) is
imported when a figure is drawn; without it a figure function raises
:class:`~recon_opt.formats.extras.MissingExtraError`.

Every drawing function takes ``ax=None`` (a new figure) and returns the axes.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from recon_opt.formats.extras import require
from recon_opt.formats.outputs import (
    TAG,
    figure_path,
    is_own_file,
    replacing,
    staging_directory,
)
from recon_opt.mission.summaries import observed_by
from recon_opt.models import (
    Cell,
    Corridor,
    HypothesisStatus,
    Knowledge,
    MissionLog,
    ReconInstance,
    Seabed,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from recon_opt.mission.loop import Phase1Result
    from recon_opt.world.hypotheses import HypothesisSet

__all__ = [
    "FRAME_FILES",
    "barrier_cells",
    "cell_xy",
    "draw_barrier",
    "draw_corridor",
    "draw_grid",
    "draw_hypotheses",
    "draw_knowledge",
    "draw_no_fly",
    "draw_plans",
    "draw_route",
    "draw_seabed",
    "draw_trajectory",
    "draw_waypoints",
    "mission_figure",
    "mission_frames",
    "save_figure",
    "survey_figure",
    "write_frames",
]

FLAT = "#efe2bf"
COMPLEX = "#6e5f52"
UNKNOWN = "#d9dde3"
ROUTE = "#1f5fbf"
OPEN = "#d62728"
CONFIRMED = "#2ca02c"
WAYPOINT = "#ff8c1a"


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    require("figures")
    import matplotlib.pyplot as plt

    _, new = plt.subplots(figsize=(6, 6))
    return new


def cell_xy(cells: Sequence[Cell], n: int, side_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Plot coordinates (x east, y north, metres) of cell centres."""
    size = side_m / n
    arr = np.asarray(cells, dtype=float).reshape(-1, 2)
    return (arr[:, 1] + 0.5) * size, (n - arr[:, 0] - 0.5) * size


def draw_grid(ax: Axes, image: np.ndarray, colours: list[str], side_m: float, title: str) -> None:
    from matplotlib.colors import ListedColormap

    n = image.shape[0]
    ax.imshow(
        image,
        cmap=ListedColormap(colours),
        vmin=0,
        vmax=len(colours) - 1,
        extent=(0, side_m, 0, side_m),
        origin="upper",
        interpolation="nearest",
    )
    ticks = np.linspace(0, side_m, n + 1)
    ax.set_xticks(ticks, minor=True)
    ax.set_yticks(ticks, minor=True)
    ax.grid(which="minor", color="white", linewidth=0.4, alpha=0.7)
    ax.tick_params(which="minor", length=0)
    ax.set_xlim(0, side_m)
    ax.set_ylim(0, side_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    ax.set_title(title)


NO_FLY = "#c0392b"


def draw_no_fly(seabed: Seabed, ax: Axes) -> Axes:
    """The no-fly cells (exclusion zones) hatched red over what is drawn."""
    cells = seabed.no_fly_cells
    if cells:
        from matplotlib.patches import Rectangle

        size = seabed.cell_m
        for k, (r, c) in enumerate(cells):
            corner = (c * size, (seabed.n - r - 1) * size)
            ax.add_patch(
                Rectangle(
                    corner,
                    size,
                    size,
                    facecolor="none",
                    edgecolor=NO_FLY,
                    hatch="xx",
                    linewidth=0,
                    zorder=3,
                    label="no-fly (zone)" if k == 0 else None,
                )
            )
    return ax


def _shading_legend(ax: Axes, unknown: bool) -> None:
    """Legend entries for the cell shading (empty patches that only the legend shows)."""
    shades = [(FLAT, "flat"), (COMPLEX, "complex")] + [(UNKNOWN, "unknown")] * unknown
    for colour, label in shades:
        ax.fill([], [], color=colour, edgecolor="#999999", label=f"{label} cell")


def draw_seabed(seabed: Seabed, ax: Axes | None = None, title: str = "Seabed (truth)") -> Axes:
    """Flat cells light, complex cells dark."""
    ax = _axes(ax)
    draw_grid(ax, np.where(seabed.flat, 0, 1), [FLAT, COMPLEX], seabed.side_m, title)
    _shading_legend(ax, unknown=False)
    return ax


def draw_knowledge(knowledge: Knowledge, ax: Axes | None = None, title: str = "Knowledge") -> Axes:
    """Unknown cells grey, known-flat light, known-complex dark."""
    ax = _axes(ax)
    image = np.asarray(knowledge.state, dtype=int)
    draw_grid(ax, image, [UNKNOWN, FLAT, COMPLEX], knowledge.side_m, title)
    _shading_legend(ax, unknown=True)
    return ax


def barrier_cells(knowledge: Knowledge) -> list[Cell]:
    """The known-complex cells that wall off column 0: those next to a cell that the cells not
    known complex 4-connect to column 0 (once no passage is proven, they are its proof)."""
    from scipy.ndimage import binary_dilation, label

    passable = ~knowledge.known_complex
    parts, _ = label(passable, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    left = np.isin(parts, np.unique(parts[:, 0][parts[:, 0] > 0]))
    wall = binary_dilation(left, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]]) & ~passable
    return [(int(r), int(c)) for r, c in np.argwhere(wall)]


def draw_barrier(cells: Sequence[Cell], n: int, side_m: float, ax: Axes | None = None) -> Axes:
    """Barrier cells outlined in red."""
    ax = _axes(ax)
    from matplotlib.patches import Rectangle

    size = side_m / n
    for k, (r, c) in enumerate(cells):
        ax.add_patch(
            Rectangle(
                (c * size, (n - r - 1) * size),
                size,
                size,
                fill=False,
                edgecolor=OPEN,
                linewidth=1.6,
                zorder=4,
                label="barrier (proof of no passage)" if k == 0 else None,
            )
        )
    return ax


def draw_route(
    route: Sequence[Cell], n: int, side_m: float, ax: Axes | None = None, **style: Any
) -> Axes:
    """A route through cell centres, with an arrow on each leg."""
    ax = _axes(ax)
    if len(route) < 2:
        return ax
    x, y = cell_xy(route, n, side_m)
    kw: dict[str, Any] = {"color": ROUTE, "linewidth": 2.0, "label": "route"} | style
    ax.plot(x, y, **kw)
    for i in range(len(route) - 1):
        ax.annotate(
            "",
            xy=((x[i] + x[i + 1]) / 2, (y[i] + y[i + 1]) / 2),
            xytext=(x[i], y[i]),
            arrowprops={"arrowstyle": "->", "color": kw["color"], "lw": 1.5},
        )
    return ax


def draw_hypotheses(
    hypotheses: HypothesisSet, n: int, side_m: float, ax: Axes | None = None
) -> Axes:
    """Open hypotheses red, confirmed segments green (discarded ones are not drawn)."""
    ax = _axes(ax)
    from matplotlib.collections import LineCollection

    for status, colour, width, alpha, label in (
        (HypothesisStatus.OPEN, OPEN, 0.8, 0.45, "open hypothesis"),
        (HypothesisStatus.CONFIRMED, CONFIRMED, 2.0, 0.9, "confirmed segment"),
    ):
        hs = hypotheses.with_status(status)
        if not hs:
            continue
        segs = []
        for h in hs:
            x, y = cell_xy([h.a, h.b], n, side_m)
            segs.append(list(zip(x, y, strict=True)))
        ax.add_collection(
            LineCollection(segs, colors=colour, linewidths=width, alpha=alpha, label=label)
        )
    return ax


def draw_waypoints(instance: ReconInstance, ax: Axes | None = None) -> Axes:
    """Waypoints as orange discs, their area growing with the reward; the start as a star."""
    ax = _axes(ax)
    if instance.waypoints:
        cells = [w.cell for w in instance.waypoints]
        x, y = cell_xy(cells, instance.n, instance.side_m)
        rewards = np.array([instance.reward(i + 1) for i in range(instance.n_waypoints)])
        top = rewards.max() if rewards.max() > 0 else 1.0
        cell_pts = 260.0 * 20 / instance.n
        sizes = 8 + cell_pts * rewards / top
        ax.scatter(
            x,
            y,
            s=sizes,
            c=WAYPOINT,
            edgecolors="#7a3d00",
            linewidths=0.5,
            zorder=4,
            label="waypoint (area ∝ reward)",
        )
    sx, sy = cell_xy([instance.start.cell], instance.n, instance.side_m)
    ax.scatter(sx, sy, marker="*", s=220, c=ROUTE, edgecolors="white", zorder=5, label="vehicle")
    return ax


def draw_corridor(corridor: Corridor, n: int, side_m: float, ax: Axes | None = None) -> Axes:
    """A corridor as a thick dashed green polyline."""
    ax = _axes(ax)
    x, y = cell_xy(corridor.vertices, n, side_m)
    ax.plot(
        x, y, color=CONFIRMED, linewidth=3, linestyle="--", zorder=3, label="candidate corridor"
    )
    return ax


def save_figure(fig: Any, path: str | Path) -> Path:
    """Write ``fig`` (PNG, SVG or PDF by the suffix; PNG without one), tagged as this
    package's, whole or not at all, and close it; returns the path written."""
    require("figures")
    import matplotlib.pyplot as plt

    from recon_opt import __version__

    target = figure_path(path)
    fmt = target.suffix[1:].lower()
    key = "Software" if fmt == "png" else "Creator"
    try:
        with replacing(target) as tmp:
            fig.savefig(tmp, format=fmt, dpi=130, metadata={key: f"{TAG} {__version__}"})
    finally:
        plt.close(fig)
    return target


def survey_figure(result: Phase1Result) -> Any:
    """The phase-1 figure: truth with the lawnmower; knowledge with hypotheses and waypoints.

    Parameters
    ----------
    result
        The outcome of :func:`recon_opt.mission.loop.run_phase1`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    require("figures")
    import matplotlib.pyplot as plt

    sb, kn, inst = result.seabed, result.knowledge, result.instance
    n, side = sb.n, sb.side_m
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 6.6), layout="constrained")
    draw_seabed(sb, left, title="Truth and the phase-1 lawnmower")
    draw_route(result.route, n, side, left, label="lawnmower")
    left.legend(loc="upper left", bbox_to_anchor=(0, -0.08), ncol=2, frameon=False)
    draw_knowledge(kn, right, title="Hypotheses and waypoints of interest")
    draw_hypotheses(result.hypotheses, n, side, right)
    draw_waypoints(inst, right)
    if result.candidate is not None:
        draw_corridor(result.candidate, n, side, right)
    right.legend(loc="upper left", bbox_to_anchor=(0, -0.08), ncol=2, frameon=False)
    fig.suptitle(
        f"{n}×{n} seabed, {sb.flat_fraction:.0%} flat: "
        f"{len(result.hypotheses.open)} open hypotheses, "
        f"{inst.n_waypoints} waypoints, total reward {inst.total_reward:,.0f}"
    )
    return fig


PHASE_COLOURS = {
    "survey": "#1f5fbf",
    "plan": "#e07b00",
    "confirm": "#2ca02c",
    "coverage": "#7f3fbf",
}


def draw_trajectory(log: MissionLog, ax: Axes | None = None, upto: int | None = None) -> Axes:
    """The legs flown, coloured by phase (the first ``upto`` legs if given), with the start and
    the end marked; legs of corridor attempts that failed are red and dashed."""
    ax = _axes(ax)
    from matplotlib.collections import LineCollection

    legs = log.legs if upto is None else log.legs[:upto]
    confirmed_round = max(
        (leg.round for leg in log.legs if leg.phase.value == "confirm"), default=None
    )
    if log.outcome.value != "corridor":
        confirmed_round = None
    by_kind: dict[str, list[list[tuple[float, float]]]] = {}
    for leg in legs:
        kind = leg.phase.value
        if kind == "confirm" and leg.round != confirmed_round:
            kind = "failed"
        x, y = cell_xy([leg.start, leg.end], log.n, log.side_m)
        by_kind.setdefault(kind, []).append(list(zip(x, y, strict=True)))
    for kind, segs in by_kind.items():
        failed = kind == "failed"
        ax.add_collection(
            LineCollection(
                segs,
                colors=OPEN if failed else PHASE_COLOURS[kind],
                linewidths=2.2,
                linestyles="--" if failed else "-",
                label="failed corridor attempt" if failed else f"{kind} legs",
            )
        )
    if legs:
        sx, sy = cell_xy([legs[0].start], log.n, log.side_m)
        ex, ey = cell_xy([legs[-1].end], log.n, log.side_m)
        ax.scatter(sx, sy, marker="o", s=70, c="white", edgecolors="black", zorder=6, label="start")
        ax.scatter(ex, ey, marker="X", s=90, c="black", edgecolors="white", zorder=6, label="end")
    return ax


SWATH = "#1f5fbf"
_SWATH_ALPHA = 0.22
_SWATH_PIXELS = 400
"""Pixels along each side of the raster the swath is drawn from."""


def draw_swath(log: MissionLog, ax: Axes | None = None) -> Axes:
    """The ground the sonar swept: every point within the sonar's range of a leg flown,
    shaded, with its edge."""
    ax = _axes(ax)
    side, reach = log.side_m, log.sonar_range_m
    px = (np.arange(_SWATH_PIXELS) + 0.5) * side / _SWATH_PIXELS
    gx, gy = np.meshgrid(px, px)
    nearest = np.full(gx.shape, np.inf)
    for leg in log.legs:
        (x0, x1), (y0, y1) = cell_xy([leg.start, leg.end], log.n, side)
        dx, dy = x1 - x0, y1 - y0
        t = np.clip(((gx - x0) * dx + (gy - y0) * dy) / max(dx * dx + dy * dy, 1e-12), 0, 1)
        np.minimum(nearest, np.hypot(gx - x0 - t * dx, gy - y0 - t * dy), out=nearest)
    swept = (nearest <= reach).astype(float)
    if swept.any():
        ax.contourf(gx, gy, swept, levels=[0.5, 1.5], colors=[SWATH], alpha=_SWATH_ALPHA, zorder=2)
        ax.contour(gx, gy, swept, levels=[0.5], colors=[SWATH], linewidths=0.6, zorder=2)
        # an empty patch carries the legend's entry (contour sets have none)
        ax.fill([], [], color=SWATH, alpha=_SWATH_ALPHA, label=f"sonar swath (±{reach:g} m)")
    return ax


def draw_plans(log: MissionLog, ax: Axes | None = None, rounds: int | None = None) -> Axes:
    """Each round's plan as a thin dotted line (the last ``rounds`` rounds if given)."""
    ax = _axes(ax)
    records = log.rounds if rounds is None else log.rounds[-rounds:]
    drawn = [rec for rec in records if len(rec.plan) >= 2]
    for k, rec in enumerate(drawn):
        x, y = cell_xy(rec.plan, log.n, log.side_m)
        ax.plot(
            x,
            y,
            ":",
            color="#444444",
            linewidth=0.9,
            alpha=0.6,
            label="plan of a round" if k == 0 else None,
        )
    return ax


def mission_figure(log: MissionLog, seabed: Seabed, knowledge: Knowledge) -> Any:
    """The mission figure: truth with the trajectory and corridor; knowledge with the plans.

    Returns
    -------
    matplotlib.figure.Figure
    """
    require("figures")
    import matplotlib.pyplot as plt

    n, side = log.n, log.side_m
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 8.2), layout="constrained")
    no_passage = log.outcome.value == "no_passage"
    what = ", corridor" if log.corridor else (", barrier" if no_passage else "")
    draw_seabed(seabed, left, title=f"Truth, legs by phase{what}")
    draw_trajectory(log, left)
    if log.corridor:
        x, y = cell_xy(log.corridor, n, side)
        left.plot(
            x, y, color=CONFIRMED, linewidth=5, alpha=0.55, label="confirmed corridor", zorder=4
        )
    if log.known_corridor and list(log.known_corridor) != list(log.corridor):
        x, y = cell_xy(log.known_corridor, n, side)
        left.plot(
            x,
            y,
            color="#0b7d6e",
            linewidth=2,
            linestyle="-.",
            zorder=4,
            label="shortest known corridor",
        )
    if no_passage:
        draw_barrier(barrier_cells(knowledge), n, side, left)
    for ax in (left, right):
        draw_no_fly(seabed, ax)
    left.legend(loc="upper left", bbox_to_anchor=(0, -0.09), ncol=3, frameon=False)
    draw_knowledge(knowledge, right, title=f"Observed ({log.observed_fraction:.0%}) and plans")
    draw_swath(log, right)
    draw_plans(log, right)
    draw_trajectory(log, right)
    right.legend(loc="upper left", bbox_to_anchor=(0, -0.09), ncol=4, frameon=False)
    fig.suptitle(
        f"{log.method}: {log.outcome.value.replace('_', ' ')} "
        f"after {log.distance_m / 1000:.1f} km, "
        f"{len(log.rounds)} rounds, {len(log.replans)} replans"
    )
    return fig


def mission_frames(
    log: MissionLog,
    seabed: Seabed,
    directory: str | Path,
    should_stop: Callable[[], bool] = lambda: False,
    on_frame: Callable[[int, int], None] | None = None,
) -> list[Path] | None:
    """One PNG per round (what was known and flown by then, ``round_000.png`` …) and an
    animated GIF of them, ``mission.gif``, written as :func:`write_frames` does."""
    require("figures")
    ends: list[tuple[int, int]] = []  # (round, number of legs flown by its end)
    for i, leg in enumerate(log.legs):
        if ends and ends[-1][0] == leg.round:
            ends[-1] = (leg.round, i + 1)
        else:
            ends.append((leg.round, i + 1))

    def draw(ax: Axes, k: int) -> None:
        rnd, upto = ends[k]
        flown = sum(leg.length_m for leg in log.legs[:upto])
        then = dataclasses.replace(log, legs=log.legs[:upto])
        draw_knowledge(observed_by([then], seabed), ax, title=f"round {rnd}: {flown / 1000:.1f} km")
        draw_trajectory(log, ax, upto=upto)
        plans = [r for r in log.rounds if r.round == rnd]
        if plans and len(plans[0].plan) > 1:
            x, y = cell_xy(plans[0].plan, log.n, log.side_m)
            ax.plot(x, y, ":", color="black", linewidth=1.2, label="plan of the round")

    return write_frames(directory, len(ends), draw, "round", should_stop, on_frame)


FRAME_FILES = ("round_*.png", "step_*.png", "mission.gif")
"""The files a mission's or a fleet's frames are written as."""
_FRAME_NAME = re.compile(r"(round|step)_\d{3,}\.png")
"""The name of one frame: the files an earlier mission's frames left."""


def write_frames(
    directory: str | Path,
    count: int,
    draw: Callable[[Axes, int], None],
    name: str,
    should_stop: Callable[[], bool] = lambda: False,
    on_frame: Callable[[int, int], None] | None = None,
) -> list[Path] | None:
    """Frames ``draw(ax, k)`` for k = 0 … count − 1 as ``{name}_{k:03d}.png`` and an animated
    GIF of them, ``mission.gif``; returns the paths (the GIF last).

    The frames are drawn into a temporary directory and moved into ``directory`` once all are
    drawn; frames an earlier mission wrote there that this one did not replace are removed
    (only files this package wrote), so the folder shows one mission.  If ``should_stop()``
    holds between two frames, nothing is written and None is returned.  ``on_frame(k,
    total)`` is called after each frame.
    """
    require("figures")
    try:
        with staging_directory(directory) as stage:
            frames = _draw_frames(stage, count, draw, name, should_stop, on_frame)
            if frames is None:
                raise _FramesStoppedError
    except _FramesStoppedError:
        return None
    written = {p.name for p in frames}
    for stale in sorted(Path(directory).glob("*.png")):
        if _FRAME_NAME.fullmatch(stale.name) and stale.name not in written and is_own_file(stale):
            stale.unlink()
    return [Path(directory) / p.name for p in frames]


class _FramesStoppedError(Exception):
    pass


def _draw_frames(
    out: Path,
    count: int,
    draw: Callable[[Axes, int], None],
    name: str,
    should_stop: Callable[[], bool],
    on_frame: Callable[[int, int], None] | None,
) -> list[Path] | None:
    import matplotlib.pyplot as plt
    from PIL import Image

    from recon_opt import __version__

    paths: list[Path] = []
    fig, ax = plt.subplots(figsize=(6.4, 6.6), layout="constrained")
    tag = f"{TAG} {__version__}"
    for k in range(count):
        if should_stop():
            plt.close(fig)
            return None
        ax.clear()
        draw(ax, k)
        ax.legend(loc="upper left", bbox_to_anchor=(0, -0.06), ncol=3, frameon=False, fontsize=7)
        path = out / f"{name}_{k:03d}.png"
        fig.savefig(path, dpi=90, metadata={"Software": tag})
        paths.append(path)
        if on_frame is not None:
            on_frame(k + 1, count)
    plt.close(fig)
    gif = out / "mission.gif"
    if paths:
        images = [Image.open(p).convert("P", palette=Image.Palette.ADAPTIVE) for p in paths]
        images[0].save(
            gif, save_all=True, append_images=images[1:], duration=500, loop=0, comment=tag
        )
    return [*paths, gif] if paths else []
