"""Study specs: checked before anything runs, spanning their grids; the committed studies read."""

from __future__ import annotations

from pathlib import Path

import pytest

from recon_opt.models import ReconInputError
from recon_opt.studies.spec import read_spec
from tests.paths import ROOT
from tests.studies.specs import spec

BAD = [
    ("[grid]\nseed = [0]\ncolour = ['red']\n", "s.toml line 3: [grid] has no option 'colour'"),
    ("[grid]\nseed = [0]\nflat = [0.5, 1.5]\n", "s.toml line 3: [grid] flat = 1.5"),
    ("[grid]\nseed = [-1]\n", "s.toml line 2: [grid] seed = -1"),
    ("[grid]\nplanner = ['astar']\n", "line 2: [grid] planner = 'astar': argument --planner"),
    ("[grid]\nlog = ['x.json']\n", "line 2: [grid] has no option 'log'"),
    ("[grid]\nplanner = ['greedy']\nbaseline = ['full']\n", "line 2: [grid] planner = 'greedy'"),
    ("[grid]\nseed = []\n", "[grid] seed lists no value"),
    (
        "[grid]\nvehicles = [1]\ncomms_loss = [0.3]\n",
        "line 3: [grid] comms_loss = 0.3: --comms-loss needs a fleet",
    ),
    ("[grid]\nvehicles = [2]\ncomms_loss = [2.0]\n", "line 3: [grid] comms_loss = 2.0"),
    ("[solve]\nfiles = {x = 'none/*.txt'}\nmethod = ['auto']\n", "files 'x' match no file"),
    ("[solve]\nmethod = ['auto']\n", "files must map set names to globs"),
    ("[rounds]\nseed = [0]\ntime_limit = [0]\n", "line 3: [rounds] time_limit = 0"),
    ("[rounds]\nseed = [0]\nanchor_spacing = [0]\n", "line 3: [rounds] anchor_spacing = 0"),
    ("[study]\nx = 1\n", "unknown table [study]"),
    ("", "the spec has no tasks"),
    ("[grid\nseed = 1", "not valid TOML"),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_bad_specs_are_refused_before_anything_runs(
    tmp_path: Path, text: str, message: str
) -> None:
    """An unknown option, a bad value, a bad table or bad TOML: an error naming the line."""
    with pytest.raises(ReconInputError) as info:
        read_spec(spec(tmp_path, text))
    assert message in str(info.value)


def test_a_spec_spans_its_grids(tmp_path: Path) -> None:
    """Each table's cartesian product: 4 greedy missions, 1 baseline, 2 files × 1 method."""
    tasks = read_spec(spec(tmp_path))
    assert [t.kind for t in tasks].count("mission") == 5
    assert [t.kind for t in tasks].count("solve") == 2
    assert len({t.key for t in tasks}) == 7


@pytest.mark.parametrize(
    ("spec", "n_tasks"),
    [
        pytest.param("mission_study", 2970, marks=pytest.mark.slow),
        ("fleet_study", 1890),
        pytest.param("shorter_missions", 6840, marks=pytest.mark.slow),
        ("mf_missions", 540),
    ],
)
def test_the_committed_studies_read(spec: str, n_tasks: int) -> None:
    """Every study kept in experiments/ is a valid spec of distinct missions."""
    path = ROOT / "experiments" / "studies" / f"{spec}.toml"
    tasks = read_spec(path)
    assert len(tasks) == len({t.options for t in tasks}) == n_tasks
