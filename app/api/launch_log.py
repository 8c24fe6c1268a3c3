"""The launch log's writer: one thread that writes every compensation entry, many per transaction.

A compensation is answered only once its entry is committed (nothing an operator was shown may be
missing from the log). Writing on the event loop would stall every other request while SQLite
waits for a write lock (a job's progress, a migration in another process); a thread per request
would pay a transaction each. Here requests put their entries in a queue and wait; the thread takes
whatever has gathered while its previous transaction ran and writes it in one (group commit), so
under load the cost of a commit is shared by many entries, and the event loop never waits on the
database. An entry that cannot be written fails on its own: a failed batch is retried one entry at
a time.
"""

from __future__ import annotations

import asyncio
import logging
import queue
import threading
from concurrent.futures import Future
from contextlib import AbstractContextManager, nullcontext
from typing import Any

from sqlalchemy.orm import Session, sessionmaker

from app.db.engine import session_scope
from app.db.models import CompensationRecord
from app.db.repositories import compensations

log = logging.getLogger("windcomp")

_Item = tuple[dict[str, Any], "Future[CompensationRecord]"]


class LaunchLogClosedError(RuntimeError):
    """The writer has stopped (the service is shutting down): nothing more can be written."""


class LaunchLogWriter:
    def __init__(self, sessions: sessionmaker[Session], write_lock: AbstractContextManager[Any] | None = None,
                 max_batch: int = 256) -> None:
        self._sessions = sessions
        self._write_lock = write_lock if write_lock is not None else nullcontext()
        self._max_batch = max_batch
        self._queue: queue.SimpleQueue[_Item | None] = queue.SimpleQueue()
        self._closing = False
        self._thread = threading.Thread(target=self._run, name="windcomp-launch-log", daemon=True)
        self._thread.start()

    def submit(self, entry: dict[str, Any]) -> Future[CompensationRecord]:
        """Queue an entry (the keyword arguments of compensations.add_many's entries); the future
        holds the stored row once it is committed, or the error that prevented it."""
        if self._closing or not self._thread.is_alive():
            raise LaunchLogClosedError("the launch log is closed: the service is stopping")
        future: Future[CompensationRecord] = Future()
        self._queue.put((entry, future))
        return future

    async def add(self, entry: dict[str, Any]) -> CompensationRecord:
        """Write an entry and return the stored row, without blocking the event loop."""
        return await asyncio.wrap_future(self.submit(entry))

    def close(self, timeout_s: float = 30.0) -> None:
        """Write what is queued, then stop the thread."""
        self._closing = True
        self._queue.put(None)
        self._thread.join(timeout_s)
        while True:  # an entry that slipped in behind the stop (submit raced close) is refused
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                return
            if item is not None and item[1].set_running_or_notify_cancel():
                item[1].set_exception(LaunchLogClosedError("the launch log closed before this "
                                                           "entry was written"))

    def _run(self) -> None:
        stop = False
        while not stop:
            batch: list[_Item] = []
            item = self._queue.get()
            while item is not None:
                # A future cancelled meanwhile (its request gone) still gets its entry written: the
                # setting was computed and may have been read. set_running_or_notify_cancel makes
                # a later cancel() fail, so set_result below cannot race it.
                entry, future = item
                batch.append((entry, future if future.set_running_or_notify_cancel() else None))
                if len(batch) >= self._max_batch:
                    break
                try:
                    item = self._queue.get_nowait()
                except queue.Empty:
                    break
            stop = item is None
            if batch:
                self._write(batch)

    def _write(self, batch: list[tuple[dict[str, Any], Future[CompensationRecord] | None]]) -> None:
        try:
            with self._write_lock, session_scope(self._sessions) as session:
                rows = compensations.add_many(session, [entry for entry, _ in batch])
        except Exception as exc:
            if len(batch) > 1:
                for one in batch:
                    self._write([one])
                return
            log.exception("a launch log entry could not be written")
            if batch[0][1] is not None:
                batch[0][1].set_exception(exc)
            return
        for (_entry, future), row in zip(batch, rows, strict=True):
            if future is not None:
                future.set_result(row)
