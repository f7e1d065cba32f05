"""The orienteering solver's parts, one concern a module; :mod:`recon_opt.orienteering` is its
front door.

``params`` (tunables) · ``stop`` (stopping criteria) · ``interrupt`` (signals as a stop flag) ·
``highs`` (HiGHS instances, the status map) · ``arcs`` (candidate arcs, reach) · ``model``
(columns and rows) · ``cuts`` (connectivity rows) · ``order_rows`` (distance and flow rows) ·
``separation`` and ``mincut`` (violated rows, minimum cuts) · ``lp`` (the cut-and-price loop,
its bound) · ``fixing`` (reduced-cost fixing) · ``mip`` (the MIP loop) · ``solutions`` (paths ↔
columns) · ``route`` · ``construction`` · ``moves`` (local search) · ``search`` (the iterated
local search) · ``run`` (one solve's state) · ``stages`` (the steps of a method's recipe).
"""
