"""The seabed the options describe: a generated one (seed, size, flat fraction, correlation) or
a map file, and where it came from, for the mission log."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from recon_opt.models import DEFAULT_SIDE_M, ReconInputError, Seabed
from recon_opt.models.classes import MinedSeabed, SeabedClass
from recon_opt.models.sensor import Sensing
from recon_opt.options.arguments import GENERAL_OPTIONS, GENERATOR_DEFAULTS

if TYPE_CHECKING:
    from recon_opt.formats.area import AreaLaid
    from recon_opt.formats.products import ProductCodes
    from recon_opt.models.placement import Placement

__all__ = [
    "area_of",
    "edges_of",
    "general_given",
    "make_seabed",
    "make_truth",
    "placement_of",
    "product_classes",
    "seabed_source",
    "sensing_of",
]


def seabed_source(args: argparse.Namespace) -> dict[str, Any]:
    """Where the seabed of the arguments comes from, for the mission log."""
    if args.map is not None:
        return {"map": str(args.map), "side_m": args.side}
    if getattr(args, "product", None) is not None:
        place = {k: getattr(args, k) for k in ("origin", "heading", "crs")}
        product = {"product": str(args.product), "codes": str(args.product_codes)}
        return {**product, "n": args.n, "side_m": args.side, **place}
    source = {"seed": args.seed, "n": args.n, "flat": args.flat, "corr": args.corr}
    if getattr(args, "fractions", None) is not None:
        del source["flat"]
        source["fractions"] = args.fractions
    return {**source, "side_m": args.side}


def make_seabed(args: argparse.Namespace) -> Seabed:
    """The seabed the arguments describe; a generated one is refused before it is made if
    its first round would not fit in memory."""
    from recon_opt.formats.documents import read_seabed
    from recon_opt.world.seabed import random_seabed

    if args.map is not None:
        _check_map_alone(args)
        return read_seabed(args.map, args.side)
    classes = product_classes(args)
    if classes is not None:
        return Seabed(classes == SeabedClass.FLAT, args.side)
    _check_fits(args, args.flat)
    return random_seabed(args.n, args.flat, args.corr, args.seed, args.side)


def _check_map_alone(args: argparse.Namespace) -> None:
    if getattr(args, "product", None) is not None:
        raise ReconInputError("--map and --product exclude each other: give one seabed")
    given = [k for k, d in GENERATOR_DEFAULTS.items() if getattr(args, k) != d]
    if given:
        raise ReconInputError(f"--{given[0]} cannot be given with --map: the map sets the seabed")


def _product_codes(args: argparse.Namespace) -> ProductCodes | None:
    """The codes file of the arguments' ``--product`` (None without one); each needs the
    other, and a product sets the seabed's classes (``--n`` and ``--side`` its grid)."""
    from recon_opt.formats.products import read_codes

    product, codes = getattr(args, "product", None), getattr(args, "product_codes", None)
    if product is None and codes is None:
        return None
    if product is None or codes is None:
        given, needed = (
            ("--product", "--product-codes")
            if codes is None
            else (
                "--product-codes",
                "--product",
            )
        )
        raise ReconInputError(f"{given} needs {needed}")
    for key in ("flat", "corr"):
        if getattr(args, key) != GENERATOR_DEFAULTS[key]:
            raise ReconInputError(f"--{key} cannot be given with --product: it sets the seabed")
    if getattr(args, "fractions", None) is not None:
        raise ReconInputError("--fractions cannot be given with --product: it sets the seabed")
    return read_codes(codes)


def product_classes(args: argparse.Namespace) -> NDArray[np.int8] | None:
    """The classes of the arguments' ``--product`` on the ``--n`` × ``--n`` grid of side
    ``--side`` placed by ``--origin``, ``--heading`` and ``--crs``; None without one."""
    from recon_opt.formats.globe import Globe
    from recon_opt.formats.products import read_product

    codes = _product_codes(args)
    if codes is None:
        return None
    if not isinstance(args.n, int) or args.n < 3:
        raise ReconInputError(f"--n must be at least 3 cells, got {args.n!r}")
    globe = Globe.of(placement_of(args))
    return read_product(args.product, codes, args.n, args.side, globe)


def _check_fits(args: argparse.Namespace, flat: float) -> None:
    """Refuse a generated seabed before it is made if its first round would not fit in memory."""
    if isinstance(args.n, int) and args.n >= 3 and 0 <= flat <= 1:
        from recon_opt.world.sizes import check_hypotheses_fit, check_waypoints_fit

        # its survey columns hold about flat · n anchors each, and the first round's
        # waypoints are some of the cells the lawnmower left unknown
        check_hypotheses_fit([(flat * args.n) ** 2] * 2, args.n)
        check_waypoints_fit(args.n * (args.n - 3))


def _numbers(text: str, flag: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise ReconInputError(f"{flag} must be numbers separated by commas, got {text!r}") from None


def general_given(args: argparse.Namespace) -> list[str]:
    """The general world's options the arguments give, as flags (a four-class ``--map`` is
    named too): a mission with any is flown in the general world."""
    from recon_opt.formats.general import is_four_class

    given = [
        "--" + k.replace("_", "-") for k in GENERAL_OPTIONS if getattr(args, k, None) is not None
    ]
    if getattr(args, "map", None) is not None and is_four_class(args.map):
        given.append("--map (a four-class map)")
    codes = _product_codes(args)
    if codes is not None and set(codes.classes.values()) - {SeabedClass.FLAT, SeabedClass.COMPLEX}:
        given.append("--product-codes (rippled or mixed classes)")
    return given


def sensing_of(args: argparse.Namespace) -> Sensing:
    """The sensing the arguments give: ``--mines``, ``--sensor``, ``--max-risk``,
    ``--pass-cap``, each the two-class world's where not given."""
    from recon_opt.formats.general import read_sensor
    from recon_opt.models.classes import TODAYS_MINES
    from recon_opt.models.sensor import DEFAULT_MAX_RISK, DEFAULT_PASS_CAP, Sensor

    density: tuple[float, ...] = TODAYS_MINES
    if args.mines is not None:
        values = _numbers(args.mines, "--mines")
        if len(values) not in (1, 4):
            raise ReconInputError(f"--mines takes one number or four, got {len(values)}")
        density = tuple(values * 4 if len(values) == 1 else values)
    sensor = Sensor.perfect()
    if args.sensor == "default":
        sensor = Sensor.default()
    elif args.sensor not in (None, "perfect"):
        sensor = read_sensor(args.sensor)
    try:
        return Sensing(
            sensor,
            density,  # type: ignore[arg-type]
            DEFAULT_MAX_RISK if args.max_risk is None else args.max_risk,
            DEFAULT_PASS_CAP if args.pass_cap is None else args.pass_cap,
            0.0 if args.look_worth is None else args.look_worth,
        )
    except ReconInputError as exc:
        flag = {
            "mine density": "--mines",
            "max risk": "--max-risk",
            "pass cap": "--pass-cap",
            "look worth": "--look-worth",
        }
        named = next((f for k, f in flag.items() if k in str(exc)), None)
        raise ReconInputError(f"{named}: {exc}" if named else str(exc)) from None


def make_truth(args: argparse.Namespace, sensing: Sensing) -> MinedSeabed:
    """The four-class seabed the arguments describe: ``--fractions`` (or ``--flat f`` as
    ``f,0,0,1-f``) or a ``--map``, its mines drawn from ``sensing``'s densities with
    ``--seed`` where the map marks none."""
    from recon_opt.formats.general import read_mined_seabed
    from recon_opt.world.terrain import draw_mines, random_mined_seabed

    if args.map is not None:
        if args.fractions is not None:
            raise ReconInputError("--fractions cannot be given with --map: the map sets the seabed")
        _check_map_alone(args)
        return read_mined_seabed(args.map, args.side, sensing.mine_density, args.seed)
    classes = product_classes(args)
    if classes is not None:
        mines = draw_mines(classes, sensing.mine_density, args.seed)
        return MinedSeabed(classes, mines, args.side)
    if args.fractions is None:
        fractions = [args.flat, 0.0, 0.0, 1.0 - args.flat]
    else:
        if args.flat != GENERATOR_DEFAULTS["flat"]:
            raise ReconInputError("--flat and --fractions exclude each other: give one")
        fractions = _numbers(args.fractions, "--fractions")
    try:
        _check_fits(args, 1.0 - float(fractions[3]) if len(fractions) == 4 else 0.0)
        return random_mined_seabed(
            args.n, fractions, args.corr, args.seed, args.side, sensing.mine_density
        )
    except ReconInputError as exc:
        raise ReconInputError(
            f"--fractions: {exc}" if "fractions" in str(exc) else str(exc)
        ) from None


def edges_of(args: argparse.Namespace) -> tuple[str, str] | None:
    """The ``--edges START,END`` a corridor joins; None without them (west to east)."""
    text = getattr(args, "edges", None)
    if text is None:
        return None
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 2 or not all(parts):
        raise ReconInputError(f"--edges must be START,END (two edge names), got {text!r}")
    return parts[0], parts[1]


def area_of(args: argparse.Namespace) -> AreaLaid | None:
    """The ``--area`` laid under the ``--n`` grid, once (it is kept on ``args``, and ``--side``
    becomes the area's length); None without one. ``--origin``, ``--side`` and ``--map`` are
    refused with it: the area places the grid and sets its side."""
    from recon_opt.formats.area import lay_area, read_area
    from recon_opt.models import DEFAULT_SONAR_RANGE_M

    if getattr(args, "area", None) is None:
        if getattr(args, "edges", None) is not None:
            raise ReconInputError("--edges names edges of an area: give --area")
        return None
    laid: AreaLaid | None = getattr(args, "area_laid", None)
    if laid is not None:
        return laid
    for flag, given in (
        ("--origin", args.origin is not None),
        ("--side", args.side != DEFAULT_SIDE_M),
        ("--map", args.map is not None),
    ):
        if given:
            raise ReconInputError(f"{flag} cannot be given with --area: the area places the grid")
    if not isinstance(args.n, int) or args.n < 3:
        raise ReconInputError(f"--n must be at least 3 cells, got {args.n!r}")
    sonar = DEFAULT_SONAR_RANGE_M if args.sonar_range is None else args.sonar_range
    laid = lay_area(read_area(args.area), args.n, sonar, edges_of(args), args.heading, args.crs)
    args.area_laid, args.side = laid, laid.side_m
    return laid


def placement_of(args: argparse.Namespace) -> Placement:
    """The area's placement the arguments give: the ``--area``'s, or ``--origin LAT,LON``,
    ``--heading``, ``--crs``."""
    from recon_opt.models.placement import DEFAULT_ORIGIN, Placement

    area = area_of(args)
    if area is not None:
        return area.placement
    lat, lon = DEFAULT_ORIGIN
    if args.origin is not None:
        parts = args.origin.split(",")
        try:
            lat, lon = (float(v) for v in parts)
        except ValueError:
            raise ReconInputError(
                f"--origin must be LAT,LON in degrees, got {args.origin!r}"
            ) from None
    heading = 0.0 if args.heading is None else args.heading
    return Placement(lat, lon, heading, args.crs)
