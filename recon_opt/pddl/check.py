"""An independent checker of PDDL 2.1 temporal plans, for the subset the exporter writes.

It reads domain, problem and plan files and simulates the plan's happenings
with VAL's rules: each durative action has a start and an end happening;
its duration must match the duration constraint (read at its start) to less
than ``epsilon``, as VAL's ``-t epsilon`` asks;
``at start`` and ``at end`` conditions hold in the state before their
happening, ``over all`` conditions in every state while it runs; all
effects of a happening read the state before it (deletes before adds,
additive updates summed); two happenings that interfere (one touches what
the other reads or touches, additive updates of one fluent excepted) must
be more than ``epsilon / 10`` apart, as with ``Validate -t epsilon``; the
goal must hold at the end, and the metric is evaluated there.

Supported: types, predicates, numeric fluents, ``:durative-action`` with
``and``, ``not``, ``=``, comparisons, ``at start`` / ``over all`` /
``at end``, ``forall``, ``when``, ``increase`` / ``decrease`` / ``assign``,
and ``+ - * /``.  It shares no code with the solvers or the exporter beyond
reading files.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from recon_opt.formats.documents import read_text
from recon_opt.models import ReconInputError

__all__ = ["CheckResult", "PddlSyntaxError", "check_files", "check_texts"]


class PddlSyntaxError(ReconInputError):
    """A PDDL file that cannot be read; the message gives the file, line and column."""


class Tok:
    """A token with its place in the file."""

    __slots__ = ("col", "line", "text")

    def __init__(self, text: str, line: int, col: int) -> None:
        self.text, self.line, self.col = text, line, col


Node = Any  # a Tok or a list of Nodes


def parse_sexprs(text: str, source: str) -> list[Node]:
    """S-expressions of ``text``, tokens carrying line and column."""
    stack: list[list[Node]] = [[]]
    opened: list[Tok] = []
    token = re.compile(r"\(|\)|[^\s()]+")
    for ln, line in enumerate(text.lower().splitlines(), start=1):
        if ";" in line:
            line = line.split(";", 1)[0]
        pos = 0
        top = stack[-1]
        for word in token.findall(line):
            pos = line.find(word, pos)
            if word == "(":
                top = []
                stack.append(top)
                opened.append(Tok(word, ln, pos + 1))
            elif word == ")":
                if len(stack) == 1:
                    raise PddlSyntaxError(f"{source}:{ln}:{pos + 1}: unexpected ')'")
                done = stack.pop()
                opened.pop()
                top = stack[-1]
                top.append(done)
            else:
                top.append(Tok(word, ln, pos + 1))
            pos += len(word)
    if len(stack) > 1:
        t = opened[-1]
        raise PddlSyntaxError(f"{source}:{t.line}:{t.col}: '(' is never closed")
    return stack[0]


def _t(node: Node) -> str:
    return node.text if isinstance(node, Tok) else ""


def _where(node: Node, source: str) -> str:
    while isinstance(node, list) and node:
        node = node[0]
    return f"{source}:{node.line}:{node.col}" if isinstance(node, Tok) else source


def _typed(items: list[Node]) -> list[tuple[str, str]]:
    """``a b - t c`` → [(a, t), (b, t), (c, object)]."""
    out: list[tuple[str, str]] = []
    pending: list[str] = []
    it = iter(items)
    for node in it:
        name = _t(node)
        if name == "-":
            kind = _t(next(it))
            out.extend((p, kind) for p in pending)
            pending = []
        else:
            pending.append(name)
    out.extend((p, "object") for p in pending)
    return out


@dataclass
class Action:
    name: str
    params: list[tuple[str, str]]
    duration: Node
    condition: Node
    effect: Node


@dataclass
class Domain:
    name: str
    types: dict[str, str] = field(default_factory=dict)
    actions: dict[str, Action] = field(default_factory=dict)


def _sections(tree: list[Node], kind: str, source: str) -> tuple[str, list[Node]]:
    if len(tree) != 1 or not isinstance(tree[0], list) or _t(tree[0][0]) != "define":
        raise PddlSyntaxError(f"{_where(tree, source)}: expected one (define ...)")
    head = tree[0][1]
    if not isinstance(head, list) or _t(head[0]) != kind:
        raise PddlSyntaxError(f"{_where(head, source)}: expected ({kind} NAME)")
    return _t(head[1]), tree[0][2:]


def parse_domain(text: str, source: str = "domain") -> Domain:
    """The domain's types and durative actions."""
    name, secs = _sections(parse_sexprs(text, source), "domain", source)
    dom = Domain(name)
    for sec in secs:
        key = _t(sec[0])
        if key == ":types":
            dom.types.update(dict(_typed(sec[1:])))
        elif key == ":durative-action":
            fields = {_t(sec[i]): sec[i + 1] for i in range(2, len(sec) - 1, 2)}
            for need in (":parameters", ":duration", ":condition", ":effect"):
                if need not in fields:
                    raise PddlSyntaxError(
                        f"{_where(sec, source)}: action {_t(sec[1])} lacks {need}"
                    )
            dom.actions[_t(sec[1])] = Action(
                _t(sec[1]),
                _typed(fields[":parameters"]),
                fields[":duration"],
                fields[":condition"],
                fields[":effect"],
            )
        elif key == ":action":
            raise PddlSyntaxError(f"{_where(sec, source)}: instantaneous actions are not supported")
    return dom


@dataclass
class Problem:
    objects: dict[str, str]
    facts: set[tuple[str, ...]]
    fluents: dict[tuple[str, ...], float]
    goal: Node
    metric: tuple[str, Node] | None
    tils: list[tuple[float, tuple[str, ...], bool]] = field(default_factory=list)
    """Timed initial literals (PDDL 2.2): at a time, a fact becomes true (or false)."""


def parse_problem(text: str, source: str = "problem") -> Problem:
    """The problem's objects, initial state, goal and metric."""
    _, secs = _sections(parse_sexprs(text, source), "problem", source)
    prob = Problem({}, set(), {}, [], None)
    for sec in secs:
        key = _t(sec[0])
        if key == ":objects":
            prob.objects.update(dict(_typed(sec[1:])))
        elif key == ":init":
            for lit in sec[1:]:
                if _t(lit[0]) == "at" and len(lit) == 3 and isinstance(lit[2], list):
                    prob.tils.append(_til(lit, source))
                elif _t(lit[0]) == "=":
                    f = lit[1]
                    prob.fluents[tuple(_t(x) for x in f)] = _number(lit[2], source)
                else:
                    prob.facts.add(tuple(_t(x) for x in lit))
        elif key == ":goal":
            prob.goal = sec[1]
        elif key == ":metric":
            prob.metric = (_t(sec[1]), sec[2])
    return prob


def _til(lit: list[Node], source: str) -> tuple[float, tuple[str, ...], bool]:
    """``(at TIME FACT)`` or ``(at TIME (not FACT))``: when, the fact, and whether it holds."""
    time, fact = _number(lit[1], source), lit[2]
    positive = not (isinstance(fact, list) and fact and _t(fact[0]) == "not")
    atom = fact if positive else fact[1]
    if not isinstance(atom, list):
        raise PddlSyntaxError(f"{_where(lit[0], source)}: a timed literal needs a fact")
    return time, tuple(_t(x) for x in atom), positive


def _number(node: Node, source: str) -> float:
    try:
        return float(_t(node))
    except ValueError:
        raise PddlSyntaxError(
            f"{_where(node, source)}: expected a number, got {_t(node)!r}"
        ) from None


@dataclass(frozen=True)
class Step:
    time: float
    name: str
    args: tuple[str, ...]
    duration: float
    line: int


def parse_plan(text: str, source: str = "plan") -> list[Step]:
    """Plan lines ``TIME: (NAME ARGS...) [DURATION]``."""
    steps = []
    pattern = re.compile(r"^\s*([-+0-9.eE]+)\s*:\s*\(([^()]*)\)\s*\[\s*([-+0-9.eE]+)\s*\]\s*$")
    for ln, line in enumerate(text.splitlines(), start=1):
        body = line.split(";", 1)[0].strip()
        if not body:
            continue
        m = pattern.match(body)
        if not m:
            raise PddlSyntaxError(f"{source}:{ln}:1: expected 'TIME: (ACTION ARGS) [DURATION]'")
        words = m.group(2).lower().split()
        if not words:
            raise PddlSyntaxError(f"{source}:{ln}:1: empty action")
        steps.append(Step(float(m.group(1)), words[0], tuple(words[1:]), float(m.group(3)), ln))
    return steps


# ------------------------------------------------------------------ semantics
class _FailError(Exception):
    pass


@dataclass
class State:
    facts: set[tuple[str, ...]]
    fluents: dict[tuple[str, ...], float]


def _ground(node: Node, b: dict[str, str]) -> tuple[str, ...]:
    return tuple(b.get(_t(x), _t(x)) for x in node)


def _value(node: Node, b: dict[str, str], s: State, duration: float | None) -> float:
    if isinstance(node, Tok):
        if node.text == "?duration":
            if duration is None:
                raise _FailError("?duration used outside a duration")
            return duration
        try:
            return float(node.text)
        except ValueError:
            raise _FailError(f"{node.text!r} is not a number") from None
    op = _t(node[0])
    if op in ("+", "-", "*", "/"):
        vals = [_value(x, b, s, duration) for x in node[1:]]
        if op == "+":
            return sum(vals)
        if op == "-":
            return -vals[0] if len(vals) == 1 else vals[0] - sum(vals[1:])
        if op == "*":
            return math.prod(vals)
        if vals[1] == 0:
            raise _FailError("division by zero")
        return vals[0] / vals[1]
    key = _ground(node, b)
    if key not in s.fluents:
        raise _FailError(f"({' '.join(key)}) is undefined")
    return s.fluents[key]


def _holds(node: Node, b: dict[str, str], s: State) -> bool:
    op = _t(node[0]) if isinstance(node, list) and node else ""
    if op == "and":
        return all(_holds(x, b, s) for x in node[1:])
    if op == "or":
        return any(_holds(x, b, s) for x in node[1:])
    if op == "not":
        return not _holds(node[1], b, s)
    if op in ("=", "<", "<=", ">", ">=") and len(node) == 3:
        a, c = node[1], node[2]
        if (
            op == "="
            and isinstance(a, Tok)
            and isinstance(c, Tok)
            and not _isnum(a)
            and not _isnum(c)
        ):
            return b.get(a.text, a.text) == b.get(c.text, c.text)
        x, y = _value(a, b, s, None), _value(c, b, s, None)
        return {"=": x == y, "<": x < y, "<=": x <= y, ">": x > y, ">=": x >= y}[op]
    return _ground(node, b) in s.facts


def _isnum(tok: Tok) -> bool:
    return re.fullmatch(r"[-+]?[0-9.]+(e[-+]?[0-9]+)?", tok.text) is not None


@dataclass
class _Timed:
    """A condition or effect of one happening, with its binding."""

    when: str  # "start", "end" or "all"
    node: Node
    binding: dict[str, str]
    guards: list[tuple[Node, dict[str, str]]] = field(default_factory=list)


def _split_conditions(node: Node, b: dict[str, str]) -> Iterator[_Timed]:
    op = _t(node[0]) if node else ""
    if op == "and":
        for x in node[1:]:
            yield from _split_conditions(x, b)
    elif op == "at":
        yield _Timed(_t(node[1]), node[2], b)
    elif op == "over":
        yield _Timed("all", node[2], b)
    elif node:
        raise _FailError(f"condition {op!r} is not marked at start, over all or at end")


def _split_effects(
    node: Node,
    b: dict[str, str],
    objects: dict[str, str],
    types: dict[str, str],
    guards: list[tuple[Node, dict[str, str]]],
    when: str | None,
) -> Iterator[_Timed]:
    op = _t(node[0]) if node else ""
    if op == "and":
        for x in node[1:]:
            yield from _split_effects(x, b, objects, types, guards, when)
    elif op == "at" and _t(node[1]) in ("start", "end"):
        yield from _split_effects(node[2], b, objects, types, guards, _t(node[1]))
    elif op == "forall":
        variables = _typed(node[1])
        combos: list[dict[str, str]] = [dict(b)]
        for var, kind in variables:
            combos = [
                {**c, var: o} for c in combos for o in objects if _is_a(objects[o], kind, types)
            ]
        for c in combos:
            yield from _split_effects(node[2], c, objects, types, guards, when)
    elif op == "when":
        conds = list(_split_conditions(node[1], b))
        yield from _split_effects(
            node[2],
            b,
            objects,
            types,
            [*guards, *((c.node, c.binding) for c in conds)],
            when or (conds[0].when if conds else None),
        )
    elif node:
        if when is None:
            raise _FailError(f"effect {op!r} is not marked at start or at end")
        yield _Timed(when, node, b, list(guards))


def _is_a(kind: str, wanted: str, types: dict[str, str]) -> bool:
    seen = set()
    while kind not in seen:
        if kind == wanted or wanted == "object":
            return True
        seen.add(kind)
        kind = types.get(kind, "object")
    return False


@dataclass
class CheckResult:
    """The verdict: valid, or the first error (time, action, reason); and the final metric."""

    valid: bool
    metric: float | None = None
    error: str = ""
    time: float | None = None
    action: str = ""

    def summary(self) -> str:
        if self.valid:
            return f"Plan valid; metric {self.metric}"
        return f"Plan invalid at time {self.time} ({self.action}): {self.error}"


def _reads(node: Node, b: dict[str, str], out: set[tuple[str, ...]]) -> None:
    """Atoms and fluents a condition or expression reads (for the interference test)."""
    if isinstance(node, Tok) or not node:
        return
    op = _t(node[0])
    if op in ("and", "or", "not", "+", "-", "*", "/", "<", "<=", ">", ">="):
        for x in node[1:]:
            _reads(x, b, out)
    elif op == "=" and all(isinstance(x, Tok) for x in node[1:]):
        return
    elif op == "=":
        for x in node[1:]:
            _reads(x, b, out)
    else:
        out.add(_ground(node, b))


def _instant(t: float) -> float:
    """A happening's time to the nanosecond: the sum of a written start and duration may miss
    the written time of another happening by a rounding of the last bit (860.383 + 372.678 is
    1233.0610000000001), which VAL takes as the same time."""
    return round(t, 9)


def check_texts(
    domain: str,
    problem: str,
    plan: str,
    epsilon: float = 0.001,
    names: tuple[str, str, str] = ("domain", "problem", "plan"),
) -> CheckResult:
    """Check a plan given as texts; see :func:`check_files`.

    Input of any shape gives a verdict or a :class:`ReconInputError`: an expression whose
    form the checker cannot read is reported as malformed PDDL.
    """
    if not (math.isfinite(epsilon) and epsilon > 0):
        raise ReconInputError(f"epsilon must be a positive number, got {epsilon!r}")
    try:
        dom = parse_domain(domain, names[0])
        prob = parse_problem(problem, names[1])
        steps = parse_plan(plan, names[2])
        return _simulate(dom, prob, steps, epsilon)
    except (TypeError, IndexError, KeyError, AttributeError, ValueError, RecursionError) as exc:
        if isinstance(exc, ReconInputError):
            raise
        raise ReconInputError(
            f"{names[0]}, {names[1]}, {names[2]}: malformed PDDL: an expression does not have "
            f"the form it needs ({type(exc).__name__}: {exc})"
        ) from None


_Grounded = tuple[str, dict[str, str], Action, list[_Timed], list[_Timed]]
"""A step of the plan grounded: its label, binding, action, conditions and effects."""
_Happening = tuple[float, int, str]
"""A happening: its time, the index of its step (a timed literal's ``−1 − k``), and ``start``,
``end`` or ``til``."""
_Atoms = set[tuple[str, ...]]
_Touch = tuple[_Atoms, _Atoms, _Atoms]
"""What a happening reads, writes and updates additively."""


def _simulate(dom: Domain, prob: Problem, steps: list[Step], epsilon: float) -> CheckResult:
    """The plan's happenings simulated with VAL's rules (the module docstring)."""
    grounded = _ground_steps(dom, prob, steps)
    if isinstance(grounded, CheckResult):
        return grounded
    haps = _happenings(steps, prob)

    def name(i: int) -> str:
        if i >= 0:
            return grounded[i][0]
        _, fact, positive = prob.tils[-1 - i]
        shown = f"({' '.join(fact)})"
        return f"the timed literal {shown if positive else f'(not {shown})'}"

    clash = _interference(haps, _touches(grounded, prob), epsilon, name)
    if clash is not None:
        return clash
    state = State(set(prob.facts), dict(prob.fluents))
    active: set[int] = set()
    for t, i, when in haps:
        if when == "til":
            _, fact, positive = prob.tils[-1 - i]
            (state.facts.add if positive else state.facts.discard)(fact)
            broken = _broken(grounded, active, state)
            if broken is not None:
                return CheckResult(False, None, broken[1], t, broken[0])
            continue
        try:
            _happen(grounded[i], steps[i].duration, when, state, epsilon)
            if when == "start":
                active.add(i)
            else:
                active.discard(i)
            broken = _broken(grounded, active, state)
            if broken is not None:
                raise _FailError(broken[1])
        except _FailError as exc:
            return CheckResult(False, None, str(exc), t, grounded[i][0])
    return _final(prob, state)


def _ground_steps(dom: Domain, prob: Problem, steps: list[Step]) -> list[_Grounded] | CheckResult:
    """Each step of the plan grounded, or the verdict on the first that cannot be."""
    grounded = []
    for st in steps:
        act = dom.actions.get(st.name)
        label = f"({st.name} {' '.join(st.args)})".replace(" )", ")")
        if act is None:
            return CheckResult(False, None, f"unknown action {st.name!r}", st.time, label)
        if len(st.args) != len(act.params):
            return CheckResult(
                False,
                None,
                f"{len(st.args)} arguments for {len(act.params)} parameters",
                st.time,
                label,
            )
        for arg, (_, kind) in zip(st.args, act.params, strict=True):
            if arg not in prob.objects:
                return CheckResult(False, None, f"unknown object {arg!r}", st.time, label)
            if not _is_a(prob.objects[arg], kind, dom.types):
                return CheckResult(False, None, f"{arg} is not a {kind}", st.time, label)
        if st.duration <= 0 or st.time < 0:
            return CheckResult(False, None, "times must be >= 0 and durations > 0", st.time, label)
        b = {p: a for (p, _), a in zip(act.params, st.args, strict=True)}
        try:
            conds = list(_split_conditions(act.condition, b))
            effects = list(_split_effects(act.effect, b, prob.objects, dom.types, [], None))
        except _FailError as exc:
            return CheckResult(False, None, str(exc), st.time, label)
        grounded.append((label, b, act, conds, effects))
    return grounded


def _happenings(steps: list[Step], prob: Problem) -> list[_Happening]:
    """Every step's start and end and every timed literal, in the order they happen: by
    time, and at one time the timed literals, then the ends, then the starts."""
    haps: list[_Happening] = []
    for i, st in enumerate(steps):
        haps.append((_instant(st.time), i, "start"))
        haps.append((_instant(st.time + st.duration), i, "end"))
    for k, (time, _, _) in enumerate(prob.tils):
        haps.append((_instant(time), -1 - k, "til"))
    order = {"til": -1, "end": 0, "start": 1}
    haps.sort(key=lambda h: (h[0], order[h[2]], h[1]))
    return haps


def _touches(grounded: list[_Grounded], prob: Problem) -> dict[tuple[int, str], _Touch]:
    """What each happening reads, writes and updates additively, by step and ``when``."""
    touch: dict[tuple[int, str], _Touch] = {}
    for i, (_, b, act, conds, effects) in enumerate(grounded):
        for when in ("start", "end"):
            touch[(i, when)] = _touch(when, b, act, conds, effects)
    for k, (_, fact, _) in enumerate(prob.tils):
        touch[(-1 - k, "til")] = (set(), {fact}, set())
    return touch


def _touch(
    when: str, b: dict[str, str], act: Action, conds: list[_Timed], effects: list[_Timed]
) -> _Touch:
    """What the ``when`` happening of a grounded step reads, writes and updates additively."""
    reads: _Atoms = set()
    writes: _Atoms = set()
    additive: _Atoms = set()
    # as VAL's ownership: a happening reads its own conditions (and a start its
    # duration); over all conditions hold on the open interval, checked in the states
    for c in conds:
        if c.when == when:
            _reads(c.node, c.binding, reads)
    if when == "start" and len(act.duration) == 3:
        _reads(act.duration[2], b, reads)
    for e in effects:
        if e.when != when:
            continue
        for g, gb in e.guards:
            _reads(g, gb, reads)
        op = _t(e.node[0])
        if op in ("increase", "decrease"):
            additive.add(_ground(e.node[1], e.binding))
            _reads(e.node[2], e.binding, reads)
        elif op in ("assign", "scale-up", "scale-down"):
            writes.add(_ground(e.node[1], e.binding))
            _reads(e.node[2], e.binding, reads)
        elif op == "not":
            writes.add(_ground(e.node[1], e.binding))
        else:
            writes.add(_ground(e.node, e.binding))
    return reads, writes, additive


def _interference(
    haps: list[_Happening],
    touch: dict[tuple[int, str], _Touch],
    epsilon: float,
    name: Callable[[int], str],
) -> CheckResult | None:
    """The verdict on the first two happenings of different steps that interfere less than
    ``epsilon / 10`` apart, or None."""
    gap = epsilon / 10
    for x in range(len(haps)):
        for y in range(x + 1, len(haps)):
            tx, ix, wx = haps[x]
            ty, iy, wy = haps[y]
            if ty - tx > gap + 1e-9:
                break
            if ix == iy:
                continue
            rx, wrx, ax = touch[(ix, wx)]
            ry, wry, ay = touch[(iy, wy)]
            if (wrx & (ry | wry | ay)) or (wry & (rx | ax)) or (ax & ry) or (ay & rx):
                return CheckResult(
                    False,
                    None,
                    f"interferes with {name(iy)} "
                    f"{abs(ty - tx):.6g} apart (they must be more than {gap:g} apart)",
                    tx,
                    name(ix),
                )
    return None


def _happen(step: _Grounded, duration: float, when: str, state: State, epsilon: float) -> None:
    """The ``when`` happening of a grounded step of ``duration``: its conditions checked
    in ``state`` (and at a start its duration), then its effects applied to it."""
    _, b, act, conds, effects = step
    for c in conds:
        if c.when == when and not _holds(c.node, c.binding, state):
            raise _FailError(f"at {when} condition {_show(c.node, c.binding)} is false")
        if c.when == "all" and not _holds(c.node, c.binding, state):
            raise _FailError(f"over all condition {_show(c.node, c.binding)} is false")
    if when == "start":
        if _t(act.duration[0]) != "=" or _t(act.duration[1]) != "?duration":
            raise _FailError("only (= ?duration EXPR) durations are supported")
        want = _value(act.duration[2], b, state, None)
        if not abs(want - duration) < epsilon:  # VAL: |d - want| < -t
            raise _FailError(
                f"duration {duration} differs from {want} by "
                f"{abs(want - duration):.6g}, not less than the tolerance {epsilon:g}"
            )
    _apply(effects, when, state, duration)


def _apply(effects: list[_Timed], when: str, state: State, duration: float) -> None:
    """The ``when`` effects whose guards hold, all read in the state before them: deletes,
    then adds, assignments, then additive updates summed."""
    adds, dels = set(), set()
    updates: dict[tuple[str, ...], float] = {}
    assigns: dict[tuple[str, ...], float] = {}
    for e in effects:
        if e.when != when or not all(_holds(g, gb, state) for g, gb in e.guards):
            continue
        op = _t(e.node[0])
        if op in ("increase", "decrease"):
            key = _ground(e.node[1], e.binding)
            if key not in state.fluents:
                raise _FailError(f"({' '.join(key)}) is undefined")
            delta = _value(e.node[2], e.binding, state, duration)
            updates[key] = updates.get(key, 0.0) + (delta if op == "increase" else -delta)
        elif op == "assign":
            key = _ground(e.node[1], e.binding)
            if key in assigns:
                raise _FailError(f"({' '.join(key)}) is assigned twice at once")
            assigns[key] = _value(e.node[2], e.binding, state, duration)
        elif op == "not":
            dels.add(_ground(e.node[1], e.binding))
        else:
            adds.add(_ground(e.node, e.binding))
    if set(updates) & set(assigns):
        raise _FailError("a fluent is both assigned and increased at once")
    state.facts -= dels
    state.facts |= adds
    state.fluents.update(assigns)
    for key, delta in updates.items():
        state.fluents[key] += delta


def _final(prob: Problem, state: State) -> CheckResult:
    """The verdict at the end of the plan: the goal reached, and the metric."""
    try:
        if prob.goal and not _holds(prob.goal, {}, state):
            return CheckResult(False, None, "the goal is not reached", None, "")
        metric = None
        if prob.metric is not None:
            metric = _value(prob.metric[1], {}, state, None)
    except _FailError as exc:
        return CheckResult(False, None, str(exc), None, "")
    return CheckResult(True, metric)


def _broken(grounded: list[_Grounded], active: set[int], state: State) -> tuple[str, str] | None:
    """The first running action whose over-all condition is false, and which condition."""
    for j in sorted(active):
        for c in grounded[j][3]:
            if c.when == "all" and not _holds(c.node, c.binding, state):
                return grounded[j][0], f"over all condition {_show(c.node, c.binding)} is false"
    return None


def _show(node: Node, b: dict[str, str]) -> str:
    if isinstance(node, Tok):
        return b.get(node.text, node.text)
    return "(" + " ".join(_show(x, b) for x in node) + ")"


def check_files(
    domain: str | Path, problem: str | Path, plan: str | Path, epsilon: float = 0.001
) -> CheckResult:
    """Check the plan file against the domain and problem files.

    Examples
    --------
    See ``recon-opt check DOMAIN PROBLEM PLAN``.
    """
    texts = [read_text(p) for p in (domain, problem, plan)]
    return check_texts(
        texts[0], texts[1], texts[2], epsilon, (str(domain), str(problem), str(plan))
    )
