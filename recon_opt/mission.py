"""The mission: phase 1 (coarse lawnmower) and the first phase-2 formulation.

The plan–execute–replan cycle and phase 3 build on :func:`run_phase1`.
"""

from __future__ import annotations

from dataclasses import dataclass

from recon_opt.corridors import candidate_corridor, flat_corridor_exists
from recon_opt.hypotheses import (
    DEFAULT_BETA,
    DEFAULT_LAMBDA,
    HypothesisSet,
    build_instance,
    generate_hypotheses,
)
from recon_opt.models import AnchorLayers, Cell, Corridor, Knowledge, ReconInstance, Seabed
from recon_opt.survey import lawnmower_route, observe_route, route_length_m
from recon_opt.tables import table

__all__ = ["Phase1Result", "run_phase1"]


@dataclass(frozen=True, slots=True)
class Phase1Result:
    """What the vehicle knows and has to plan after the lawnmower.

    Parameters
    ----------
    seabed
        The ground truth surveyed.
    route
        The lawnmower's turning points.
    distance_m
        Length of the lawnmower in metres.
    knowledge
        What is known after it.
    layers
        The initial anchor layers.
    hypotheses
        Every hypothesis between the layers.
    instance
        The first phase-2 planning problem, from the vehicle's final cell.
    candidate
        The best candidate corridor in the anchor graph, if any.
    """

    seabed: Seabed
    route: tuple[Cell, ...]
    distance_m: float
    knowledge: Knowledge
    layers: AnchorLayers
    hypotheses: HypothesisSet
    instance: ReconInstance
    candidate: Corridor | None

    def summary(self) -> str:
        """A readable account of the survey and the first planning round."""
        sb, inst, hs = self.seabed, self.instance, self.hypotheses
        layers = self.layers.anchors_by_layer(self.knowledge)
        exists = flat_corridor_exists(sb)
        observed = self.knowledge.observed_fraction
        lines = [
            f"seabed      {sb.n}x{sb.n} cells of {sb.cell_m:.0f} m, {sb.flat_fraction:.0%} flat; "
            f"a flat corridor {'exists' if exists else 'does not exist'} in truth",
            f"lawnmower   {self.distance_m / 1000:.2f} km, observed {observed:.1%} "
            f"of the area, vehicle now at {inst.start.id}",
            "",
            table(["layer", "anchors"], [[name, len(cells)] for name, cells in layers.items()]),
            "",
            table(
                ["hypotheses", "count"],
                [
                    ["open", len(hs.open)],
                    ["confirmed", len(hs.confirmed)],
                    ["discarded", len(hs.discarded)],
                    ["in the instance", len(inst.hypotheses)],
                ],
            ),
            "",
            f"waypoints   {inst.n_waypoints} of interest; total reward {inst.total_reward:,.1f} "
            f"(λ = {inst.lam:g} m per unit weight, β = {inst.beta:g})",
        ]
        if self.candidate is not None:
            c = self.candidate
            lines.append(
                f"candidate   corridor through {len(c.vertices)} anchors, "
                f"{c.length_m / 1000:.2f} km, "
                f"{c.known_flat_fraction:.0%} of its {len(c.cells)} cells known flat"
            )
        else:
            lines.append("candidate   no candidate corridor in the anchor graph")
        return "\n".join(lines)


def run_phase1(
    seabed: Seabed, lam: float = DEFAULT_LAMBDA, beta: float = DEFAULT_BETA
) -> Phase1Result:
    """Fly the lawnmower over ``seabed`` and formulate the first planning round.

    Examples
    --------
    >>> from recon_opt.seabed import random_seabed
    >>> p1 = run_phase1(random_seabed(n=20, seed=0))
    >>> round(p1.distance_m), p1.instance.start.id
    (7600, 'wp_r19_c19')
    """
    n = seabed.n
    route = lawnmower_route(n)
    knowledge = observe_route(Knowledge.unknown(n, seabed.side_m), seabed, route)
    layers = AnchorLayers.initial(n)
    hypotheses = generate_hypotheses(knowledge, layers, beta)
    instance = build_instance(knowledge, layers, route[-1], lam, beta)
    return Phase1Result(
        seabed=seabed,
        route=route,
        distance_m=route_length_m(route, seabed.cell_m),
        knowledge=knowledge,
        layers=layers,
        hypotheses=hypotheses,
        instance=instance,
        candidate=candidate_corridor(knowledge, layers, hypotheses),
    )
