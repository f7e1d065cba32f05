"""The world and what can be known of it: the seabed, the sonar's observations, the hypotheses
about where a corridor runs, corridors and barriers, and the chance that an unseen cell is flat.

``seabed`` (generators) · ``survey`` (the lawnmower and what a leg observes) · ``crossings`` (the
cells a segment crosses) · ``hypotheses`` (segments between anchors, their rewards) ·
``corridors`` (flat corridors, the candidate) · ``barrier`` (the proof that no passage exists) ·
``flat_chance`` (the chance that a cell is flat) · ``sizes`` (whether a round fits in memory).
"""
