"""A study's spec: TOML tables whose lists of values span a grid of tasks.

``[grid]`` lists values for options of ``recon-opt mission`` by their long names
(``time_limit`` for ``--time-limit``; booleans such as ``barrier_check`` as ``true``/``false``);
the study is their cartesian product, one mission per point (``[[grid]]``, an array of such
tables, adds the products of each: a grid of planners beside one of baselines).  ``[solve]``
does the same for
``recon-opt solve``: ``files`` maps a set's name to a glob (or a list of globs) of benchmark
files, relative to the spec's folder, and the other keys are solve options.  ``[rounds]`` solves
the first round after the lawnmower of generated seabeds: survey options (``seed``, ``n``,
``flat``, ``corr``, ``side``, ``sonar_range``, ``anchor_spacing``, ``lam``, ``beta``) and solve
options (``planner_seed`` seeds the solver).  Every task is checked by the command line's own parser
and settings before anything runs: an unknown option or a bad value is an error that names the
spec's line.

Examples
--------
>>> import tempfile, pathlib
>>> spec = pathlib.Path(tempfile.mkdtemp()) / "s.toml"
>>> _ = spec.write_text("[grid]\\nseed = [0, 1]\\nplanner = ['greedy']\\nn = [8]\\n")
>>> [" ".join(t.argv) for t in read_spec(spec)]
['mission --seed 0 --planner greedy --n 8', 'mission --seed 1 --planner greedy --n 8']
"""

from __future__ import annotations

import glob
import hashlib
import itertools
import json
import re
import threading
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from recon_opt import __version__
from recon_opt.models import ReconInputError
from recon_opt.studies.argv import OUTPUT_OPTIONS, check_argv, mission_options

__all__ = ["SpecCheckStoppedError", "Task", "read_spec", "tasks_of"]


_SURVEY_OPTIONS = (
    "seed",
    "n",
    "flat",
    "corr",
    "side",
    "sonar_range",
    "anchor_spacing",
    "lam",
    "beta",
)
_SOLVE_OPTIONS = (
    "method",
    "backend",
    "time_limit",
    "iterations",
    "threads",
    "order_rows",
    "format",
    "objective",
)


@dataclass(frozen=True)
class Task:
    """One task of a study: a mission, a solve of a file, or a solve of a generated round."""

    kind: str
    """``mission``, ``solve`` or ``round``."""
    options: tuple[tuple[str, Any], ...]
    """The task's options in spec order (``file`` and ``set`` for a solve of a file)."""
    argv: tuple[str, ...]
    """The command line that runs it (for a round: the ``survey`` part, then ``--`` and the
    ``solve`` options)."""

    @property
    def key(self) -> str:
        """A hash of the kind, the options and the package version: the task's identity."""
        text = json.dumps([self.kind, list(self.options), __version__], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:20]


def _line_of(text: str, table: str, key: str, occurrence: int = 0) -> int:
    """The line of ``key = …`` inside the ``occurrence``-th ``[table]`` or ``[[table]]``
    (0 if not found)."""
    inside, seen = False, -1
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith("["):
            inside = stripped.strip("[]").strip() == table
            seen += inside
            inside = inside and seen == occurrence
        elif inside and re.match(rf"{re.escape(key)}\s*=", stripped):
            return number
    return 0


def _flag(name: str, value: Any) -> list[str]:
    """The command-line words for one option's value."""
    option = "--" + name.replace("_", "-")
    if isinstance(value, bool):
        return [option] if value else ["--no-" + name.replace("_", "-")]
    return [option, str(value)]


def _values(table: dict[str, Any], key: str) -> list[Any]:
    value = table[key]
    return value if isinstance(value, list) else [value]


class SpecCheckStoppedError(Exception):
    """The stop flag was set while the spec's tasks were being checked."""


def read_spec(path: str | Path, stop: threading.Event | None = None) -> list[Task]:
    """Every task of the spec at ``path``, checked (see the module docstring); a set ``stop``
    ends the check between two tasks with :class:`SpecCheckStoppedError`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
        doc = tomllib.loads(text)
    except FileNotFoundError:
        raise ReconInputError(f"study spec {str(p)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ReconInputError(f"study spec {str(p)!r} cannot be read: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ReconInputError(f"{p.name}: not valid TOML: {exc}") from None
    return tasks_of(doc, text, p.parent, p.name, stop)


def tasks_of(
    doc: dict[str, Any],
    text: str,
    base: Path,
    name: str = "spec",
    stop: threading.Event | None = None,
) -> list[Task]:
    """The tasks of a parsed spec (``text`` for line numbers, ``base`` for globs), checked
    until ``stop`` is set."""
    unknown = sorted(set(doc) - {"grid", "solve", "rounds"})
    if unknown:
        raise ReconInputError(
            f"{name}: unknown table [{unknown[0]}] (a spec has [grid], [solve] and [rounds])"
        )
    if not any(isinstance(doc.get(t), dict | list) and doc[t] for t in ("grid", "solve", "rounds")):
        raise ReconInputError(f"{name}: the spec has no tasks: give [grid], [solve] or [rounds]")
    tasks: list[Task] = []
    for section, make in (
        ("grid", _mission_tasks),
        ("solve", _solve_tasks),
        ("rounds", _round_tasks),
    ):
        tables = doc.get(section, [])
        for k, table in enumerate(tables if isinstance(tables, list) else [tables]):
            if not isinstance(table, dict):
                raise ReconInputError(f"{name}: [{section}] must be a table of options")
            tasks += make(table, _Where(text, section, k, name, base, stop))
    keys = [t.key for t in tasks]
    if len(set(keys)) != len(keys):
        raise ReconInputError(f"{name}: two tables give the same task; each task once")
    return tasks


@dataclass(frozen=True)
class _Where:
    """Which table of which spec: for line numbers in errors."""

    text: str
    section: str
    occurrence: int
    name: str
    base: Path
    stop: threading.Event | None = None

    def line(self, key: str) -> int:
        return _line_of(self.text, self.section, key, self.occurrence)

    def error(self, key: str, message: str) -> ReconInputError:
        return ReconInputError(f"{self.name} line {self.line(key)}: [{self.section}] {message}")


def _check(argv: list[str], where: _Where) -> None:
    """Parse and settle ``argv`` as the command line would, without running it (unless the
    stop flag is set)."""
    if where.stop is not None and where.stop.is_set():
        raise SpecCheckStoppedError
    check_argv(argv)


def _grid(
    table: dict[str, Any], allowed: set[str], argv_of: Any, where: _Where
) -> list[list[tuple[str, Any]]]:
    """Every combination of the table's values as (option, value) pairs, checked: first each
    value alone, beside the defaults of the other options or, for a value that needs another
    (``comms_loss`` needs ``vehicles``), beside their first values in the table (a bad one
    names its own line), then every combination (a bad one names the line of its table's
    first option)."""
    keys = list(table)
    for key in keys:
        if key in OUTPUT_OPTIONS or key not in allowed:
            raise where.error(key, f"has no option {key!r}")
        if _values(table, key) == []:
            raise where.error(key, f"{key} lists no value")
    firsts = [(k, _values(table, k)[0]) for k in keys]
    for key in keys:
        beside = [(k, v) for k, v in firsts if k != key]
        for value in _values(table, key):
            try:
                _check(argv_of([(key, value)]), where)
            except ReconInputError as exc:
                try:
                    _check(argv_of([*beside, (key, value)]), where)
                except ReconInputError:
                    raise where.error(key, f"{key} = {value!r}: {exc}") from None
    combos = [
        list(zip(keys, combo, strict=True))
        for combo in itertools.product(*(_values(table, k) for k in keys))
    ]
    for combo in combos:
        try:
            _check(argv_of(combo), where)
        except ReconInputError as exc:
            shown = ", ".join(f"{k} = {v!r}" for k, v in combo)
            raise where.error(keys[0], f"{shown}: {exc}") from None
    return combos


def _mission_tasks(table: dict[str, Any], where: _Where) -> list[Task]:
    def argv_of(combo: list[tuple[str, Any]]) -> list[str]:
        return ["mission", *(w for k, v in combo for w in _flag(k, v))]

    combos = _grid(table, mission_options(), argv_of, where)
    return [Task("mission", tuple(c), tuple(argv_of(c))) for c in combos]


def _solve_tasks(table: dict[str, Any], where: _Where) -> list[Task]:
    table = dict(table)
    files = table.pop("files", None)
    if not isinstance(files, dict) or not files:
        raise where.error(
            "files",
            'files must map set names to globs, e.g. files = {tsiligirides = "b/*/*.txt"}',
        )
    paths: dict[str, list[Path]] = {}
    for set_name, globs in files.items():
        patterns = globs if isinstance(globs, list) else [globs]
        found = {q for g in patterns for q in glob.glob(str(where.base / str(g)), recursive=True)}
        paths[set_name] = sorted(Path(q) for q in found)
        if not paths[set_name]:
            raise where.error("files", f"files {set_name!r} match no file")
    example = next(iter(paths.values()))[0]

    def argv_of(combo: list[tuple[str, Any]], path: Path = example) -> list[str]:
        return ["solve", str(path), *(w for k, v in combo for w in _flag(k, v))]

    combos = _grid(table, {*_SOLVE_OPTIONS, "seed"}, argv_of, where)
    return [
        Task("solve", (("set", s), ("file", str(path)), *combo), tuple(argv_of(combo, path)))
        for s, found in paths.items()
        for path in found
        for combo in combos
    ]


def _round_tasks(table: dict[str, Any], where: _Where) -> list[Task]:
    allowed = {*_SURVEY_OPTIONS, *_SOLVE_OPTIONS, "planner_seed"} - {"format"}

    def argv_of(combo: list[tuple[str, Any]]) -> list[str]:
        survey = [w for k, v in combo if k in _SURVEY_OPTIONS for w in _flag(k, v)]
        solve = [
            w
            for k, v in combo
            if k not in _SURVEY_OPTIONS
            for w in _flag("seed" if k == "planner_seed" else k, v)
        ]
        return ["round", *survey, "--", *solve]

    combos = _grid(table, allowed, argv_of, where)
    return [Task("round", (("set", "recon"), *c), tuple(argv_of(c))) for c in combos]
