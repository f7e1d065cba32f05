"""Features whose extra is not installed: one line naming the extra, before any work starts.

A missing module is simulated by ``sys.modules[name] = None`` (what an import of it then
refuses), so these run in the development environment, which has every extra.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from recon_opt.cli import main
from recon_opt.formats.extras import FEATURES, MissingExtraError, require
from recon_opt.mission.loop import Phase1Result, run_phase1
from recon_opt.report import figures, fleet_figures
from recon_opt.world.seabed import random_seabed

FIGURES = "figures need matplotlib: pip install 'recon-opt[plot]'"
DASK = "studies need dask.distributed: pip install 'recon-opt[studies]'"
PYARROW = "studies need pyarrow: pip install 'recon-opt[studies]'"


def _missing(monkeypatch: pytest.MonkeyPatch, *modules: str) -> None:
    for name in modules:
        monkeypatch.setitem(sys.modules, name, None)


COMMANDS = [
    ("mission figure", "mission --seed 1 --figure {d}/m.png", ("matplotlib",), FIGURES),
    ("mission frames", "mission --seed 1 --frames {d}/frames", ("matplotlib",), FIGURES),
    ("survey figure", "survey --figure {d}/s.png", ("matplotlib",), FIGURES),
    ("study without dask", "study {d}/s.toml --out {d}/out", ("dask.distributed",), DASK),
    ("study without pyarrow", "study {d}/s.toml --out {d}/out", ("pyarrow",), PYARROW),
    ("report without matplotlib", "study report {d}/study", ("matplotlib",), FIGURES),
    ("report without pyarrow", "study report {d}/study", ("pyarrow",), PYARROW),
    (
        "report without either",
        "study report {d}/study",
        ("pyarrow", "matplotlib"),
        "studies need pyarrow; figures need matplotlib: pip install 'recon-opt[studies,plot]'",
    ),
]
"""Each command that needs an extra: the modules taken away and the one line it prints."""


@pytest.mark.parametrize(
    ("argv", "modules", "line"), [c[1:] for c in COMMANDS], ids=[c[0] for c in COMMANDS]
)
def test_a_command_names_the_missing_extra(
    argv: str,
    modules: tuple[str, ...],
    line: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Exit 2 with one line on standard error, nothing on standard output, nothing written
    (the spec and the study folder, whose results are never read, are made here)."""
    (tmp_path / "s.toml").write_text("[[grid]]\nseed = [0]\nn = [8]\n")
    (tmp_path / "study" / "parts").mkdir(parents=True)
    args = [a.format(d=tmp_path) for a in argv.split()]
    before = sorted(tmp_path.rglob("*"))
    _missing(monkeypatch, *modules)
    assert main(args) == 2
    out, err = capsys.readouterr()
    assert err == f"recon-opt: error: {line}\n"
    assert out == ""
    assert sorted(tmp_path.rglob("*")) == before


NEVER: Any = None
"""An input a figure function never looks at: the extra is checked first."""

FIGURE_CALLS: list[tuple[str, Callable[[Phase1Result, Path], object]]] = [
    ("survey_figure", lambda r, d: figures.survey_figure(r)),
    ("mission_figure", lambda r, d: figures.mission_figure(NEVER, r.seabed, r.knowledge)),
    ("fleet_figure", lambda r, d: fleet_figures.fleet_figure(NEVER, r.seabed)),
    ("draw_seabed", lambda r, d: figures.draw_seabed(r.seabed)),
    ("draw_hypotheses", lambda r, d: figures.draw_hypotheses(r.hypotheses, 8, 2000.0)),
    ("save_figure", lambda r, d: figures.save_figure(NEVER, d / "f.png")),
    ("mission_frames", lambda r, d: figures.mission_frames(NEVER, r.seabed, d / "frames")),
    ("fleet_frames", lambda r, d: fleet_figures.fleet_frames(NEVER, r.seabed, d / "frames")),
]
"""Each figure function of the package, called on a small survey's results."""


@pytest.mark.parametrize("call", [c for _, c in FIGURE_CALLS], ids=[n for n, _ in FIGURE_CALLS])
def test_a_figure_function_names_the_missing_extra(
    call: Callable[[Phase1Result, Path], object], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """An ImportError (:class:`MissingExtraError`) whose message is the command line's line;
    no file or folder is written."""
    survey = run_phase1(random_seabed(8, 0.5, 1.0, 1))
    _missing(monkeypatch, "matplotlib")
    with pytest.raises(ImportError) as caught:
        call(survey, tmp_path)
    assert isinstance(caught.value, MissingExtraError)
    assert str(caught.value) == FIGURES
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("feature", sorted(FEATURES))
def test_every_feature_is_checked_by_its_modules(
    feature: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With its modules installed a feature passes; without any one of them it names that
    module and its extra."""
    require(feature)
    for module in FEATURES[feature].modules:
        with monkeypatch.context() as m:
            _missing(m, module)
            with pytest.raises(MissingExtraError) as caught:
                require(feature)
        assert str(caught.value) == (
            f"{feature} need {module}: pip install 'recon-opt[{FEATURES[feature].extra}]'"
        )


def test_a_missing_parent_package_counts_as_missing(monkeypatch: pytest.MonkeyPatch) -> None:
    """``dask.distributed`` is missing when ``dask`` itself is (and was never imported)."""
    for name in [m for m in sys.modules if m == "dask" or m.startswith("dask.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "dask", None)
    with pytest.raises(MissingExtraError) as caught:
        require("studies")
    assert str(caught.value) == DASK
