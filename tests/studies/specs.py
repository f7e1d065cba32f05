"""The small study spec the studies' tests run, and a helper that writes a spec to a file."""

from __future__ import annotations

from pathlib import Path

from tests.paths import DATA

TSILIGIRIDES = DATA / "orienteering" / "tsiligirides"

TINY = f"""
[[grid]]
seed = [0, 1, 2, 3]
n = [8]
planner = ["greedy"]

[[grid]]
seed = [0]
n = [8]
baseline = ["full"]

[solve]
files = {{tsil = "{TSILIGIRIDES}/set2/*_budget_[12]5.txt"}}
method = ["heuristic"]
iterations = [20]
time_limit = [30]
"""


def spec(tmp_path: Path, text: str = TINY, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p
