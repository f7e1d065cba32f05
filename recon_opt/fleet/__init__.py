"""Several AUVs as a team (the paper's §7): they plan together, share what they know only when
they surface together inside a window, and replan alone without breaking those commitments.

``flight`` (the fleet's mission) · ``vehicle`` (one vehicle of a fleet) · ``lawnmower`` (phase
1 in one piece per vehicle) · ``tasks`` (committed routes: a corridor, a barrier, a column) ·
``planning`` (the team round to a rendezvous) · ``rendezvous`` (surfacing windows and
meetings) · ``log`` (the fleet's log and schedule) · ``file`` (the fleet file, TOML).
"""

from recon_opt.fleet.flight import FleetConfig, audit_fleet, run_fleet_mission

__all__ = ["FleetConfig", "audit_fleet", "run_fleet_mission"]
