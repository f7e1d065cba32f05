"""PDDL 2.1 for a planning round and a fleet's plan: domain, problem and plan that VAL accepts,
with the same metric as our own evaluation, and our own temporal-semantics checker.

``export`` (one vehicle's round) · ``fleet`` (a fleet's plan with its windows) · ``check``
(a plan simulated under PDDL 2.1's temporal semantics).
"""
