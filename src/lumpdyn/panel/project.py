"""The panel's project: a folder with one SQLite file (``lumpdyn-panel.sqlite``) of setups, runs, jobs
and the page's state.

Each run keeps its command, its fields (the CLI's option names), the Setup it ran, its result dict,
the lumpdyn version and the time (UTC).  Each background job (a study, a sweep) keeps its kind, its
parameters, its state (``running``, ``done``, ``cancelled``, ``failed``), its progress and its result,
so that a second tab and a restarted server see it.  ``state`` holds the Model tab's menus as they
were left.  The folder also holds what the user puts there (setups, sweep specs, vehicle and model
files) and what the panel writes on request (saved setups, sweep folders, study folders, reports).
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
CREATE TABLE IF NOT EXISTS jobs (id INTEGER PRIMARY KEY, kind TEXT NOT NULL, params_json TEXT NOT NULL,
                                 state TEXT NOT NULL, done INTEGER NOT NULL DEFAULT 0, total INTEGER,
                                 stage TEXT NOT NULL DEFAULT '', message TEXT NOT NULL DEFAULT '',
                                 result_json TEXT, lumpdyn_version TEXT NOT NULL, created_utc TEXT NOT NULL,
                                 updated_utc TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS state (key TEXT PRIMARY KEY, value_json TEXT NOT NULL, updated_utc TEXT NOT NULL);
"""
#: the states of a job; ``running`` at a server's start means the last server died during it
JOB_STATES = ("running", "done", "cancelled", "failed")
_JOB_COLUMNS = "id, kind, params_json, state, done, total, stage, message, result_json, lumpdyn_version, " \
    "created_utc, updated_utc"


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
                db.execute("PRAGMA journal_mode=WAL")  # kept in the file: readers never wait for the writer
                db.executescript(SCHEMA)
        except sqlite3.DatabaseError as e:
            raise InputError(f"project file {self.path}: {e}") from None

    def _connect(self):
        """A connection; ``synchronous=NORMAL`` in WAL mode: a commit is not flushed to the disk at once (a
        run is stored in ~1 ms, not ~25), and a killed server still leaves a consistent file with every
        committed run (only a power cut can lose the last ones)."""
        db = sqlite3.connect(self.path, timeout=10)
        db.execute("PRAGMA synchronous=NORMAL")
        return db

    def inside(self, name: str, what: str = "file") -> Path:
        """The project file ``name`` (relative to the folder): refused outside it, or where it is missing."""
        root = self.folder
        p = (root / str(name)).resolve()
        if root != p and root not in p.parents:
            raise InputError(f"{what} {name}: outside the project folder")
        if not p.is_file():
            raise InputError(f"{what} {name}: no such file in the project folder")
        return p

    def files(self, suffixes=(".toml",)) -> list:
        """The project folder's files of those suffixes, relative names, sorted (subfolders one deep)."""
        out = []
        for p in sorted(self.folder.glob("*")) + sorted(self.folder.glob("*/*")):
            if p.is_file() and p.suffix.lower() in suffixes and not p.name.startswith("."):
                out.append(p.relative_to(self.folder).as_posix())
        return out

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

    def last_run(self, command: str | None = None, prefix: str | None = None) -> dict | None:
        """The newest run (of ``command``, or of a command starting with ``prefix``), as ``{"id", "command",
        "fields", "setup", "result", "lumpdyn_version", "created_utc"}``; None in a new project."""
        q = "SELECT id, command, fields_json, setup_json, result_json, lumpdyn_version, created_utc FROM runs"
        args = ()
        if command:
            q += " WHERE command = ?"
            args = (command,)
        elif prefix:
            q += " WHERE substr(command, 1, ?) = ?"
            args = (len(prefix), prefix)
        with self._lock, self._connect() as db:
            row = db.execute(q + " ORDER BY id DESC LIMIT 1", args).fetchone()
        if row is None:
            return None
        return {"id": row[0], "command": row[1], "fields": json.loads(row[2]), "setup": json.loads(row[3] or "null"),
                "result": json.loads(row[4]), "lumpdyn_version": row[5], "created_utc": row[6]}  # fmt: skip

    def run(self, run_id: int) -> dict | None:
        """Run ``run_id`` in the form of :meth:`last_run`; None where there is none."""
        with self._lock, self._connect() as db:
            row = db.execute("SELECT id, command, fields_json, setup_json, result_json, lumpdyn_version, created_utc "
                             "FROM runs WHERE id = ?", (int(run_id),)).fetchone()  # fmt: skip
        if row is None:
            return None
        return {"id": row[0], "command": row[1], "fields": json.loads(row[2]), "setup": json.loads(row[3] or "null"),
                "result": json.loads(row[4]), "lumpdyn_version": row[5], "created_utc": row[6]}  # fmt: skip

    # ---------------------------------------------------------------- the page's state

    def put_state(self, key: str, value) -> None:
        """Keep ``value`` (JSON-ready) under ``key`` (the Model tab's menus as left)."""
        with self._lock, self._connect() as db:
            db.execute("INSERT INTO state (key, value_json, updated_utc) VALUES (?, ?, ?) ON CONFLICT(key) DO UPDATE "
                       "SET value_json = excluded.value_json, updated_utc = excluded.updated_utc",
                       (key, json.dumps(value), _now()))  # fmt: skip

    def get_state(self, key: str, default=None):
        with self._lock, self._connect() as db:
            row = db.execute("SELECT value_json FROM state WHERE key = ?", (key,)).fetchone()
        return default if row is None else json.loads(row[0])

    # ---------------------------------------------------------------- jobs

    def add_job(self, kind: str, params: dict) -> int:
        """A new job in state ``running``; returns its id."""
        from lumpdyn import __version__

        now = _now()
        with self._lock, self._connect() as db:
            cur = db.execute("INSERT INTO jobs (kind, params_json, state, lumpdyn_version, created_utc, updated_utc) "
                             "VALUES (?, ?, 'running', ?, ?, ?)", (kind, json.dumps(params), __version__, now, now))
            return int(cur.lastrowid)

    def update_job(self, job_id: int, **changes) -> None:
        """Change a job's ``state``, ``done``, ``total``, ``stage``, ``message`` or ``result`` (a dict)."""
        cols = {"state", "done", "total", "stage", "message", "result"}
        bad = set(changes) - cols
        if bad:
            raise ValueError(f"unknown job columns {sorted(bad)}")
        if "state" in changes and changes["state"] not in JOB_STATES:
            raise ValueError(changes["state"])
        sets, args = [], []
        for k, v in changes.items():
            sets.append(("result_json" if k == "result" else k) + " = ?")
            args.append(json.dumps(v) if k == "result" else v)
        sets.append("updated_utc = ?")
        args += [_now(), int(job_id)]
        with self._lock, self._connect() as db:
            db.execute(f"UPDATE jobs SET {', '.join(sets)} WHERE id = ?", args)

    @staticmethod
    def _job(row) -> dict:
        return {"id": row[0], "kind": row[1], "params": json.loads(row[2]), "state": row[3], "done": row[4],
                "total": row[5], "stage": row[6], "message": row[7],
                "result": json.loads(row[8]) if row[8] else None, "lumpdyn_version": row[9],
                "created_utc": row[10], "updated_utc": row[11]}  # fmt: skip

    def job(self, job_id: int) -> dict | None:
        with self._lock, self._connect() as db:
            row = db.execute(f"SELECT {_JOB_COLUMNS} FROM jobs WHERE id = ?", (int(job_id),)).fetchone()
        return None if row is None else self._job(row)

    def jobs(self, state: str | None = None, limit: int = 50) -> list:
        """The newest jobs first (of ``state``)."""
        q, args = f"SELECT {_JOB_COLUMNS} FROM jobs", ()
        if state:
            q, args = q + " WHERE state = ?", (state,)
        with self._lock, self._connect() as db:
            rows = db.execute(q + " ORDER BY id DESC LIMIT ?", (*args, int(limit))).fetchall()
        return [self._job(r) for r in rows]

    def count(self, table: str) -> int:
        if table not in ("runs", "setups", "jobs"):
            raise ValueError(table)
        with self._lock, self._connect() as db:
            return int(db.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0])
