"""A mission's log is enough to fly it again: what was flown, on what seabed, with what settings.

A :class:`MissionSpec` holds the seabed itself (not only the seed that made it), where it
came from, the package version, and the mission's configuration or the baseline flown.
Every mission log the command line writes carries one (``"replay"``); :func:`fly` flies it
again, and :func:`differences` says whether the new flight matches the old one.  A mission
repeats exactly when its planner does: greedy, the baselines, and planners bounded by
iterations whose rounds end before their time bound.
"""

from __future__ import annotations

import dataclasses
import math
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from recon_opt import __version__
from recon_opt.fleet.flight import FleetConfig, fleet_config, run_fleet_mission
from recon_opt.fleet.general import run_general_fleet_mission
from recon_opt.fleet.lead import leads_alone
from recon_opt.formats.documents import (
    Document,
    check_header,
    header,
    seabed_from_dict,
    seabed_to_dict,
)
from recon_opt.formats.general import (
    mined_seabed_from_dict,
    mined_seabed_to_dict,
    sensing_from_dict,
)
from recon_opt.formats.risk_documents import sensing_to_dict
from recon_opt.mission.baselines import BASELINES, run_baseline
from recon_opt.mission.general import run_general_mission
from recon_opt.mission.general_baselines import GENERAL_BASELINES, run_general_baseline
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.models import (
    DEFAULT_SONAR_RANGE_M,
    MissionLog,
    ReconInputError,
    RoundRecord,
    Seabed,
    check_sonar_range,
    predated_sonar_range,
)
from recon_opt.models.acoustic import Modem
from recon_opt.models.checks import check_seed
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.fleet import DEFAULT_ENDURANCE_M, Asset, FleetLog
from recon_opt.models.sensor import Sensing
from recon_opt.world.survey import check_phase1

__all__ = [
    "PREDATED_SETTINGS",
    "MissionSpec",
    "differences",
    "fly",
    "spec_from_dict",
    "spec_to_dict",
    "written_by",
]

PREDATED_SETTINGS: dict[str, Any] = {
    "barrier_first": False,
    "phase3_order": "nearer-end",
    "barrier_route": "nearest",
    "barrier_weigh": "odds",
    "confidence_learning": 1.0,
    "search": "plan",
    "leg_stop": "end",
    "phase1": "lawnmower",
}
"""The settings a log written before they existed does not record, each with the value its
mission flew: such a log is flown again with these (the barrier weighed after the candidate's
confidence, phase 3 from the nearer end, barriers of the fewest cells nearest first, a fixed
confidence, every leg flown to its end, the lawnmower first), not with the settings' defaults."""


@dataclass(frozen=True)
class MissionSpec:
    """A mission to fly: a seabed and either a planner's configuration or a baseline.

    Parameters
    ----------
    seabed
        The ground truth.
    config
        The planner mission's settings (None for a baseline).
    baseline
        ``full``, ``seebyte`` or ``oracle`` (None for a planner mission).
    endurance_m
        A baseline's endurance (a planner mission's is in its config).
    source
        Where the seabed came from (generator arguments or a map file), for people.
    fleet
        A fleet mission's vehicles and rendezvous (None: one vehicle).
    sonar_range_m
        Metres each side of the track the sonar observes: a baseline's, and the one the
        baselines a mission is compared with fly; a planner mission's config says the same,
        and a fleet's vehicles each say their own.
    truth, sensing
        In the general world (SPEC §9): the four-class seabed with its mines (``seabed`` is
        its flat cells) and the sensing to fly with; both None in the two-class world.
    seed
        The seed of a general-world baseline's looks (a planner mission's is its config's).
    phase1
        What phase 1 flies (:data:`~recon_opt.world.survey.PHASE1_SETTINGS`): a baseline
        oracle's, and the one the oracles a mission is compared with fly; a planner mission's
        config says the same.  ``auto`` (default) is :attr:`flown_phase1`.
    """

    seabed: Seabed
    config: MissionConfig | None = None
    baseline: str | None = None
    endurance_m: float = DEFAULT_ENDURANCE_M
    source: dict[str, Any] = field(default_factory=dict)
    fleet: FleetConfig | None = None
    sonar_range_m: float = DEFAULT_SONAR_RANGE_M
    truth: MinedSeabed | None = None
    sensing: Sensing | None = None
    seed: int = 0
    phase1: str = "auto"

    def __post_init__(self) -> None:
        if (self.truth is None) != (self.sensing is None):
            raise ReconInputError("a general mission needs both its truth and its sensing")
        if self.truth is not None:
            if self.baseline is not None and self.baseline not in GENERAL_BASELINES:
                raise ReconInputError(
                    f"baseline {self.baseline!r} flies the two-class world only "
                    f"(in the general world: {', '.join(GENERAL_BASELINES)})"
                )
            if self.truth.seabed != self.seabed:
                raise ReconInputError("the seabed must be the general truth's flat cells")
        if (self.config is None) == (self.baseline is None):
            raise ReconInputError("a mission is a planner's config or a baseline, exactly one")
        if self.fleet is not None and self.baseline is not None:
            raise ReconInputError("a baseline flies one vehicle: it has no fleet")
        if self.baseline is not None and self.baseline not in BASELINES:
            names = ", ".join(BASELINES)
            raise ReconInputError(f"baseline must be one of {names}, got {self.baseline!r}")
        check_sonar_range(self.sonar_range_m)
        if self.config is not None and self.config.sonar_range_m != self.sonar_range_m:
            raise ReconInputError(
                f"the mission's sonar range {self.sonar_range_m:g} m differs from its "
                f"config's {self.config.sonar_range_m:g} m"
            )
        check_phase1(self.phase1, setting=True)
        if self.config is not None and self.config.phase1 != self.phase1:
            raise ReconInputError(
                f"the mission's phase 1 {self.phase1!r} differs from its config's "
                f"{self.config.phase1!r}"
            )

    @property
    def flown_phase1(self) -> str:
        """What phase 1 the mission and the oracles it is compared with fly
        (:data:`~recon_opt.world.survey.PHASE1S`): ``phase1`` resolved, ``auto`` the lawnmower
        for a baseline, what :func:`~recon_opt.fleet.flight.fleet_config` says for a fleet and
        :meth:`~recon_opt.mission.loop.MissionConfig.flown_phase1` for one vehicle."""
        if self.phase1 != "auto" or self.config is None:
            return "lawnmower" if self.phase1 == "auto" else self.phase1
        if self.fleet is not None:
            return fleet_config(self.config, one_look_decides=self.truth is None).phase1
        perfect = self.sensing is None or self.sensing.sensor.is_perfect
        return self.config.flown_phase1(one_look_decides=perfect)


def fly(
    spec: MissionSpec,
    on_round: Callable[[RoundRecord], None] | None = None,
    stop: threading.Event | None = None,
) -> MissionLog | FleetLog:
    """Fly the mission ``spec`` describes."""
    if spec.baseline is not None and spec.truth is not None and spec.sensing is not None:
        return run_general_baseline(
            spec.truth,
            spec.sensing,
            spec.baseline,
            spec.endurance_m,
            spec.sonar_range_m,
            spec.seed,
            spec.flown_phase1,
        )
    if spec.baseline is not None:
        return run_baseline(
            spec.seabed, spec.baseline, spec.endurance_m, spec.sonar_range_m, spec.flown_phase1
        )
    if spec.fleet is not None and spec.truth is not None and spec.sensing is not None:
        return run_general_fleet_mission(
            spec.truth, spec.sensing, spec.fleet, spec.config, on_round, stop
        )
    if spec.fleet is not None:
        return run_fleet_mission(spec.seabed, spec.fleet, spec.config, on_round, stop)
    if spec.truth is not None:
        return run_general_mission(spec.truth, spec.sensing, spec.config, on_round, stop)
    return run_mission(spec.seabed, spec.config, on_round=on_round, stop=stop)


def spec_to_dict(spec: MissionSpec) -> Document:
    """The spec as the ``replay`` object of a mission log."""
    return {
        **header("replay"),
        "recon_opt_version": __version__,
        "seabed": seabed_to_dict(spec.seabed)
        if spec.truth is None
        else mined_seabed_to_dict(spec.truth),
        "seabed_source": spec.source,
        "config": dataclasses.asdict(spec.config) if spec.config is not None else None,
        "baseline": spec.baseline,
        "endurance_m": spec.endurance_m,
        "sonar_range_m": spec.sonar_range_m,
        "phase1": spec.phase1,
        "fleet": _fleet_to_dict(spec) if spec.fleet is not None else None,
        **({} if spec.sensing is None else {"sensing": sensing_to_dict(spec.sensing)}),
        **({"seed": spec.seed} if spec.sensing is not None and spec.baseline else {}),
    }


def _fleet_to_dict(spec: MissionSpec) -> Document:
    """The fleet of ``spec``, whether its first vehicle flies alone resolved
    (:func:`~recon_opt.fleet.lead.leads_alone`)."""
    assert spec.fleet is not None
    doc = dataclasses.asdict(spec.fleet)
    for a in doc["assets"]:
        a["start"] = list(a["start"]) if a["start"] is not None else None
    cfg = fleet_config(spec.config, one_look_decides=spec.truth is None)
    doc["lead_alone"] = leads_alone(spec.fleet, cfg.search == "paths")
    return doc


def _fleet_from_dict(doc: object, predated_sonar_m: float) -> FleetConfig:
    if not isinstance(doc, dict):
        raise ReconInputError(f"field 'replay.fleet' must be an object, got {doc!r}")
    assets = doc.get("assets")
    if not isinstance(assets, list) or not all(isinstance(a, dict) for a in assets):
        raise ReconInputError("field 'replay.fleet.assets' must be a list of objects")
    try:
        vehicles = tuple(
            Asset(
                **{
                    "sonar_range_m": predated_sonar_m,
                    **a,
                    "start": tuple(a["start"]) if a.get("start") is not None else None,
                }
            )
            for a in assets
        )
        settings = {"lead_alone": False, **{k: v for k, v in doc.items() if k != "assets"}}
        modem = settings.get("modem")
        if isinstance(modem, dict):
            settings["modem"] = Modem(**modem)
        return FleetConfig(vehicles, **settings)
    except (TypeError, ReconInputError) as exc:
        raise ReconInputError(f"field 'replay.fleet': {exc}") from None


def written_by(doc: object) -> str | None:
    """The package version that wrote a mission log's (or a ``replay`` object's) mission, if
    it says."""
    if isinstance(doc, dict) and isinstance(doc.get("replay"), dict):
        doc = doc["replay"]
    version = doc.get("recon_opt_version") if isinstance(doc, dict) else None
    return version if isinstance(version, str) else None


def spec_from_dict(doc: object) -> MissionSpec:
    """The spec of a mission log's ``replay`` object (or of a whole mission log).

    A log written before the sonar's range was a setting flies again with
    :func:`~recon_opt.models.sonar.predated_sonar_range` of its cells: its legs observed the
    cells they touched."""
    if isinstance(doc, dict) and doc.get("schema") == "recon_opt.mission":
        if not isinstance(doc.get("replay"), dict):
            raise ReconInputError("the mission log has no 'replay' object to fly it again from")
        doc = doc["replay"]
    d = check_header(doc, "replay")
    truth, sensing = None, None
    if "sensing" in d:
        sensing = sensing_from_dict(d["sensing"], "replay.sensing")
        truth = mined_seabed_from_dict(d.get("seabed"))
        seabed = truth.seabed
    else:
        seabed = seabed_from_dict(d.get("seabed"))
    predated = predated_sonar_range(seabed.cell_m)
    config = d.get("config")
    cfg = _config_from_dict(config, predated) if config is not None else None
    endurance = d.get("endurance_m", DEFAULT_ENDURANCE_M)
    if not (isinstance(endurance, int | float) and math.isfinite(endurance) and endurance > 0):
        raise ReconInputError(f"field 'replay.endurance_m' must be > 0, got {endurance!r}")
    source = d.get("seabed_source", {})
    fleet = d.get("fleet")
    sonar = check_sonar_range(d.get("sonar_range_m", predated), name="field 'replay.sonar_range_m'")
    return MissionSpec(
        seabed,
        cfg,
        d.get("baseline"),
        float(endurance),
        source if isinstance(source, dict) else {},
        _fleet_from_dict(fleet, predated) if fleet is not None else None,
        sonar,
        truth,
        sensing,
        check_seed(d.get("seed", 0), "field 'replay.seed'"),
        _phase1(d.get("phase1", "lawnmower")),
    )


def _phase1(value: object) -> str:
    """``replay.phase1`` checked (a log written before the setting flew the lawnmower)."""
    try:
        return check_phase1(value, setting=True)
    except ReconInputError as exc:
        raise ReconInputError(f"field 'replay.phase1': {exc}") from None


def _config_from_dict(config: object, predated_sonar_m: float) -> MissionConfig:
    """A planner mission's settings from ``replay.config``; the settings it does not record
    take the values they had when it was flown."""
    if not isinstance(config, dict):
        raise ReconInputError(f"field 'replay.config' must be an object, got {config!r}")
    names = {f.name for f in dataclasses.fields(MissionConfig)}
    unknown = sorted(set(config) - names)
    if unknown:
        raise ReconInputError(f"field 'replay.config' has an unknown setting {unknown[0]!r}")
    try:
        return MissionConfig(**{**PREDATED_SETTINGS, "sonar_range_m": predated_sonar_m, **config})
    except (TypeError, ReconInputError) as exc:
        raise ReconInputError(f"field 'replay.config': {exc}") from None


def differences(log: MissionLog | FleetLog, recorded: Document) -> list[str]:
    """How ``log`` differs from a recorded mission log in outcome, distance and corridor
    (empty when it flew the same mission)."""
    out = []
    if log.outcome.value != recorded.get("outcome"):
        out.append(f"outcome {log.outcome.value} (recorded {recorded.get('outcome')})")
    distance = recorded.get("distance_m")
    if not (isinstance(distance, int | float) and abs(log.distance_m - distance) <= 1e-6):
        out.append(f"distance {log.distance_m:.3f} m (recorded {distance})")
    if [list(c) for c in log.corridor] != recorded.get("corridor"):
        out.append("corridor")
    return out
