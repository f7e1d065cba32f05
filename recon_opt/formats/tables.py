"""Plain-text tables for people."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["markdown_table", "table"]


def table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A left-aligned text table; numbers are right-aligned.

    Examples
    --------
    >>> print(table(["layer", "anchors"], [["col 0", 11], ["col 10", 7]]))
    layer   anchors
    ------  -------
    col 0        11
    col 10        7
    """
    cells = [[str(v) for v in row] for row in rows]
    widths = [max([len(h), *(len(r[i]) for r in cells)]) for i, h in enumerate(headers)]
    numeric = [
        all(isinstance(row[i], int | float) for row in rows) and bool(rows)
        for i in range(len(headers))
    ]

    def line(values: Sequence[str]) -> str:
        out = [
            v.rjust(w) if num else v.ljust(w)
            for v, w, num in zip(values, widths, numeric, strict=True)
        ]
        return "  ".join(out).rstrip()

    return "\n".join(
        [line(list(headers)), "  ".join("-" * w for w in widths), *(line(r) for r in cells)]
    )


def markdown_table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A Markdown table (as the README's); numeric columns are right-aligned.

    Examples
    --------
    >>> print(markdown_table(["set", "n"], [["chao", 40]]))
    | set | n |
    | --- | ---: |
    | chao | 40 |
    """
    numeric = [
        bool(rows) and all(isinstance(row[i], int | float) for row in rows)
        for i in range(len(headers))
    ]
    rule = " | ".join("---:" if num else "---" for num in numeric)
    lines = [f"| {' | '.join(headers)} |", f"| {rule} |"]
    lines += [f"| {' | '.join(str(v) for v in row)} |" for row in rows]
    return "\n".join(lines)
