"""The house stays in order: small solver functions and classes, a short front door, no import
cycle, and data models that import nothing else from the package."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "recon_opt"
SOLVER = [PACKAGE / "orienteering.py", *sorted((PACKAGE / "solver").glob("*.py"))]


def _defs(path: Path) -> list[tuple[str, str, int]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            kind = "class" if isinstance(node, ast.ClassDef) else "function"
            out.append((kind, node.name, node.end_lineno - node.lineno + 1))  # type: ignore[operator]
    return out


@pytest.mark.parametrize("path", SOLVER, ids=lambda p: p.name)
def test_solver_functions_and_classes_are_small(path: Path) -> None:
    """No function of the solver over 80 lines, no class over 300."""
    for kind, name, lines in _defs(path):
        limit = 300 if kind == "class" else 80
        assert lines <= limit, f"{path.name}: {kind} {name} has {lines} lines"


def test_the_front_door_is_short() -> None:
    """``solve`` is at most 60 lines, its docstring included."""
    lines = {name: n for _, name, n in _defs(PACKAGE / "orienteering.py")}
    assert lines["solve"] <= 60


def _imports() -> dict[str, set[str]]:
    """Each module of the package and the package modules it imports (at any depth of code)."""
    graph: dict[str, set[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        name = ".".join(rel.parts).removesuffix(".__init__")
        found: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                if node.module.startswith("recon_opt"):
                    found.add(node.module)
                    found.update(f"{node.module}.{a.name}" for a in node.names)
            elif isinstance(node, ast.Import):
                found.update(a.name for a in node.names if a.name.startswith("recon_opt"))
        graph[name] = found
    modules = set(graph)
    return {m: {d for d in deps if d in modules and d != m} for m, deps in graph.items()}


def test_no_import_cycle() -> None:
    """The module import graph is acyclic (a package's ``__init__`` re-exporting its modules
    counts as importing them)."""
    graph = _imports()
    state: dict[str, int] = {}

    def visit(m: str, trail: list[str]) -> None:
        state[m] = 1
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                pytest.fail("import cycle: " + " -> ".join([*trail, m, d]))
            if d not in state:
                visit(d, [*trail, m])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [])


def test_models_import_nothing_else_from_the_package() -> None:
    """``models/`` is pure data: it imports only from ``recon_opt.models``."""
    for m, deps in _imports().items():
        if m.startswith("recon_opt.models"):
            outside = {d for d in deps if not d.startswith("recon_opt.models")}
            assert not outside, f"{m} imports {outside}"


def test_the_solver_knows_nothing_of_the_mission() -> None:
    """Solvers never import the simulator (the data flows one way)."""
    simulator = ("recon_opt.mission", "recon_opt.vehicle", "recon_opt.survey", "recon_opt.commands")
    for m, deps in _imports().items():
        if m.startswith("recon_opt.solver") or m == "recon_opt.orienteering":
            assert not {d for d in deps if d.startswith(simulator)}, m
