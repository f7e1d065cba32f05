"""A mission as the options ask for it: the options of ``recon-opt mission`` (seabed, planner,
the loop's rules, rewards, fleet, outputs) and the mission they describe, a
:class:`~recon_opt.options.replay.MissionSpec`: a planner's, a baseline's, a fleet's, or a
logged mission's to fly again."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    ReconInputError,
    Seabed,
    anchor_spacing,
    check_sonar_range,
)
from recon_opt.options.arguments import (
    GENERAL_OPTIONS,
    anchor_spacing_arg,
    fleet_args,
    general_args,
    objective_arg,
    reward_args,
    save_map_arg,
    seabed_args,
    sonar_arg,
    sonar_range_of,
    threads_arg,
    time_limit_arg,
)
from recon_opt.options.seabed import (
    area_of,
    edges_of,
    general_given,
    make_seabed,
    make_truth,
    seabed_source,
    sensing_of,
)
from recon_opt.options.solve import check_threads

if TYPE_CHECKING:
    from recon_opt.fleet.flight import FleetConfig
    from recon_opt.formats.area import AreaLaid
    from recon_opt.formats.zones import ZonesLaid
    from recon_opt.mission.loop import MissionConfig
    from recon_opt.models.acoustic import Modem
    from recon_opt.models.classes import MinedSeabed
    from recon_opt.models.sensor import Sensing
    from recon_opt.options.replay import MissionSpec

__all__ = ["FLIGHT_OPTIONS", "add_mission_options", "fleet_of", "spec_of"]

FLIGHT_OPTIONS = (
    "seed",
    "n",
    "flat",
    "corr",
    "map",
    "side",
    "planner",
    "baseline",
    "time_limit",
    "iterations",
    "endurance",
    "sonar_range",
    "anchor_spacing",
    "gap",
    "confidence",
    "horizon",
    "replan",
    "phase3_order",
    "barrier_check",
    "barrier_first",
    "barrier_route",
    "barrier_weigh",
    "confidence_learning",
    "search",
    "leg_stop",
    "phase1",
    "lam",
    "beta",
    "planner_seed",
    "threads",
    "objective",
    "vehicles",
    "fleet",
    "rendezvous_every",
    "window",
    "comms_loss",
    "never_surface",
    "lead_alone",
    "acoustic",
    "modem_range",
    "modem_rate",
    "modem_loss",
    *GENERAL_OPTIONS,
)
"""The options that say what to fly: a replay takes them all from its log."""


def add_mission_options(p: argparse.ArgumentParser) -> None:
    """Every option of ``recon-opt mission``, in the order its help lists them; the parser's
    ``flight_defaults`` are the defaults of :data:`FLIGHT_OPTIONS` (a replay refuses others)."""
    from recon_opt.mission import loop as m
    from recon_opt.mission.baselines import BASELINES

    seabed_args(p)
    general_args(p)
    p.add_argument("--planner", choices=m.PLANNERS, help="the phase-2 planner (default auto)")
    p.add_argument("--baseline", choices=BASELINES, help="fly a baseline instead of a planner")
    _planner_limits(p)
    _search_arg(p)
    _loop_rules(p)
    reward_args(p)
    objective_arg(p)
    p.add_argument(
        "--planner-seed", type=int, help="seed of the planner's search (default: --seed)"
    )
    threads_arg(p)
    _fleet_options(p)
    _outputs(p)
    p.set_defaults(flight_defaults={o: p.get_default(o) for o in FLIGHT_OPTIONS})


def _planner_limits(p: argparse.ArgumentParser) -> None:
    """A round's time limit and iterations, the endurance, the sonar's range, the gap at which
    a plan is taken."""
    from recon_opt.mission import loop as m
    from recon_opt.models.fleet import DEFAULT_ENDURANCE_M

    time_limit_arg(p, "planning seconds per round")
    p.add_argument(
        "--iterations",
        type=int,
        default=m.DEFAULT_ROUND_ITERATIONS,
        help="perturbations of the search per round at most: missions repeat exactly on any "
        f"machine unless a round reaches its time limit (default {m.DEFAULT_ROUND_ITERATIONS})",
    )
    p.add_argument(
        "--endurance",
        type=float,
        default=DEFAULT_ENDURANCE_M,
        help=f"endurance in metres (default {DEFAULT_ENDURANCE_M:g})",
    )
    sonar_arg(p, per_vehicle=True)
    anchor_spacing_arg(p)
    p.add_argument(
        "--gap",
        type=float,
        default=m.DEFAULT_ROUND_GAP,
        help="accept a round's plan once within this relative gap "
        f"(default {m.DEFAULT_ROUND_GAP:g})",
    )


def _search_arg(p: argparse.ArgumentParser) -> None:
    """How phase 2 looks for a corridor (planned rounds, or the likeliest paths), and where a
    leg that decides ends."""
    from recon_opt.mission.loop import MissionConfig
    from recon_opt.mission.paths import SEARCHES
    from recon_opt.mission.vehicle import LEG_STOPS
    from recon_opt.world.survey import PHASE1_SETTINGS

    p.add_argument(
        "--search",
        choices=SEARCHES,
        default=MissionConfig().search,
        help="how phase 2 looks for a corridor: rounds planned on hypotheses by --planner "
        "(plan, the paper's loop; a fleet's team rounds), the likeliest paths attempted in "
        "turn, each chosen again after a failure (paths; a fleet's vehicles all at once, "
        "surfacing in place), or auto (default): the paths when one look decides a cell and "
        "no option only planned rounds take is given (--planner, --objective, --confidence, "
        "--time-limit, a fleet's --rendezvous-every, ...), planned rounds otherwise",
    )
    p.add_argument(
        "--leg-stop",
        choices=LEG_STOPS,
        default=MissionConfig().leg_stop,
        help="where a leg that decides a barrier check or a corridor's attempt ends: where the "
        "deciding cell is seen (find, default) or at the leg's end (end); a fleet's team rounds "
        "fly every leg to its end",
    )
    p.add_argument(
        "--phase1",
        choices=PHASE1_SETTINGS,
        default=MissionConfig().phase1,
        help="what phase 1 flies: the coarse lawnmower (lawnmower), nothing (none: the rounds "
        "start at the launch; the path search only) or auto (default): nothing before the "
        "path search where one look decides a cell, the lawnmower before planned rounds, a "
        "sensor that errs and a baseline; the oracles the mission is compared with fly the same",
    )


def _loop_rules(p: argparse.ArgumentParser) -> None:
    """When phase 3 starts, the horizon, the replanning rule, phase 3's order, the barrier."""
    from recon_opt.mission import loop as m
    from recon_opt.mission.confirmation import PHASE3_ORDERS
    from recon_opt.mission.proofs import BARRIER_ROUTES, BARRIER_WEIGHS
    from recon_opt.world.barrier import BARRIER_ODDS

    p.add_argument(
        "--confidence",
        type=float,
        default=m.DEFAULT_CONFIDENCE,
        help="known-flat fraction of a candidate corridor that starts phase 3 "
        f"(default {m.DEFAULT_CONFIDENCE:g})",
    )
    p.add_argument(
        "--horizon",
        type=float,
        help="a receding horizon: each round's plan at most this many metres (default none)",
    )
    p.add_argument(
        "--replan",
        choices=m.REPLAN_RULES,
        default="always",
        help="after a waypoint is found flat, fly the next round's plan always (default), or "
        "only when it is better than the rest of the last plan by more than --gap",
    )
    p.add_argument(
        "--phase3-order",
        choices=PHASE3_ORDERS,
        default=m.MissionConfig().phase3_order,
        help="the order phase 3 flies a candidate corridor in: from its nearer end, from the "
        "end whose attempt is shorter in expectation (default), or its unknown cells first, "
        "least likely flat first",
    )
    p.add_argument(
        "--barrier-check",
        action=argparse.BooleanOptionalAction,
        default=m.MissionConfig().barrier_check,
        help="before a round, check a barrier when it is the quicker decision, as "
        f"--barrier-weigh says (with odds: {BARRIER_ODDS:g} times likelier than the candidate "
        "corridor) (SPEC §6; on by default; --no-barrier-check flies the paper's literal loop)",
    )
    p.add_argument(
        "--barrier-first",
        action=argparse.BooleanOptionalAction,
        default=m.MissionConfig().barrier_first,
        help="with the barrier check, weigh the barrier first: check a likelier barrier even "
        "when the candidate corridor is confident enough for phase 3 (default on)",
    )
    p.add_argument(
        "--barrier-route",
        choices=BARRIER_ROUTES,
        default=None,
        help="how a barrier check flies: the barrier of least expected distance to a decision "
        "per chance of holding, on the route of least expected distance (default expected), "
        "or the fewest cells, nearest first (nearest: the loop of 0.2.0 and a fleet's rule)",
    )
    p.add_argument(
        "--barrier-weigh",
        choices=BARRIER_WEIGHS,
        default=None,
        help="how the barrier check weighs the barrier against the candidate corridor: "
        "expected metres per chance of a decision, each cell's chance estimated from its "
        "neighbours (default expected), or the fewest cells at fixed odds (odds: the loop of "
        "0.2.0 and a fleet's rule)",
    )
    p.add_argument(
        "--confidence-learning",
        type=float,
        default=None,
        metavar="G",
        help="after k failed phase-3 attempts the confidence needed is 1 - (1 - C) G^k, with C "
        "the --confidence; in (0, 1] (default 0.5; 1: it never changes, the loop of 0.2.0 and "
        "a fleet's rule)",
    )


def _outputs(p: argparse.ArgumentParser) -> None:
    """``--replay`` and what the mission writes: JSON, the log, the figure, frames, the map."""
    p.add_argument(
        "--replay",
        type=Path,
        help="fly the mission of a log (--log) again: the same seabed and settings; exit 1 "
        "if the outcome, distance or corridor differ",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--log", type=Path, help="write the whole mission log as JSON ('-': stdout)")
    p.add_argument("--figure", type=Path, help="write the mission figure (.png, .svg or .pdf)")
    p.add_argument("--frames", type=Path, help="write one PNG per round and a GIF here")
    save_map_arg(p)
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    _globe(p)


def _globe(p: argparse.ArgumentParser) -> None:
    """Where the area lies on the globe and the mission files written there."""
    from recon_opt.models.placement import DEFAULT_ORIGIN

    g = p.add_argument_group("the area on the globe and mission files (the geo extra)")
    g.add_argument(
        "--origin",
        metavar="LAT,LON",
        help="the area's south-west corner in degrees, WGS 84 "
        f"(default {DEFAULT_ORIGIN[0]},{DEFAULT_ORIGIN[1]}: south-east of the Isle of Wight; "
        "a negative latitude as --origin=-33.9,151.2)",
    )
    g.add_argument(
        "--heading",
        type=float,
        metavar="DEG",
        help="the bearing of the area's columns, clockwise from grid north (default 0)",
    )
    g.add_argument(
        "--crs", help="a projected CRS in metres (default: the UTM zone of the south-west corner)"
    )
    for flag, what in (
        ("--geojson", "the mission as GeoJSON (legs, waypoints, plans, corridor, area)"),
        ("--kml", "the mission as KML for Google Earth"),
        ("--csv", "every vehicle's waypoints as CSV (lat, lon, time, speed, vehicle)"),
        ("--html", "an offline map page: the area, what was known, legs, plans, corridor"),
    ):
        g.add_argument(flag, type=Path, help=f"write {what}")
    g.add_argument(
        "--product",
        type=Path,
        metavar="FILE",
        help="the seabed from a classified product laid under the grid: a GeoTIFF or "
        "classified GeoJSON polygons (overrides the generator; --n and --side set the grid)",
    )
    g.add_argument(
        "--area",
        type=Path,
        metavar="AREA.geojson",
        help="the operating area: a GeoJSON polygon (WGS 84) laid under the --n grid, spanning "
        "it from end to end; cells outside it are not flown (places the grid: no --origin, "
        "--side or --map)",
    )
    g.add_argument(
        "--edges",
        metavar="START,END",
        help="the area's two edges a corridor joins, by the names of its LineString features "
        "(default: its west and east ends)",
    )
    g.add_argument(
        "--zones",
        type=Path,
        metavar="ZONES.geojson",
        help="exclusion zones (GeoJSON polygons, WGS 84) no vehicle enters: the cells they "
        "touch are no-fly, legs go around them, no corridor passes them",
    )
    g.add_argument(
        "--product-codes",
        type=Path,
        metavar="CODES.toml",
        help="the product's codes and the class each stands for, and the resampling rule",
    )


def _fleet_options(p: argparse.ArgumentParser) -> None:
    """The fleet's group: ``--vehicles`` or ``--fleet``, the windows, losses, the baseline."""
    from recon_opt.models.acoustic import DEFAULT_MODEM_RANGE_M, DEFAULT_MODEM_RATE
    from recon_opt.models.fleet import DEFAULT_RENDEZVOUS_EVERY_S

    g = fleet_args(
        p,
        "fly K identical AUVs as a fleet (default 1: one vehicle, no rendezvous)",
        "seconds between surfacing windows",
        (None, None),
        (f"{DEFAULT_RENDEZVOUS_EVERY_S:g} per vehicle beyond the first", "a sixth of the period"),
    )
    g.add_argument(
        "--fleet",
        type=Path,
        help="a fleet file (TOML): per [[vehicle]] a name, speed, endurance and start",
    )
    g.add_argument(
        "--comms-loss",
        type=float,
        default=0.0,
        help="chance that a surfacing exchange fails, seeded by --planner-seed (default 0)",
    )
    g.add_argument(
        "--acoustic",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="acoustic messages between surfacings: each vehicle sends every observed cell's "
        "class to the vehicles in range (the path search's fleet)",
    )
    g.add_argument(
        "--modem-range",
        type=float,
        default=None,
        metavar="M",
        help=f"metres an acoustic message reaches (default {DEFAULT_MODEM_RANGE_M:g})",
    )
    g.add_argument(
        "--modem-rate",
        type=float,
        default=None,
        metavar="N",
        help=f"acoustic messages a vehicle sends per minute (default {DEFAULT_MODEM_RATE:g})",
    )
    g.add_argument(
        "--modem-loss",
        type=float,
        default=None,
        metavar="P",
        help="chance that an acoustic message in range is lost, seeded by --planner-seed "
        "(default 0)",
    )
    g.add_argument(
        "--never-surface",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="the baseline: vehicles that never surface together, each flying a mission of its "
        "own from its lawnmower piece; the first to decide ends the fleet",
    )
    g.add_argument(
        "--lead-alone",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="the first vehicle flies one vehicle's mission on what it alone sees, the others "
        "the path search, hearing it when they surface with it: never later than one vehicle "
        "(default: so for a fleet of the path search; --no-lead-alone: all plan on what the "
        "fleet knows)",
    )


_FLEET_ONLY = (
    ("--rendezvous-every", "rendezvous_every", None),
    ("--window", "window", None),
    ("--comms-loss", "comms_loss", 0.0),
    ("--never-surface", "never_surface", False),
    ("--acoustic", "acoustic", False),
    ("--lead-alone", "lead_alone", None),
)
"""The options only a fleet takes: flag, name and default."""


def _given(args: argparse.Namespace, options: tuple[tuple[str, str, Any], ...]) -> list[str]:
    """The flags of ``options`` given other than their defaults."""
    return [flag for flag, name, default in options if getattr(args, name) != default]


def fleet_of(args: argparse.Namespace, sonar_range_m: float) -> FleetConfig | None:
    """The fleet the arguments ask for, or None for one vehicle; ``sonar_range_m`` is every
    vehicle's of ``--vehicles``."""
    from recon_opt.fleet.file import read_fleet
    from recon_opt.fleet.flight import FleetConfig

    if args.fleet is not None and args.vehicles != 1:
        raise ReconInputError("--vehicles and --fleet exclude each other: the file lists them")
    if args.vehicles < 1:
        raise ReconInputError(f"--vehicles must be at least 1, got {args.vehicles}")
    if args.fleet is None and args.vehicles == 1:
        if given := _given(args, _FLEET_ONLY):
            raise ReconInputError(f"{given[0]} needs a fleet: --vehicles K (K > 1) or --fleet")
        return None
    if args.baseline is not None:
        raise ReconInputError("--baseline flies one vehicle: it cannot be given with a fleet")
    clash = _given(args, (*_FLEET_ONLY[:3], _FLEET_ONLY[4]))
    if args.never_surface and (given := clash + ["--lead-alone"] * bool(args.lead_alone)):
        raise ReconInputError(f"--never-surface has no rendezvous: {given[0]} cannot be given")
    settings = {
        "rendezvous_every_s": args.rendezvous_every,
        "window_s": args.window,
        "comms_loss": args.comms_loss,
        "surfacing": not args.never_surface,
        "modem": modem_of(args),
        "lead_alone": args.lead_alone,
    }
    if args.fleet is not None:
        for option in ("endurance", "sonar_range"):
            if getattr(args, option) != args.flight_defaults[option]:
                flag = "--" + option.replace("_", "-")
                raise ReconInputError(f"{flag} is per vehicle in the fleet file, not on --fleet")
        return FleetConfig(read_fleet(args.fleet), **settings)
    return FleetConfig.identical(args.vehicles, args.endurance, sonar_range_m, **settings)


_MODEM = (
    ("--modem-range", "modem_range", "range_m"),
    ("--modem-rate", "modem_rate", "per_minute"),
    ("--modem-loss", "modem_loss", "loss"),
)
"""The modem's options: flag, name and the :class:`~recon_opt.models.acoustic.Modem` field."""


def modem_of(args: argparse.Namespace) -> Modem | None:
    """The acoustic modem the arguments ask for (``--acoustic``), or None."""
    from recon_opt.models.acoustic import Modem

    tuned = {field: getattr(args, name) for _, name, field in _MODEM}
    if not args.acoustic:
        if given := [flag for flag, name, _ in _MODEM if getattr(args, name) is not None]:
            raise ReconInputError(f"{given[0]} tunes the acoustic modem: it needs --acoustic")
        return None
    return Modem(**{field: value for field, value in tuned.items() if value is not None})


def _narrowest_sonar(args: argparse.Namespace, fleet: FleetConfig, side_m: float) -> float:
    """The fleet's vehicles' sonar ranges checked; the narrowest, which the baselines a fleet
    is compared with fly."""
    for a in fleet.assets:
        if a.sonar_range_m != DEFAULT_SONAR_RANGE_M:
            what = f"{args.fleet}: vehicle {a.name!r}: sonar range"
            check_sonar_range(a.sonar_range_m, side_m, what)
    return min(a.sonar_range_m for a in fleet.assets)


def spec_of(args: argparse.Namespace) -> MissionSpec:
    """What to fly: the arguments' mission, or a log's with ``--replay``."""
    from recon_opt.mission.loop import check_confidence_learning
    from recon_opt.options.replay import MissionSpec

    if args.replay is not None:
        return _replayed(args)
    if args.baseline is not None and args.planner is not None:
        raise ReconInputError("--planner and --baseline exclude each other: baselines do not plan")
    _check_path_search(args)
    _check_phase1(args)
    if args.endurance <= 0:
        raise ReconInputError(f"endurance must be a positive distance, got {args.endurance}")
    area = area_of(args)
    seabed, truth, sensing = _world_of(args)
    source = seabed_source(args)
    if area is not None or getattr(args, "zones", None) is not None:
        laid = _no_fly(args, truth or seabed, area)
        seabed, truth = laid.seabed, laid.truth
        if area is not None:
            source["area"] = area.record(args.area, edges_of(args))
        if args.zones is not None:
            source["zones"] = laid.record(args.zones)
    sonar = sonar_range_of(args, seabed.side_m)
    fleet = fleet_of(args, sonar)
    if fleet is not None:
        sonar = _narrowest_sonar(args, fleet, seabed.side_m)
    anchor_spacing(args.anchor_spacing, seabed.cell_m)
    if args.confidence_learning is not None:
        check_confidence_learning(args.confidence_learning)
    seed = args.seed if args.planner_seed is None else args.planner_seed
    world: dict[str, Any] = {"source": source, "sonar_range_m": sonar, "truth": truth}
    world |= {"sensing": sensing, "phase1": args.phase1}
    if args.baseline is not None:
        return MissionSpec(
            seabed, baseline=args.baseline, endurance_m=args.endurance, seed=seed, **world
        )
    check_threads(args.threads)
    config = _config_of(args, sonar, seed, fleet is not None)
    spec = MissionSpec(seabed, config, fleet=fleet, **world)
    if fleet is None:
        _check_endurance(args.endurance, seabed, spec.flown_phase1)
    return spec


def _config_of(args: argparse.Namespace, sonar: float, seed: int, fleet: bool) -> MissionConfig:
    """The planner's settings the arguments give, with the sonar's range and the planner's
    seed (``fleet``: for a fleet's mission)."""
    from recon_opt.mission.loop import MissionConfig

    return MissionConfig(
        planner=args.planner or "auto",
        time_limit=args.time_limit,
        iterations=args.iterations,
        endurance_m=args.endurance,
        lam=args.lam,
        beta=args.beta,
        confidence=args.confidence,
        seed=seed,
        threads=args.threads,
        gap_tolerance=args.gap,
        barrier_check=args.barrier_check,
        barrier_first=args.barrier_first,
        objective=args.objective,
        horizon_m=args.horizon,
        replan=args.replan,
        phase3_order=args.phase3_order,
        sonar_range_m=sonar,
        anchor_spacing_m=args.anchor_spacing,
        search="plan" if args.search == "auto" and _asks_for_rounds(args, fleet) else args.search,
        leg_stop=args.leg_stop,
        phase1=args.phase1,
        **_barrier_rules(args, fleet),
    )


def _asks_for_rounds(args: argparse.Namespace, fleet: bool) -> bool:
    """Whether the arguments ask ``--search auto`` for planned rounds: ``--planner`` given at
    all, or a fleet's ``--rendezvous-every`` (the period of team rounds' windows; a fleet's
    path search surfaces when its attempts say)."""
    return args.planner is not None or (fleet and args.rendezvous_every is not None)


def _replayed(args: argparse.Namespace) -> MissionSpec:
    """The logged mission ``--replay`` names; no other flight option may be given."""
    from recon_opt.formats.documents import read_document
    from recon_opt.options.replay import spec_from_dict

    given = [o for o, d in args.flight_defaults.items() if getattr(args, o) != d]
    if given:
        option = "--" + given[0].replace("_", "-")
        raise ReconInputError(f"--replay flies the logged mission: {option} cannot be given")
    args.recorded = read_document(args.replay)
    return spec_from_dict(args.recorded)


def _no_fly(
    args: argparse.Namespace, seabed: Seabed | MinedSeabed, area: AreaLaid | None
) -> ZonesLaid:
    """``seabed`` (a general world's truth) with the cells outside the ``--area`` and those of
    the ``--zones`` no-fly, the zones laid where ``--area`` or ``--origin``, ``--heading`` and
    ``--crs`` place the grid."""
    import numpy as np

    from recon_opt.formats.globe import Globe
    from recon_opt.formats.zones import lay_zones, read_zones, zone_cells
    from recon_opt.options.seabed import placement_of

    if args.baseline == "certify":
        raise ReconInputError(
            "--baseline certify: the certifying oracle's bound is proved for open waters"
        )
    outside = None if area is None else area.outside
    zones = np.zeros((seabed.n, seabed.n), dtype=bool)
    if args.zones is not None:
        globe = Globe.of(placement_of(args))
        zones = zone_cells(read_zones(args.zones), seabed.n, seabed.side_m, globe, outside)
    return lay_zones(seabed, zones, outside)


def _world_of(args: argparse.Namespace) -> tuple[Seabed, MinedSeabed | None, Sensing | None]:
    """The seabed the arguments describe, and in the general world its truth and sensing."""
    if not general_given(args):
        return make_seabed(args), None, None
    if args.baseline == "certify":
        raise ReconInputError(
            "--baseline certify flies the two-class world only: in the general world, "
            "full, seebyte and oracle"
        )
    sensing = sensing_of(args)
    truth = make_truth(args, sensing)
    return truth.seabed, truth, sensing


def _check_path_search(args: argparse.Namespace) -> None:
    """With ``--search paths``, refuse what it cannot fly with: a baseline, a planner, a fleet
    whose sonar errs."""
    if args.search != "paths":
        return
    _refuse(
        "--search paths",
        (args.baseline is not None, "--baseline: baselines do not search"),
        (args.planner is not None, "--planner: the path search plans no rounds"),
        (args.objective != "coverage", "--objective: the path search plans no rounds"),
        (
            (args.vehicles != 1 or args.fleet is not None) and bool(general_given(args)),
            "a fleet in the general world: its rounds are planned as a team",
        ),
    )


def _check_phase1(args: argparse.Namespace) -> None:
    """With ``--phase1 none``, refuse what flies planned rounds (which need the survey
    columns): ``--search plan``, a planner named, another objective."""
    if args.phase1 != "none":
        return
    _refuse(
        "--phase1 none",
        (args.search == "plan", "--search plan: planned rounds need the survey columns"),
        (args.planner is not None, "--planner: it asks for planned rounds"),
        (args.objective != "coverage", "--objective: it asks for planned rounds"),
    )


def _refuse(option: str, *clashes: tuple[bool, str]) -> None:
    """Refuse ``option`` with the first of ``clashes`` given: each whether it is, and what."""
    for given, what in clashes:
        if given:
            raise ReconInputError(f"{option} cannot be given with {what}")


def _barrier_rules(args: argparse.Namespace, fleet: bool) -> dict[str, Any]:
    """The barrier route, weigh and confidence learning the arguments give (those not given are
    the planner's defaults); a fleet weighs every candidate at the fixed confidence
    (:func:`~recon_opt.fleet.flight.fleet_config`), and refuses a learning one."""
    from recon_opt.mission.proofs import FIXED_BARRIER_RULES

    given = {k: getattr(args, k) for k in FIXED_BARRIER_RULES if getattr(args, k) is not None}
    if not fleet:
        return given
    fixed = FIXED_BARRIER_RULES["confidence_learning"]
    if given.get("confidence_learning", fixed) != fixed:
        raise ReconInputError(
            f"a fleet weighs candidates at a fixed confidence: --confidence-learning "
            f"{given['confidence_learning']} cannot be given with --vehicles or --fleet "
            f"(a fleet's is {fixed})"
        )
    return given


def _check_endurance(endurance_m: float, seabed: Seabed, phase1: str) -> None:
    """Refuse an endurance too short for the phase-1 lawnmower, which a planner's mission
    flies before it plans (a baseline flies as far as it can instead; a mission that flies
    no phase 1 plans at once)."""
    from recon_opt.world.survey import phase1_route, route_length_m

    lawnmower = route_length_m(phase1_route(seabed.n, seabed.no_fly, phase1), seabed.cell_m)
    if endurance_m < lawnmower:
        raise ReconInputError(
            f"endurance {endurance_m:g} m is shorter than the phase-1 lawnmower "
            f"({lawnmower:,.0f} m on this seabed), which a mission flies before it plans"
        )
