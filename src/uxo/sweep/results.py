"""The results of a sweep on disk.

``results.jsonl`` (a record a line, appended as each run finishes), ``sweep.json`` (what the
sweep was: its seed, spec and knowledge, so that ``--resume`` goes on only with the same
sweep) and ``results.csv`` (every record, sorted by world, written at the end).
"""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import IO, Any

__all__ = ["CSV_COLUMNS", "ResultsFile", "write_csv"]

CSV_COLUMNS = (
    "world", "arm", "name", "seed", "verdict", "reason", "status", "mission", "layout",
    "size", "objects", "uxo", "faults", "uxo_total", "uxo_in_dropoff", "uxo_destroyed",
    "uxo_in_field", "uxo_held", "battery_min", "battery_dead", "sim_time", "acts",
    "decisions", "stops", "act_fails", "warnings", "scenario_warnings", "log_lines",
    "log_sha256", "cpu",
)
"""The columns of ``results.csv``, in order (every key of a record is in ``results.jsonl``)."""


class ResultsFile:
    """``results.jsonl``: the records so far (:meth:`load`) and each new one (:meth:`append`).

    A record is one line of JSON with sorted keys, flushed as it is written, so a sweep cut
    short (Ctrl-C, a machine lost) keeps every run that finished; a last line cut in the
    middle is dropped when the file is read again.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self._out: IO[str] | None = None

    def load(self) -> dict[str, dict[str, Any]]:
        """The records in the file, by key (``"WORLD:ARM"``).

        The file is cut back to its last whole line.
        """
        out: dict[str, dict[str, Any]] = {}
        if not self.path.exists():
            return out
        good = 0
        with open(self.path, "rb") as f:
            for raw in f:
                if not raw.endswith(b"\n"):
                    break
                try:
                    r = json.loads(raw)
                except ValueError:
                    break
                if not isinstance(r, dict) or "key" not in r:
                    break
                out[str(r["key"])] = r
                good += len(raw)
        if good != self.path.stat().st_size:
            os.truncate(self.path, good)
        return out

    def append(self, record: dict[str, Any]) -> None:
        """Write a record (without its ``log``) and flush it."""
        if self._out is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._out = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 - open until close()
        kept = {k: v for k, v in record.items() if k != "log"}
        self._out.write(json.dumps(kept, sort_keys=True) + "\n")
        self._out.flush()

    def close(self) -> None:
        """Close the file (it is opened again by the next :meth:`append`)."""
        if self._out is not None:
            self._out.close()
            self._out = None


def write_csv(path: Path, records: Iterable[dict[str, Any]]) -> None:
    """``results.csv``: the :data:`CSV_COLUMNS` of each record, sorted by world and arm."""
    rows = sorted(records, key=lambda r: (r["world"], r["arm"]))
    with open(path, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        for r in rows:
            w.writerow(["" if r.get(c) is None else r.get(c) for c in CSV_COLUMNS])
