"""The command line keeps what users wrote, repeats missions from their logs, and reports what
it did truthfully."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.cli import main
from recon_opt.formats.documents import read_seabed
from recon_opt.world.seabed import random_seabed


def test_frames_never_overwrite_a_users_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A user's own mission.gif or round_000.png in the frames folder stops the command before
    it flies; files recon-opt wrote there are refreshed; --force overwrites."""
    frames = tmp_path / "frames"
    frames.mkdir()
    argv = ["mission", "--n", "8", "--planner", "greedy", "--frames", str(frames)]
    for name in ("mission.gif", "round_000.png"):
        user = frames / name
        user.write_bytes(b"GIF89a a user's own file")
        assert main(argv) == 2
        assert "was not written by recon-opt" in capsys.readouterr().err
        assert user.read_bytes() == b"GIF89a a user's own file"
        user.unlink()
    assert main(argv) == 0
    assert (frames / "mission.gif").read_bytes().startswith(b"GIF8")
    assert main(argv) == 0  # its own files are refreshed
    (frames / "mission.gif").write_bytes(b"mine")
    assert main([*argv, "--force"]) == 0
    assert (frames / "mission.gif").read_bytes().startswith(b"GIF8")


@pytest.mark.slow
def test_figure_without_suffix_is_a_png_and_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--figure sfig2` writes sfig2.png and says so; .svg and .pdf are written too."""
    assert main(["survey", "--n", "8", "--figure", str(tmp_path / "sfig2")]) == 0
    out = capsys.readouterr().out
    assert f"written to {tmp_path / 'sfig2.png'}" in out
    assert (tmp_path / "sfig2.png").read_bytes().startswith(b"\x89PNG")
    for suffix, magic in ((".svg", b"<?xml"), (".pdf", b"%PDF")):
        target = tmp_path / f"s{suffix}"
        assert main(["survey", "--n", "8", "--figure", str(target)]) == 0
        assert target.read_bytes().startswith(magic)
        assert main(["survey", "--n", "8", "--figure", str(target)]) == 0  # own: refreshed


def test_log_to_standard_output(capsys: pytest.CaptureFixture[str]) -> None:
    """`--log -` prints the log as strict JSON instead of writing a file named '-'."""
    assert main(["mission", "--n", "8", "--planner", "greedy", "--log", "-"]) == 0
    out = capsys.readouterr().out
    doc = json.loads(out[out.index('{"schema": "recon_opt.mission"') :])
    assert doc["schema"] == "recon_opt.mission"
    assert not Path("-").exists()


@pytest.mark.parametrize(
    "extra",
    [
        ["--planner", "greedy"],
        ["--baseline", "seebyte"],
        ["--planner", "heuristic", "--iterations", "30", "--time-limit", "60"],
    ],
    ids=["greedy", "baseline", "heuristic-iterations"],
)
def test_replay_flies_the_same_mission(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str]
) -> None:
    """A mission log holds seed, configuration, seabed and version; `--replay` flies the same
    mission again: same outcome, distance and corridor (exit 0)."""
    log = tmp_path / "m.json"
    argv = ["mission", "--n", "10", "--seed", "4", "--flat", "0.55", *extra, "--log", str(log)]
    assert main(argv) == 0
    doc = json.loads(log.read_text())
    replay = doc["replay"]
    assert replay["recon_opt_version"]
    assert replay["seabed_source"]["seed"] == 4
    assert replay["seabed"]["rows"] == random_seabed(10, 0.55, 2.0, 4).to_ascii().splitlines()
    capsys.readouterr()
    assert main(["mission", "--replay", str(log), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["replay_matches"] is True
    assert again["distance_m"] == doc["distance_m"]
    assert again["corridor"] == doc["corridor"]


def test_replay_refuses_other_settings_and_reports_a_difference(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """With --replay the flight is the log's: other flight options are refused; a log whose
    recorded distance is not what the mission flies gives exit 1 and says so."""
    log = tmp_path / "m.json"
    assert main(["mission", "--n", "8", "--planner", "greedy", "--log", str(log)]) == 0
    assert main(["mission", "--replay", str(log), "--seed", "3"]) == 2
    assert "--seed cannot be given" in capsys.readouterr().err
    doc = json.loads(log.read_text())
    doc["distance_m"] += 100.0
    log.write_text(json.dumps(doc))
    assert main(["mission", "--replay", str(log)]) == 1
    assert "differs: distance" in capsys.readouterr().out


def test_save_map_round_trip(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`survey --save-map` and `mission --save-map` write the seabed as an ASCII map that
    `--map` reads back as the same seabed."""
    for command in ("survey", "mission"):
        target = tmp_path / f"{command}.txt"
        argv = [command, "--n", "9", "--seed", "6", "--save-map", str(target)]
        assert main([*argv, *(["--planner", "greedy"] if command == "mission" else [])]) == 0
        assert read_seabed(target) == random_seabed(9, 0.5, 2.0, 6)
    capsys.readouterr()
    assert main(["mission", "--map", str(tmp_path / "survey.txt"), "--planner", "greedy"]) == 0


def test_the_shortest_known_corridor_is_reported(capsys: pytest.CaptureFixture[str]) -> None:
    """On an all-flat seabed the mission confirms a corridor along its surveyed cells and
    reports beside it the straight row of 1.9 km through cells known flat; with ``--log -``
    standard output is the log alone and the summary is on standard error."""
    assert main(["mission", "--flat", "1", "--log", "-"]) == 0
    out, err = capsys.readouterr()
    assert "shortest    1.90 km through cells known flat" in err
    doc = json.loads(out)
    assert doc["outcome"] == "corridor"
    assert doc["known_corridor_length_m"] == pytest.approx(1900.0)
    assert len(doc["known_corridor"]) == 2  # one straight leg


def test_barrier_check_is_the_default(capsys: pytest.CaptureFixture[str]) -> None:
    """The default mission checks barriers (method auto+barrier); --no-barrier-check flies the
    paper's literal loop."""
    base = ["mission", "--n", "10", "--seed", "0", "--planner", "greedy", "--json"]
    assert main(base) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "greedy+barrier"
    assert main([*base, "--no-barrier-check"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "greedy"


def test_summary_is_truthful(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An endurance outcome has no ratio to the oracle; a baseline's wall time is not 0.0 s;
    the time spent on figures is printed."""
    assert main(["mission", "--endurance", "9000", "--planner", "greedy"]) == 0
    out = capsys.readouterr().out
    assert "outcome     endurance" in out
    assert "× the oracle" not in out
    assert main(["mission", "--baseline", "full"]) == 0
    assert "wall time 0.00 s" not in capsys.readouterr().out
    fig = tmp_path / "m.png"
    assert main(["mission", "--n", "8", "--planner", "greedy", "--figure", str(fig)]) == 0
    assert "s with the figures" in capsys.readouterr().out


def test_infeasible_solve_prints_strict_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An infeasible `solve --json` writes null for the objective, never -Infinity."""
    f = tmp_path / "far.txt"
    f.write_text("1\t1\n0\t0\t0\n5\t0\t0\n1\t0\t3\n")
    assert main(["solve", str(f), "--json"]) == 1
    out = capsys.readouterr().out
    doc = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-strict JSON {c}"))
    assert doc["status"] == "INFEASIBLE"
    assert doc["objective"] is None
