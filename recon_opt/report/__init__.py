"""Figures a person reads: the seabed, hypotheses, waypoints, plans and the corridor of a
survey or a mission, the frames of a mission, and a fleet's tracks and meetings.

``figures`` (survey and mission figures, frames) · ``fleet_figures`` (a fleet's figure).
"""
