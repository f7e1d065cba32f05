"""``recon-opt mission``: fly a mission (or a baseline, or a logged mission again) and report it."""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from collections.abc import Callable
from typing import Any

from recon_opt.cli.shared import INTERRUPTED_EXIT, dumps, figure_arg, save_map, use_agg
from recon_opt.models import ReconInputError, RoundRecord

__all__ = [
    "FLEET_JSON_KEYS",
    "FLEET_ONLY_JSON_KEYS",
    "GENERAL_JSON_KEYS",
    "JSON_KEYS",
    "add_parser",
]

JSON_KEYS = (
    "outcome",
    "distance_m",
    "rounds",
    "replans",
    "corridor",
    "planning_time_s",
    "observed_fraction",
    "corridor_length_m",
    "method",
    "wall_time_s",
    "sonar_range_m",
)
"""The keys of ``mission --json`` (a public contract), from the log's document."""
FLEET_JSON_KEYS = ("makespan_s", "vehicles", "rendezvous")
"""The keys ``mission --json`` has for a fleet and for one vehicle alike (a public contract):
one vehicle's makespan is its distance at the cruise speed, its ``vehicles`` one entry, its
``rendezvous`` none."""
FLEET_ONLY_JSON_KEYS = ("messages", "lead_alone")
"""The keys ``mission --json`` adds for a fleet alone: its acoustic messages by fate, and
whether its first vehicle flew alone."""
GENERAL_JSON_KEYS = ("risk", "mines_detected", "missed_mines", "contacts")
"""The keys ``mission --json`` adds in the general world (a public contract)."""


def add_parser(sub: Any) -> None:
    from recon_opt.options.mission import add_mission_options

    p = sub.add_parser(
        "mission",
        help="the main job: fly a whole reconnaissance mission on a simulated seabed",
        description="Fly the three-phase mission (lawnmower; plan, execute, replan; confirm the "
        "corridor) over a simulated seabed, audit it against the truth and report it.",
    )
    add_mission_options(p)
    p.set_defaults(func=run)


def _check_outputs(args: argparse.Namespace) -> None:
    from recon_opt.formats.extras import require
    from recon_opt.formats.outputs import check_directory, check_distinct, check_file
    from recon_opt.report.figures import FRAME_FILES

    if args.json and args.log is not None and str(args.log) == "-":
        raise ReconInputError("--log - and --json both write to standard output: choose one")
    if args.frames is not None:
        require("figures")
    check_file(args.log, args.force, "--log", stdout=True)
    check_file(args.save_map, args.force, "--save-map")
    figure_arg(args)
    check_distinct(
        {
            "--log": args.log,
            "--save-map": args.save_map,
            "--figure": args.figure,
            "--frames": args.frames,
        },
        stdout="--log",
    )
    check_directory(args.frames, args.force, FRAME_FILES, "--frames")
    _check_mission_files(args)


MISSION_FILES = ("geojson", "kml", "csv", "html")
"""The mission files ``mission`` writes on the globe, by option."""


def _check_mission_files(args: argparse.Namespace) -> None:
    """The mission files' outputs and the area's placement, checked before any flight: a
    missing extra, a bad origin, heading or CRS, an output that exists or is no file, a
    placement with no file to place."""
    from recon_opt.formats.globe import Globe
    from recon_opt.formats.outputs import check_distinct, check_file
    from recon_opt.options.seabed import area_of, placement_of

    asked = {f"--{k}": getattr(args, k) for k in MISSION_FILES}
    args.globe = None
    if all(path is None for path in asked.values()):
        placing = [f"--{k}" for k in ("origin", "heading", "crs") if getattr(args, k) is not None]
        if placing and args.product is None and args.zones is None and args.area is None:
            raise ReconInputError(
                f"{placing[0]} places the area: give --area, --product, --zones, --geojson, "
                "--kml, --csv or --html"
            )
        return
    for flag, path in asked.items():
        if path is not None and str(path) == "-":
            raise ReconInputError(f"{flag} writes a file: '-' (standard output) is not one")
        check_file(path, args.force, flag)
    others = {"--log": args.log, "--figure": args.figure, "--save-map": args.save_map}
    check_distinct({**asked, **others, "--frames": args.frames}, stdout="--log")
    area = area_of(args)
    args.globe = Globe.of(placement_of(args), None if area is None else area.polygon)


def _write_mission_files(
    args: argparse.Namespace, log: Any, spec: Any, say: Callable[[str], None]
) -> None:
    """Write the mission files the arguments ask for, each atomically, with the no-fly cells
    of the mission ``spec``'s seabed; the map page colours what the vehicles observed of the
    seabed they flew."""
    if args.globe is None:
        return
    from recon_opt.formats.outputs import write_text_atomically
    from recon_opt.report import mission_files
    from recon_opt.report.map_page import map_page

    for key in MISSION_FILES:
        path = getattr(args, key)
        if path is not None:
            if key == "html":
                text = map_page(log, spec.truth or spec.seabed, args.globe)
            else:
                write = getattr(mission_files, f"mission_{key}")
                text = write(log, args.globe, _zone_cells(args, spec.seabed))
            say(f"{key:<11} written to {write_text_atomically(path, text)}")


def _zone_cells(args: argparse.Namespace, seabed: Any) -> tuple[tuple[int, int], ...]:
    """The no-fly cells of ``seabed`` inside the ``--area`` (every one without an area): the
    zones' cells and those they cut off, not the cells outside the area's outline."""
    area = getattr(args, "area_laid", None)
    cells: tuple[tuple[int, int], ...] = seabed.no_fly_cells
    return cells if area is None else tuple(c for c in cells if not area.outside[c])


def _one_vehicle(log: Any) -> dict[str, Any]:
    """A single vehicle's :data:`FLEET_JSON_KEYS` (it cruises without waiting, so its makespan
    is its distance over the cruise speed) and the phase 1 it flew."""
    from recon_opt.models.fleet import DEFAULT_SPEED_MPS

    vehicle = {"name": "auv", "distance_m": log.distance_m, "legs": len(log.legs)}
    return {
        "makespan_s": log.distance_m / DEFAULT_SPEED_MPS,
        "vehicles": [{**vehicle, "replans": len(log.replans), "idle_s": 0.0}],
        "rendezvous": [],
        "flown_phase1": log.flown_phase1,
    }


def _progress(fleet: bool) -> Callable[[RoundRecord], None]:
    """Progress lines on standard error, one a round: a mission's by its round number, a
    fleet's by the order in which its vehicles' rounds happen on the fleet's clock (each
    vehicle numbers its own rounds, so their numbers interleave)."""
    count = itertools.count(1)

    def show(record: RoundRecord) -> None:
        label = f"step {next(count):3d}" if fleet else f"round {record.round:3d}"
        print(_round_line(record, label), file=sys.stderr)

    return show


def _round_line(record: RoundRecord, label: str) -> str:
    """One progress line of a mission round."""
    from recon_opt.models import RoundStatus

    if record.status in (RoundStatus.BARRIER, RoundStatus.PATH):
        return f"{label}: {record.note}"
    gap = "" if record.gap is None else f", gap {record.gap:.1%}"
    return (
        f"{label}: {record.waypoints:4d} waypoints, {record.hypotheses:4d} "
        f"hypotheses → {len(record.plan) - 1} legs planned ({record.status.value}{gap}, "
        f"{record.planning_time_s:.2f} s)" + (f" {record.note}" if record.note else "")
    )


def run(args: argparse.Namespace) -> int:
    from recon_opt import __version__
    from recon_opt.formats.documents import log_to_dict, write_document
    from recon_opt.mission.certify import certify
    from recon_opt.mission.summaries import fleet_summary, mission_summary
    from recon_opt.models.fleet import FleetLog
    from recon_opt.options.mission import spec_of
    from recon_opt.options.replay import differences, fly, spec_to_dict, written_by

    began = time.perf_counter()
    _check_outputs(args)
    spec = spec_of(args)
    if args.replay is not None and (version := written_by(args.recorded)) != __version__:
        print(
            f"note: {args.replay} was written by recon-opt {version or 'of an unknown version'}; "
            f"this is {__version__}, whose flight may differ",
            file=sys.stderr,
        )
    # with ``--log -`` standard output holds the log alone: the summary goes to standard error
    text_out = sys.stderr if args.log is not None and str(args.log) == "-" else sys.stdout

    def say(text: str) -> None:
        if not args.json:
            print(text, file=text_out)

    if "area" in spec.source:
        from recon_opt.formats.area import area_line

        print(area_line(spec.source["area"]), file=sys.stderr)
    if "zones" in spec.source:
        from recon_opt.formats.zones import zones_line

        print(zones_line(spec.source["zones"]), file=sys.stderr)
    progress = None if args.json else _progress(spec.fleet is not None)
    log = fly(spec, on_round=progress, stop=args.stop)
    oracle, two_class = _oracle_of(spec)
    doc = log_to_dict(log, spec_to_dict(spec))
    is_fleet = isinstance(log, FleetLog)
    changed = differences(log, args.recorded) if args.replay is not None else []
    if args.json:
        extra = {"oracle_distance_m": None if oracle is None else oracle.distance_m}
        if args.replay is not None:
            extra["replay_matches"] = not changed
        keys = JSON_KEYS + (FLEET_JSON_KEYS + FLEET_ONLY_JSON_KEYS if is_fleet else ())
        keys += GENERAL_JSON_KEYS if spec.truth is not None else ()
        fields = {k: doc[k] for k in keys}
        if is_fleet:
            fields["vehicles"] = [
                {k: v[k] for k in ("name", "distance_m", "legs", "replans", "idle_s")}
                for v in doc["vehicles"]
            ]
        else:
            fields.update(_one_vehicle(log))
        print(dumps({**fields, **extra}))
    elif isinstance(log, FleetLog):
        say(fleet_summary(log, oracle) + "\n")
    else:
        bound = two_class and not spec.seabed.no_fly_cells
        certified = certify(spec.seabed, spec.sonar_range_m, spec.flown_phase1) if bound else None
        say(mission_summary(log, oracle, certified) + "\n")
    if args.replay is not None:
        same = "the same outcome, distance and corridor"
        verdict = f"{same} as {args.replay}" if not changed else f"differs: {', '.join(changed)}"
        say(f"replay      {verdict}")
    save_map(args, spec.seabed, say)
    if args.log is not None and str(args.log) == "-":
        print(dumps(doc))
    elif args.log is not None:
        write_document(doc, args.log, force=True)
        say(f"log         written to {args.log}")
    if not args.stop.is_set():
        _write_mission_files(args, log, spec, say)
        _draw(args, log, spec.seabed, spec.truth, say)
    if args.figure is not None or args.frames is not None:
        say(f"wall time   {time.perf_counter() - began:.1f} s with the figures")
    if args.stop.is_set():
        return INTERRUPTED_EXIT
    return 1 if changed else 0


def _oracle_of(spec: Any) -> tuple[Any, bool]:
    """The oracle the mission of ``spec`` is compared with, and whether the mission is the
    two-class world's: in the general world the oracle flies the looks that certify its
    corridor."""
    from recon_opt.mission.baselines import run_baseline
    from recon_opt.mission.general import is_two_class
    from recon_opt.mission.general_baselines import run_general_baseline

    truth, sensing = spec.truth, spec.sensing
    if truth is None or sensing is None or is_two_class(truth, sensing):
        oracle = run_baseline(
            spec.seabed, "oracle", spec.endurance_m, spec.sonar_range_m, spec.flown_phase1
        )
        return oracle, True
    seed = spec.config.seed if spec.config is not None else spec.seed
    oracle = run_general_baseline(
        truth, sensing, "oracle", spec.endurance_m, spec.sonar_range_m, seed, spec.flown_phase1
    )
    return oracle, False


def _draw(args: argparse.Namespace, log: Any, seabed: Any, truth: Any, say: Any) -> None:
    """The figure and the frames the arguments ask for (none once the stop flag is set)."""
    if args.figure is None and args.frames is None:
        return
    use_agg()
    from recon_opt.mission.summaries import final_knowledge
    from recon_opt.models.fleet import FleetLog
    from recon_opt.report.figures import mission_figure, mission_frames, save_figure
    from recon_opt.report.fleet_figures import fleet_figure, fleet_frames

    fleet = isinstance(log, FleetLog)
    if args.figure is not None:
        if log.risk is not None:
            from recon_opt.report.general_figures import general_figure

            figure = general_figure(log, truth)
        elif fleet:
            figure = fleet_figure(log, seabed)
        else:
            figure = mission_figure(log, seabed, final_knowledge(log, seabed))
        say(f"figure      written to {save_figure(figure, args.figure)}")
    if args.frames is not None and not args.stop.is_set():

        def drawn(k: int, total: int) -> None:
            if not args.json:
                print(f"\rframes      {k} of {total} drawn", end="", file=sys.stderr, flush=True)

        draw_frames = fleet_frames if fleet else mission_frames
        frames = draw_frames(log, seabed, args.frames, args.stop.is_set, drawn)
        if not args.json:
            print(file=sys.stderr)
        if frames is None:
            say(f"frames      not written to {args.frames} (interrupted)")
        elif frames:
            say(f"frames      {len(frames) - 1} PNGs and {frames[-1].name} in {args.frames}")
