"""The project's picked modes: a table of the project's SQLite file (``project.path``), beside its
setups and runs, opened with its own ``CREATE TABLE IF NOT EXISTS``.

Each row is one state of the Test tab's picks: the basket file and its content hash (SHA-256), the
identification options, the picked poles (``[re, im]`` [rad/s] and their index in the diagram, -1 for
one not in it), the modes they gave (``IdentifiedModes.to_dict()``), the lumpdyn version and the
time (UTC).  The newest row is what the tab shows when the page is reloaded or the server restarted.
"""

from __future__ import annotations

import json
import sqlite3
from contextlib import contextmanager
from datetime import datetime, timezone

SCHEMA = """
CREATE TABLE IF NOT EXISTS picked_modes (id INTEGER PRIMARY KEY, file TEXT NOT NULL, file_sha256 TEXT NOT NULL,
                                         options_json TEXT NOT NULL, poles_json TEXT NOT NULL,
                                         modes_json TEXT NOT NULL, how TEXT NOT NULL,
                                         lumpdyn_version TEXT NOT NULL, created_utc TEXT NOT NULL);
"""


@contextmanager
def _connect(project):
    """A connection to the project's file with the table made (committed and closed on leaving)."""
    db = sqlite3.connect(project.path, timeout=10)
    try:
        with db:
            db.executescript(SCHEMA)
            yield db
    finally:
        db.close()


def save(project, file: str, sha256: str, options: dict, poles: list, modes: dict, how: str) -> int:
    """Store one state of the picks (``how``: ``auto`` or ``pick``); returns its row id."""
    from lumpdyn import __version__

    created = datetime.now(timezone.utc).isoformat(timespec="seconds")
    with _connect(project) as db:
        cur = db.execute("INSERT INTO picked_modes (file, file_sha256, options_json, poles_json, modes_json, how, "
                         "lumpdyn_version, created_utc) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                         (file, sha256, json.dumps(options), json.dumps(poles), json.dumps(modes), how, __version__,
                          created))  # fmt: skip
        return int(cur.lastrowid)


def last(project, file: str | None = None) -> dict | None:
    """The newest picks (of basket file ``file``): ``{"id", "file", "file_sha256", "options", "poles",
    "modes", "how", "lumpdyn_version", "created_utc"}``; None where there are none."""
    q = ("SELECT id, file, file_sha256, options_json, poles_json, modes_json, how, lumpdyn_version, created_utc "
         "FROM picked_modes")
    args = ()
    if file is not None:
        q, args = q + " WHERE file = ?", (file,)
    with _connect(project) as db:
        row = db.execute(q + " ORDER BY id DESC LIMIT 1", args).fetchone()
    if row is None:
        return None
    return {"id": row[0], "file": row[1], "file_sha256": row[2], "options": json.loads(row[3]),
            "poles": json.loads(row[4]), "modes": json.loads(row[5]), "how": row[6], "lumpdyn_version": row[7],
            "created_utc": row[8]}  # fmt: skip


def count(project) -> int:
    with _connect(project) as db:
        return int(db.execute("SELECT COUNT(*) FROM picked_modes").fetchone()[0])
