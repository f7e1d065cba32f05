"""The orienteering solver, one concern a module, with what it values and schedules.

``orienteering`` (the front door, :func:`~recon_opt.solver.orienteering.solve`) · ``params``
(tunables) · ``stop`` (stopping criteria) · ``interrupt`` (signals as a stop flag) ·
``objectives`` (what a plan is worth: coverage, mf, expected) · ``mf_kernel`` and
``expected_kernel`` (the compiled values of the mf and expected objectives) ·
``swap_kernel`` (their shared swap scan) · ``shortest``
(shortest paths) · ``highs`` (HiGHS instances, the status map) · ``arcs`` (candidate arcs,
reach) · ``model`` (columns and rows) · ``cuts`` (connectivity rows) · ``order_rows``
(distance and flow rows) · ``separation`` and ``mincut`` (violated rows, minimum cuts) ·
``lp`` (the cut-and-price loop, its bound) · ``fixing`` (reduced-cost fixing) · ``mip`` (the
MIP loop) · ``mf_model`` (the mf objective's MIP) · ``team_model`` and ``team_moves`` (teams
of vehicles) · ``solutions`` (paths ↔ columns) · ``route`` · ``construction`` · ``moves``
(local search) · ``search`` (the iterated local search) · ``run`` (one solve's state) ·
``stages`` (the steps of a method's recipe) · ``temporal_lp`` (plans scheduled in time).
"""
