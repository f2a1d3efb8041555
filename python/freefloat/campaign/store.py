"""The result store of a campaign: one SQLite file, one row per finished run, keyed by the hash
of the run's full description (:attr:`freefloat.campaign.spec.Run.key`). Only the process that
drives the campaign writes it, one committed row per finished run, so an interrupted campaign
keeps every run that finished and a resumed one skips them; the primary key makes a duplicate
impossible.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path
from typing import Any, Iterable

from freefloat.campaign.spec import Run
from freefloat.json_output import strict_json

#: Result columns besides the run's description (SI units; ``None`` when not applicable).
RESULT_COLUMNS = (
    ("status", "TEXT"), ("time", "REAL"), ("time_first_solution", "REAL"), ("solution_length", "REAL"),
    ("first_solution_length", "REAL"), ("length_ratio", "REAL"), ("first_length_ratio", "REAL"),
    ("iterations", "INTEGER"), ("graph_states", "INTEGER"),
)

_SCHEMA = f"""
CREATE TABLE IF NOT EXISTS runs (
    key TEXT PRIMARY KEY,
    description TEXT NOT NULL,
    world TEXT NOT NULL, world_kind TEXT NOT NULL, planner TEXT NOT NULL, label TEXT NOT NULL,
    options TEXT NOT NULL, seed INTEGER NOT NULL,
    {", ".join(f"{name} {kind}" for name, kind in RESULT_COLUMNS)},
    details TEXT,
    session TEXT NOT NULL,
    worker TEXT,
    finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
"""


class Store:
    """The campaign's SQLite store (created when missing)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._con = sqlite3.connect(self.path)
        self._con.executescript(_SCHEMA)
        self._con.commit()

    def close(self) -> None:
        self._con.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def done_keys(self) -> set[str]:
        """Keys of every stored run."""
        return {row[0] for row in self._con.execute("SELECT key FROM runs")}

    def add(self, run: Run, result: dict[str, Any], session: str, worker: str | None) -> bool:
        """Stores one finished run and commits; False (and nothing written) when its key is
        already stored."""
        values = [result.get(name) for name, _ in RESULT_COLUMNS]
        cur = self._con.execute(
            f"INSERT OR IGNORE INTO runs (key, description, world, world_kind, planner, label, options, seed, "
            f"{', '.join(n for n, _ in RESULT_COLUMNS)}, details, session, worker) "
            f"VALUES ({', '.join('?' * (11 + len(RESULT_COLUMNS)))})",
            [run.key, run.model_dump_json(), run.world, run.world_kind, run.planner, run.label,
             json.dumps(run.options, sort_keys=True), run.seed, *values, strict_json(result.get("details"), indent=None).rstrip("\n"), session, worker],
        )
        self._con.commit()
        return cur.rowcount == 1

    def rows(self, keys: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """Stored runs as dicts (all, or those of ``keys``)."""
        cur = self._con.execute("SELECT * FROM runs ORDER BY rowid")
        names = [d[0] for d in cur.description]
        out = [dict(zip(names, row)) for row in cur]
        if keys is not None:
            wanted = set(keys)
            out = [r for r in out if r["key"] in wanted]
        return out
