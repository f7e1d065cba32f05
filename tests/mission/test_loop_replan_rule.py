"""The replanning rule: after a waypoint is found flat, the next plan is flown only
when it is better than the rest of the abandoned plan; else the rest is flown on."""

from __future__ import annotations

import itertools

import pytest

from recon_opt.cli import main
from recon_opt.mission.audit import audit
from recon_opt.mission.loop import MissionConfig, run_mission
from recon_opt.mission.proofs import FIXED_BARRIER_RULES
from recon_opt.models import ReconInputError
from recon_opt.world.corridors import flat_corridor_exists
from recon_opt.world.seabed import random_seabed
from tests.marks import fast_first

KEPT = "flew on the rest of the last plan"


def test_always_is_the_default() -> None:
    assert MissionConfig().replan == "always"


@pytest.mark.parametrize("seed", fast_first([1, 5], 1))
def test_better_flies_on_the_rest_of_the_plan_it_keeps(seed: int) -> None:
    """Under ``better`` some rounds fly on the rest of the abandoned plan: their plan is the
    previous plan's waypoints after the one found flat, in order (those still of interest),
    worth at least the new plan's value less the round's gap; the mission decides rightly."""
    sb = random_seabed(n=20, flat_fraction=0.5, correlation=2.0, seed=seed)
    # confidence 0.75, phase 3 not after the barrier, fixed barrier rules: settings that plan
    # many rounds here
    cfg = MissionConfig(
        replan="better", confidence=0.75, barrier_first=False, **FIXED_BARRIER_RULES
    )
    log = run_mission(sb, cfg)
    assert log.outcome.value == ("corridor" if flat_corridor_exists(sb) else "no_passage")
    audit(log, sb)
    planned = [r for r in log.rounds if r.status.value != "BARRIER"]
    kept = [(before, r) for before, r in itertools.pairwise(planned) if KEPT in r.note]
    assert kept
    flat = {rp.cell for rp in log.replans}
    for before, r in kept:
        assert r.round == before.round + 1
        cut = next(i for i, c in enumerate(before.plan) if c in flat and i > 0)
        rest = list(before.plan[cut + 1 :])
        assert r.plan[0] == before.plan[cut]  # it flies on from the flat waypoint
        assert all(c in rest for c in r.plan[1:])
        assert [rest.index(c) for c in r.plan[1:]] == sorted(rest.index(c) for c in r.plan[1:])
        kept_value, new_value = (
            float(x.replace(",", "")) for x in r.note.split(": ")[1].split(" against ")
        )
        assert kept_value >= new_value - cfg.gap_tolerance * abs(new_value) - 0.05
    always = run_mission(sb, MissionConfig())
    assert not any(KEPT in r.note for r in always.rounds)


def test_a_kept_plan_replays(tmp_path) -> None:  # type: ignore[no-untyped-def]
    log = tmp_path / "m.json"
    assert main(["mission", "--seed", "1", "--replan", "better", "--log", str(log)]) == 0
    assert main(["mission", "--replay", str(log)]) == 0


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: MissionConfig(replan="sometimes"), "replan must be one of always, better"),
        (lambda: MissionConfig(replan=""), "replan must be one of"),
    ],
)
def test_bad_rules(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ReconInputError, match=message):
        make()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--replan", "sometimes"], "invalid choice"),
        (["--vehicles", "2", "--replan", "better"], "it takes no replan rule"),
    ],
)
def test_bad_options(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mission", "--n", "8", *argv]) == 2
    assert message in capsys.readouterr().err
