"""What is read and written: JSON documents (seabeds, instances, results, logs), ASCII maps,
the public benchmark formats, text tables, and outputs written atomically.

``documents`` (JSON and ASCII maps) · ``benchmarks`` (OP, OPLib and TOP readers) · ``tables``
(text tables) · ``outputs`` (outputs checked before work, written whole or not at all).
"""
