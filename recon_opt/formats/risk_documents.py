"""The general world's account in a mission log (SPEC §9): the sensing flown with and the risk
decided, as JSON-ready dicts (documented in ``docs/json.md``)."""

from __future__ import annotations

from typing import Any

from recon_opt.models.risk_report import RiskReport
from recon_opt.models.sensor import Sensing

__all__ = ["risk_to_dict", "sensing_to_dict"]


def sensing_to_dict(sensing: Sensing) -> dict[str, Any]:
    """The sensing a mission flew with, JSON-ready."""
    return {
        "sensor": sensing.sensor.to_dict(),
        "mine_density": list(sensing.mine_density),
        "max_risk": sensing.max_risk,
        "pass_cap": sensing.pass_cap,
        "look_worth_m": sensing.look_worth_m,
    }


def risk_to_dict(report: RiskReport) -> dict[str, Any]:
    """A general mission's risk account: the keys ``mission --json`` adds (``risk``,
    ``mines_detected``, ``missed_mines``, ``contacts``) and the account in full
    (``risk_account``)."""
    return {
        "risk": report.risk,
        "mines_detected": report.mines_detected,
        "missed_mines": report.missed_mines,
        "contacts": report.contacts,
        "risk_account": {
            "sensing": sensing_to_dict(report.sensing),
            "clear_level": report.clear_level,
            "safest_corridor": [list(c) for c in report.safest],
            "safest_risk": report.safest_risk,
            "best_case_risk": report.best_case_risk,
            "passes": len(report.looks),
            "looks": [
                [look.cell[0], look.cell[1], int(look.reading), int(look.detected)]
                for look in report.looks
            ],
            "knowledge": report.knowledge.to_ascii().splitlines(),
        },
    }
