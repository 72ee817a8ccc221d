"""The panel's project: a folder with one SQLite file (``lumpdyn-panel.sqlite``) of setups and runs.

Each run keeps its command, its fields (the CLI's option names), the Setup it ran, its result dict,
the lumpdyn version and the time (UTC).  Nothing else is written to the folder; reopening a project
shows its last run.
"""

from __future__ import annotations

import json
import sqlite3
import threading
from datetime import datetime, timezone
from pathlib import Path

from lumpdyn.errors import InputError

DB_NAME = "lumpdyn-panel.sqlite"
SCHEMA = """
CREATE TABLE IF NOT EXISTS setups (id INTEGER PRIMARY KEY, name TEXT, setup_json TEXT NOT NULL,
                                   created_utc TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs (id INTEGER PRIMARY KEY, command TEXT NOT NULL, fields_json TEXT NOT NULL,
                                 setup_json TEXT, result_json TEXT NOT NULL, lumpdyn_version TEXT NOT NULL,
                                 created_utc TEXT NOT NULL);
"""


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


class Project:
    """A project folder and its SQLite file (created where missing); safe to share between threads."""

    def __init__(self, folder) -> None:
        self.folder = Path(folder).resolve()
        if self.folder.exists() and not self.folder.is_dir():
            raise InputError(f"project folder {folder}: not a folder")
        self.folder.mkdir(parents=True, exist_ok=True)
        self.path = self.folder / DB_NAME
        self._lock = threading.Lock()
        try:
            with self._connect() as db:
                db.executescript(SCHEMA)
        except sqlite3.DatabaseError as e:
            raise InputError(f"project file {self.path}: {e}") from None

    def _connect(self):
        return sqlite3.connect(self.path, timeout=10)

    def add_setup(self, setup_dict: dict, name: str = "") -> int:
        with self._lock, self._connect() as db:
            cur = db.execute("INSERT INTO setups (name, setup_json, created_utc) VALUES (?, ?, ?)",
                             (name, json.dumps(setup_dict), _now()))  # fmt: skip
            return int(cur.lastrowid)

    def add_run(self, command: str, fields: dict, setup_dict: dict | None, result_json: str) -> int:
        """Store one run (``result_json``: the result's dict as JSON text)."""
        from lumpdyn import __version__

        with self._lock, self._connect() as db:
            if setup_dict is not None:
                db.execute("INSERT INTO setups (name, setup_json, created_utc) VALUES (?, ?, ?)",
                           (command, json.dumps(setup_dict), _now()))  # fmt: skip
            cur = db.execute("INSERT INTO runs (command, fields_json, setup_json, result_json, lumpdyn_version, "
                             "created_utc) VALUES (?, ?, ?, ?, ?, ?)",
                             (command, json.dumps(fields), json.dumps(setup_dict), result_json, __version__, _now()))
            return int(cur.lastrowid)

    def last_run(self, command: str | None = None) -> dict | None:
        """The newest run (of ``command``), as ``{"id", "command", "fields", "setup", "result", "lumpdyn_version",
        "created_utc"}``; None in a new project."""
        q = "SELECT id, command, fields_json, setup_json, result_json, lumpdyn_version, created_utc FROM runs"
        args = ()
        if command:
            q += " WHERE command = ?"
            args = (command,)
        with self._lock, self._connect() as db:
            row = db.execute(q + " ORDER BY id DESC LIMIT 1", args).fetchone()
        if row is None:
            return None
        return {"id": row[0], "command": row[1], "fields": json.loads(row[2]), "setup": json.loads(row[3] or "null"),
                "result": json.loads(row[4]), "lumpdyn_version": row[5], "created_utc": row[6]}  # fmt: skip

    def count(self, table: str) -> int:
        if table not in ("runs", "setups"):
            raise ValueError(table)
        with self._lock, self._connect() as db:
            return int(db.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0])
