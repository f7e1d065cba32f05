"""The general world's sensor and evidence: validation tables and the documented defaults."""

from __future__ import annotations

import numpy as np
import pytest

from recon_opt.models import ReconInputError
from recon_opt.models.classes import SeabedClass
from recon_opt.models.evidence import Evidence, Look
from recon_opt.models.sensor import Sensor

EYE = np.eye(4)


def test_defaults_are_graded() -> None:
    """Flat is classified and searched best, complex worst (SPEC §9.2)."""
    s = Sensor.default()
    diagonal = np.diag(s.confusion)
    assert diagonal[0] == diagonal.max()
    assert diagonal[0] > diagonal[2]
    assert list(s.detection) == sorted(s.detection, reverse=True)
    assert list(s.false_alarm) == sorted(s.false_alarm)
    assert not s.is_perfect
    assert Sensor.perfect().is_perfect
    assert Sensor(**s.to_dict()) == s  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"confusion": np.eye(3)}, "4 × 4"),
        ({"confusion": EYE * 0.5}, "confusion row flat must sum to 1"),
        ({"confusion": [[1, 0, 0, 0]] * 3 + [[0, 0, 0, 2]]}, "complex value must lie"),
        ({"detection": [1, 1, 1]}, "detection must hold 4"),
        ({"false_alarm": [0, 0, 0, float("nan")]}, "false_alarm: the complex value"),
        ({"detection": [0.5] * 4, "false_alarm": [0.5] * 4}, "detection must exceed false_alarm"),
    ],
)
def test_bad_sensors(kwargs: dict[str, object], message: str) -> None:
    base: dict[str, object] = {
        "confusion": EYE,
        "detection": np.ones(4),
        "false_alarm": np.zeros(4),
    }
    with pytest.raises(ReconInputError, match=message):
        Sensor(**{**base, **kwargs})  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("readings", "detections", "message"),
    [
        (np.zeros((3, 3, 3), int), np.zeros((3, 3), int), "shape"),
        (np.zeros((3, 3, 4), int), np.zeros((3, 2), int), "detections must have shape"),
        (-np.ones((3, 3, 4), int), np.zeros((3, 3), int), "whole numbers"),
        (np.zeros((3, 3, 4), int), np.ones((3, 3), int), "more detections than passes"),
    ],
)
def test_bad_evidence(readings: np.ndarray, detections: np.ndarray, message: str) -> None:
    with pytest.raises(ReconInputError, match=message):
        Evidence(readings, detections)


def test_a_look_outside_the_grid_is_refused() -> None:
    with pytest.raises(ReconInputError, match="outside"):
        Evidence.none(3).with_looks([Look((3, 0), SeabedClass.FLAT, False)])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"max_risk": 1.0}, "max risk must lie in"),
        ({"pass_cap": 0}, "pass cap must be a whole number"),
        ({"look_worth_m": -1.0}, "look worth must be metres >= 0, got -1.0"),
        ({"look_worth_m": float("inf")}, "look worth must be metres >= 0"),
        ({"look_worth_m": True}, "look worth must be metres >= 0, got True"),
    ],
)
def test_bad_sensing(kwargs: dict[str, object], message: str) -> None:
    from recon_opt.models.sensor import Sensing

    with pytest.raises(ReconInputError, match=message):
        Sensing(**kwargs)  # type: ignore[arg-type]
