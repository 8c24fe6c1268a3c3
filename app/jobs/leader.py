"""Which process of the service looks after the jobs of all of them.

With several API processes (`windcomp serve --api-processes N`) every process runs the jobs it is
asked for, but only one, the leader, resumes the jobs a previous run left unfinished and watches
for stalled ones; otherwise each process would restart the same jobs. The leader holds a lock for
its lifetime: an advisory lock on PostgreSQL, a file lock beside the embedded SQLite database. When
it dies the lock is released and the next process to start takes it.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path
from typing import Any

from sqlalchemy import Connection, Engine, text

#: the PostgreSQL advisory lock key ('wcmp' in ASCII)
ADVISORY_KEY = 0x77636D70


class LeaderLock:
    """try_acquire() -> True in the one process that holds it; release() at shutdown."""

    def __init__(self, engine: Engine, lock_file: Path | None):
        self.engine = engine
        self.lock_file = lock_file
        self._handle: Any = None

    def try_acquire(self) -> bool:
        if self.engine.dialect.name == "postgresql":
            connection = self.engine.connect()
            if connection.execute(text("SELECT pg_try_advisory_lock(:k)"), {"k": ADVISORY_KEY}).scalar():
                self._handle = connection  # the lock lives as long as this session
                return True
            connection.close()
            return False
        if self.lock_file is None:
            return True  # nothing shared to lock against (a database in memory)
        handle = open(self.lock_file, "a+")  # noqa: SIM115 - held open for the process lifetime
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            return False
        handle.seek(0)
        handle.truncate()
        handle.write(f"{os.getpid()}\n")
        handle.flush()
        self._handle = handle
        return True

    @property
    def held(self) -> bool:
        return self._handle is not None

    def release(self) -> None:
        if self._handle is None:
            return
        if isinstance(self._handle, Connection):
            # a pooled connection outlives close(): unlock, and do not hand the session back
            self._handle.execute(text("SELECT pg_advisory_unlock(:k)"), {"k": ADVISORY_KEY})
            self._handle.invalidate()
        self._handle.close()  # for the file: closing it releases the lock
        self._handle = None


def lock_file_for(url: str) -> Path | None:
    """The lock file beside a SQLite database file (None for other databases or memory)."""
    if not url.startswith("sqlite:///") or url.endswith(":memory:"):
        return None
    return Path(url.removeprefix("sqlite:///") + ".leader.lock")
