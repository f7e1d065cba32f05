"""What is read and written: JSON documents (seabeds, instances, results, logs), ASCII maps,
the public benchmark formats, text tables, outputs written atomically, and the extras that
optional features need.

``documents`` (JSON and ASCII maps) · ``benchmarks`` (OP, OPLib and TOP readers) · ``tables``
(text tables) · ``outputs`` (outputs checked before work, written whole or not at all) ·
``extras`` (the extra each optional feature needs, checked before it is used).
"""
