"""The house stays in order: small functions and classes everywhere, a short front door, rooms
that import one way (the command line at the top, pure data at the bottom) and no cycle between
modules or between rooms."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

import recon_opt
from tests.paths import ROOT

PACKAGE = ROOT / "recon_opt"
MODULES = sorted(PACKAGE.rglob("*.py"))

LAYERS: tuple[frozenset[str], ...] = (
    frozenset({"models"}),
    frozenset({"world", "solver"}),
    frozenset({"formats"}),
    frozenset({"mission"}),
    frozenset({"fleet"}),
    frozenset({"pddl"}),
    frozenset({"report"}),
    frozenset({"options"}),
    frozenset({"studies"}),
    frozenset({"cli"}),
)
"""The rooms, lowest first: a room imports only from its own layer and the layers below."""
SIDE_BY_SIDE = {"world": "solver", "solver": "world"}
"""Rooms of one layer that never import each other: the solver knows nothing of seabeds."""


def _defs(path: Path) -> list[tuple[str, str, int]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            kind = "class" if isinstance(node, ast.ClassDef) else "function"
            out.append((kind, node.name, node.end_lineno - node.lineno + 1))  # type: ignore[operator]
    return out


def _name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    return ".".join(rel.parts).removesuffix(".__init__")


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_functions_and_classes_are_small(path: Path) -> None:
    """No function of the package over 80 lines, no class over 300."""
    for kind, name, lines in _defs(path):
        limit = 300 if kind == "class" else 80
        assert lines <= limit, f"{path.name}: {kind} {name} has {lines} lines"


def test_the_front_door_is_short() -> None:
    """``solve`` is at most 60 lines, its docstring included."""
    lines = {name: n for _, name, n in _defs(PACKAGE / "solver" / "orienteering.py")}
    assert lines["solve"] <= 60


def _imported(tree: ast.AST, modules: set[str]) -> set[str]:
    """The package modules a tree imports, at any depth of code but a type checker's block:
    ``from P import m`` of a submodule ``m`` imports ``P.m``; of any other name, ``P``."""
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            node.body = []
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for a in node.names:
                sub = f"{node.module}.{a.name}"
                found.add(sub if sub in modules else node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
    return found & modules


def _imports() -> dict[str, set[str]]:
    """Each module of the package and the package modules it imports."""
    modules = {_name(p) for p in MODULES}
    graph = {
        _name(p): _imported(ast.parse(p.read_text(encoding="utf-8")), modules) for p in MODULES
    }
    return {m: deps - {m} for m, deps in graph.items()}


def _acyclic(graph: dict[str, set[str]], what: str) -> None:
    state: dict[str, int] = {}

    def visit(m: str, trail: list[str]) -> None:
        state[m] = 1
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                pytest.fail(f"{what} cycle: " + " -> ".join([*trail, m, d]))
            if d not in state:
                visit(d, [*trail, m])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [])


def test_no_import_cycle_between_modules() -> None:
    """The module import graph is acyclic (a package's ``__init__`` re-exporting its modules
    counts as importing them)."""
    _acyclic(_imports(), "import")


def _room(module: str) -> str | None:
    """The room of a module: the folder under ``recon_opt`` (None for the package's face)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] != "__main__" else None


def test_no_import_cycle_between_rooms() -> None:
    """Rooms import each other without a cycle."""
    rooms: dict[str, set[str]] = {}
    for m, deps in _imports().items():
        room = _room(m)
        if room is not None:
            targets = {_room(d) for d in deps} - {room, None}
            rooms.setdefault(room, set()).update(t for t in targets if t is not None)
    _acyclic(rooms, "room")


def test_every_module_lives_in_a_room() -> None:
    """Only the face, its ``__main__`` and the rooms' modules lie in the package."""
    known = set().union(*LAYERS)
    for m in _imports():
        room = _room(m)
        assert room is None or room in known, f"{m} is in no room"


def test_rooms_import_one_way() -> None:
    """A room imports only from its own layer and those below it: the command line → studies
    → options → report → PDDL → fleet → mission → formats → world and solver → models; the
    package's face (``recon_opt``) only for its version."""
    layer = {room: k for k, rooms in enumerate(LAYERS) for room in rooms}
    for m, deps in _imports().items():
        room = _room(m)
        if room not in layer:
            continue
        for d in deps:
            target = _room(d)
            if target is None or target == room:
                continue
            assert layer[target] <= layer[room], f"{m} imports {d}, a room above it"
            assert SIDE_BY_SIDE.get(room) != target, f"{m} imports {d}, a room beside it"


def test_models_import_nothing_else_from_the_package() -> None:
    """``models/`` is pure data: it imports only from ``recon_opt.models``."""
    for m, deps in _imports().items():
        if m.startswith("recon_opt.models"):
            outside = {d for d in deps if not d.startswith("recon_opt.models")}
            assert not outside, f"{m} imports {outside}"


def test_the_face_names_the_public_api() -> None:
    """Every name of ``recon_opt.__all__`` imports, has a docstring, and is the object of its
    home module; the face imports nothing heavy until a name is asked for."""
    for name in recon_opt.__all__:
        value = getattr(recon_opt, name)
        if name != "__version__" and not isinstance(value, tuple):
            assert value.__doc__, f"recon_opt.{name} has no docstring"
    for name, home in recon_opt._HOMES.items():
        assert getattr(importlib.import_module(home), name) is getattr(recon_opt, name)
    assert set(recon_opt.__all__) == {"__version__", *recon_opt._HOMES}
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        _ = recon_opt.nothing  # type: ignore[attr-defined]
