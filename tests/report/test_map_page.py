"""The offline map page: its data checked against the mission, its HTML self-contained, and the
page loaded in a real headless Chromium (Debian's package) with no console message, every cell
drawn, and a screenshot showing the layers."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from recon_opt.cli import main
from recon_opt.fleet.flight import FleetConfig, run_fleet_mission
from recon_opt.formats.globe import Globe
from recon_opt.mission.general import run_general_mission
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.mission.summaries import final_knowledge
from recon_opt.models import MissionLog, Seabed
from recon_opt.models.classes import MinedSeabed
from recon_opt.models.fleet import FleetLog
from recon_opt.models.placement import Placement
from recon_opt.models.sensor import Sensing, Sensor
from recon_opt.report.fleet_figures import FRAME_STEPS
from recon_opt.report.map_page import map_page, page_data
from recon_opt.world.seabed import random_seabed
from recon_opt.world.terrain import random_mined_seabed

SVG_NAMESPACE = "http://www.w3.org/2000/svg"


@pytest.fixture(scope="module")
def seabed() -> Seabed:
    return random_seabed(12, 0.55, 2.0, 1)


@pytest.fixture(scope="module")
def mission(seabed: Seabed) -> MissionLog:
    return run_mission(seabed, MissionConfig(seed=1, time_limit=1.0))


@pytest.fixture(scope="module")
def fleet(seabed: Seabed) -> FleetLog:
    return run_fleet_mission(seabed, FleetConfig.identical(2), MissionConfig(time_limit=1.0))


@pytest.fixture(scope="module")
def general() -> tuple[MissionLog, MinedSeabed]:
    truth = random_mined_seabed(12, (0.5, 0.2, 0.1, 0.2), 2.0, 3, mine_density=(0, 0.02, 0.05, 0.2))
    sensing = Sensing(Sensor.default(), (0, 0.02, 0.05, 0.2))
    return run_general_mission(truth, sensing, MissionConfig(seed=3, planner="greedy")), truth


def _grid(letters: str, n: int) -> np.ndarray:
    return np.array(list(letters)).reshape(n, n)


def test_the_last_frame_is_what_the_mission_knew(mission: MissionLog, seabed: Seabed) -> None:
    """One frame per round, the last one's cells the mission's final knowledge, and the grid's
    nodes its cells' corners: node (0, 0) the north-west corner, node (n, n) the south-east."""
    globe = Globe.of(Placement(heading_deg=20.0))
    data = page_data(mission, seabed, globe)
    n = mission.n
    assert len(data["frames"]) == len({leg.round for leg in mission.legs})
    known = final_knowledge(mission, seabed)
    last = _grid(data["frames"][-1]["cells"], n)
    assert np.array_equal(last == "f", known.known_flat)
    assert np.array_equal(last == "c", known.known_complex)
    assert np.array_equal(last == "u", known.unknown_mask)
    assert len(data["nodes"]) == (n + 1) ** 2
    assert data["nodes"][0] == pytest.approx(globe.lonlat(0.0, mission.side_m), abs=1e-7)
    assert data["nodes"][-1] == pytest.approx(globe.lonlat(mission.side_m, 0.0), abs=1e-7)
    times = [f["t_s"] for f in data["frames"]]
    assert times == sorted(times)
    seen = [int((_grid(f["cells"], n) != "u").sum()) for f in data["frames"]]
    assert seen == sorted(seen), "what is known only grows"


def test_a_fleets_frames_are_its_steps_and_rendezvous(fleet: FleetLog, seabed: Seabed) -> None:
    data = page_data(fleet, seabed, Globe.of(Placement()))
    times = {f["t_s"] for f in data["frames"]}
    assert len(data["frames"]) >= FRAME_STEPS
    assert {round(s.time_s, 3) for s in fleet.surfacings} <= times
    assert data["frames"][-1]["t_s"] == pytest.approx(fleet.makespan_s, abs=1e-3)
    vehicles = {f["properties"].get("vehicle") for f in data["features"]} - {None}
    assert vehicles == {a.name for a in fleet.assets}


def test_the_general_worlds_last_frame_holds_its_verdicts(
    general: tuple[MissionLog, MinedSeabed],
) -> None:
    log, truth = general
    assert log.risk is not None
    data = page_data(log, truth, Globe.of(Placement()))
    for frame in data["frames"][:-1]:
        assert set(frame["cells"]) <= {"u", "s"}
    last = _grid(data["frames"][-1]["cells"], log.n)
    verdict = log.risk.knowledge
    assert np.array_equal(last == "f", verdict.known_flat)
    assert np.array_equal(last == "c", verdict.known_complex)


def test_the_page_is_self_contained(mission: MissionLog, seabed: Seabed) -> None:
    """Nothing is fetched: no link, no script or image source, no address but SVG's name; the
    mission's data is inside and reads back as the page data."""
    globe = Globe.of(Placement())
    page = map_page(mission, seabed, globe)
    assert not re.search(r"<link|<img|\bsrc\s*=|@import|url\(", page)
    assert set(re.findall(r"https?://[^\s\"')]+", page)) == {SVG_NAMESPACE}
    embedded = re.search(r"const MISSION = (\{.*?\});\n", page)
    assert embedded is not None
    data = json.loads(json.dumps(page_data(mission, seabed, globe)))
    assert json.loads(embedded.group(1)) == data


def _chromium() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        if os.environ.get("CI"):
            pytest.fail("CI installs Debian's chromium to test the map page (.ci/run)")
        pytest.skip("Debian's chromium is not installed (apt-get install chromium)")
    return found


def _headless(page: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    argv = [_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"]
    argv += ["--enable-logging=stderr", "--v=0", "--window-size=1200,900", *extra]
    return subprocess.run(
        [*argv, page.resolve().as_uri()], capture_output=True, text=True, timeout=120, check=True
    )


@pytest.mark.slow
def test_the_page_loads_in_chromium_and_shows_its_layers(tmp_path: Path) -> None:
    """From the command line, a 50 × 50 mission's page is under 5 MB, loads with no console
    message and no script error, draws every cell, and its screenshot holds the colours of
    flat and complex cells, the corridor and the legs."""
    from PIL import Image

    page = tmp_path / "mission.html"
    argv = ["mission", "--n", "50", "--seed", "1", "--time-limit", "2", "--html", str(page)]
    assert main(argv) == 0
    assert page.stat().st_size < 5_000_000
    dom = _headless(page, "--dump-dom")
    assert ":CONSOLE" not in dom.stderr
    body = re.search(r"<body([^>]*)>", dom.stdout)
    assert body is not None
    assert 'data-ready="1"' in body.group(1)
    assert "data-errors" not in body.group(1)
    assert 'data-cells="2500"' in body.group(1)
    shot = tmp_path / "shot.png"
    _headless(page, f"--screenshot={shot}")
    pixels = {tuple(p) for p in np.asarray(Image.open(shot).convert("RGB")).reshape(-1, 3)}
    for colour in ("#efe2bf", "#6e5f52", "#1f5fbf", "#e07b00"):
        rgb = tuple(int(colour[i : i + 2], 16) for i in (1, 3, 5))
        assert rgb in pixels, f"the screenshot shows no {colour}"


def test_html_from_the_command_line_keeps_an_existing_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    page = tmp_path / "m.html"
    argv = ["mission", "--n", "10", "--seed", "2", "--time-limit", "1", "--html", str(page)]
    assert main(argv) == 0
    assert f"html        written to {page}" in capsys.readouterr().out
    before = page.read_text()
    assert main(argv) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert page.read_text() == before
