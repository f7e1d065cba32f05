"""One vehicle's mission: phase 1 (the lawnmower, or none), rounds of planning, execution and
replanning, phase 3's confirmation, the baselines, and the audit of a flight against the truth.

``loop`` (the mission and its rounds) · ``vehicle`` (the simulated AUV) · ``confirmation``
(phase 3) · ``baselines`` (full coverage, SeeByte's lanes, the oracle) · ``audit`` (a log
checked against the truth) · ``summaries`` (what a mission is, in numbers and tables).
"""

from recon_opt.mission.loop import MissionConfig, Phase1Result, run_mission, run_phase1

__all__ = ["MissionConfig", "Phase1Result", "run_mission", "run_phase1"]
