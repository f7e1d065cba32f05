"""A study's results: ``DIR/results.parquet``, one row a task, never left half-written.

Each finished task is written at once as a part of its own (``DIR/parts/<key>.parquet``,
written to a temporary name and renamed), so nothing finished is lost if the study stops; at
the end, and whenever a study starts again, the parts are compacted into ``results.parquet``
(again through a temporary file and a rename) and removed.  A row is a flat record: strings,
numbers, booleans and nulls; columns that some rows lack are null there.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from recon_opt.formats.outputs import replacing
from recon_opt.models import ReconInputError

__all__ = ["ResultStore"]

RESULTS = "results.parquet"


def _flat(row: dict[str, Any]) -> dict[str, Any]:
    """Lists and objects as JSON text; integers of float columns stay numbers."""
    return {k: json.dumps(v) if isinstance(v, list | dict | tuple) else v for k, v in row.items()}


def _read(path: Path) -> pa.Table:
    """One parquet file of the store; one that cannot be read is named in the error."""
    try:
        return pq.read_table(path)
    except (pa.ArrowException, OSError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ReconInputError(
            f"{str(path)!r} is not a readable parquet file ({reason}); move it out of the "
            "study folder to go on without its rows"
        ) from None


class ResultStore:
    """The results of one study folder.

    Parameters
    ----------
    directory
        The study's folder (created with the first row).
    """

    def __init__(self, directory: str | Path):
        self.directory = Path(directory)
        if self.directory.exists() and not self.directory.is_dir():
            raise ReconInputError(f"--out {str(self.directory)!r} exists and is not a directory")
        self.parts = self.directory / "parts"

    @property
    def path(self) -> Path:
        """``DIR/results.parquet``."""
        return self.directory / RESULTS

    def add(self, row: dict[str, Any]) -> None:
        """Write one finished task's row as a part of its own."""
        table = pa.Table.from_pylist([_flat(row)])
        self.parts.mkdir(parents=True, exist_ok=True)
        with replacing(self.parts / f"{row['key']}.parquet") as tmp:
            pq.write_table(table, tmp)

    def _tables(self) -> list[pa.Table]:
        files = [self.path] if self.path.exists() else []
        return [_read(p) for p in [*files, *sorted(self.parts.glob("*.parquet"))]]

    def compact(self) -> int:
        """Merge the parts into ``results.parquet`` (a task's latest row wins) and remove them;
        returns the number of rows."""
        parts = sorted(self.parts.glob("*.parquet"))
        if not parts:
            return len(self.rows())
        table = pa.concat_tables(self._tables(), promote_options="permissive")
        rows: dict[str, dict[str, Any]] = {r["key"]: r for r in table.to_pylist()}
        merged = pa.Table.from_pylist(list(rows.values()), schema=table.schema)
        with replacing(self.path) as tmp:
            pq.write_table(merged, tmp)
        for p in parts:
            p.unlink(missing_ok=True)
        return int(merged.num_rows)

    def rows(self) -> list[dict[str, Any]]:
        """Every row, the latest of each task."""
        tables = self._tables()
        if not tables:
            return []
        table = pa.concat_tables(tables, promote_options="permissive")
        return list({r["key"]: r for r in table.to_pylist()}.values())

    def done_keys(self) -> set[str]:
        """The keys of the tasks that finished, those that ended with an error included."""
        return {r["key"] for r in self.rows()}
