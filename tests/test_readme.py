"""The README stays true: its quick start runs and its Python example gives what it says."""

from __future__ import annotations

import doctest
import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from recon_opt.cli import main
from tests.paths import ROOT

README = ROOT / "README.md"


def _quickstart_commands() -> list[str]:
    text = README.read_text(encoding="utf-8")
    block = text.split("<!-- quickstart -->")[1].split("<!-- /quickstart -->")[0]
    return re.findall(r"```bash\n(.*?)\n```", block, flags=re.S)


def test_quickstart_has_two_commands() -> None:
    """Two commands: install and run the main job; run the tests."""
    install, tests = _quickstart_commands()
    assert "pip install" in install
    assert "recon-opt" in install
    assert "pytest" in tests


@pytest.mark.slow
def test_quickstart_main_job_runs(tmp_path: Path) -> None:
    """The main job of the first command runs, prints a summary and writes its figure."""
    install, _ = _quickstart_commands()
    job = install.split("&&")[-1].strip()
    argv = shlex.split(job)
    assert argv[0].endswith("recon-opt")
    proc = subprocess.run(
        [sys.executable, "-m", "recon_opt", *argv[1:]],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "outcome" in proc.stdout
    figure = argv[argv.index("--figure") + 1]
    assert (tmp_path / figure).read_bytes().startswith(b"\x89PNG")
    # the quick-start transcript in the README is this output, but for the seconds taken
    shown = _transcript(" ".join(argv[1:]))
    assert _untimed(proc.stdout) == _untimed(shown)


def _transcript(args: str) -> str:
    """The output the README shows for ``recon-opt <args>``."""
    text = README.read_text(encoding="utf-8")
    block = text.split(f"$ .venv/bin/recon-opt {args}\n", 1)[1]
    return block.split("```", 1)[0]


def _untimed(text: str) -> list[str]:
    """Lines with every number of seconds masked (they differ from run to run)."""
    return [re.sub(r"[0-9.]+ s\b", "<t> s", line).rstrip() for line in text.strip().splitlines()]


@pytest.mark.slow
def test_readme_python_example() -> None:
    """The README's Python session gives the output it shows."""
    text = README.read_text(encoding="utf-8")
    examples = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert examples
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for i, ex in enumerate(examples):
        test = parser.get_doctest(ex, {}, f"README[{i}]", str(README), 0)
        runner.run(test)
    assert runner.failures == 0


def _example_commands() -> list[str]:
    """The README's commands that fly over the repository's example files."""
    blocks = re.findall(r"```bash\n(.*?)\n```", README.read_text(encoding="utf-8"), re.S)
    return [c for c in blocks if "--zones examples/" in c]


@pytest.mark.slow
@pytest.mark.parametrize("command", _example_commands(), ids=["zones", "area"])
def test_readme_examples_on_the_globe(command: str, tmp_path: Path) -> None:
    """The README's missions among exclusion zones (in the default square and in an operating
    area) run from the repository and write their map page (and GeoJSON where asked)."""
    argv = shlex.split(command)[1:]
    argv = [str(ROOT / a) if a.startswith("examples/") else a for a in argv]
    argv = [str(tmp_path / a) if a.startswith("mission.") else a for a in argv]
    assert main(argv) == 0
    assert (tmp_path / "mission.html").stat().st_size > 0
    if (tmp_path / "mission.geojson").exists():
        doc = json.loads((tmp_path / "mission.geojson").read_text())
        assert any(f["properties"]["kind"] == "no_fly" for f in doc["features"])


def test_ci_runs_the_readme_test_command() -> None:
    """CI runs the README's second command as it is written there."""
    _, tests = _quickstart_commands()
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    assert ci.rstrip().splitlines()[-1] == tests.strip()
