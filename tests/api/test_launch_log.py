"""The launch log's writer: every entry committed before its request is answered, many entries per
transaction under load, one bad entry failing alone, nothing queued lost at shutdown."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest
from sqlalchemy import event, text
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session, sessionmaker

from app.api.launch_log import LaunchLogClosedError, LaunchLogWriter
from app.db.engine import make_engine, make_sessionmaker, session_scope
from app.db.migrate import upgrade_to_head
from app.db.repositories import compensations, tables, vehicles


@pytest.fixture
def sessions_and_table(tmp_path: Path, test_vehicle) -> tuple[sessionmaker[Session], int, list[int]]:
    engine = make_engine(f"sqlite:///{tmp_path / 'log.sqlite3'}")
    upgrade_to_head(engine)
    commits: list[int] = []
    event.listen(engine, "commit", lambda _conn: commits.append(1))
    sessions = make_sessionmaker(engine)
    with session_scope(sessions) as s:
        version, _ = vehicles.add_version(s, test_vehicle, source="api", created_by="eng")
        table_id = tables.add(s, vehicle_version_id=version.id, mode="paper", params={}, request_key="k",
                              data={}, job_id=None, created_by="eng").id
    commits.clear()
    return sessions, table_id, commits


def _entry(table_id: int | None, k: int) -> dict[str, object]:
    return {"created_by": f"op{k}", "table_id": table_id, "sounding_id": None, "direct": False,
            "inputs": {"k": k}, "outputs": {"setting": {"launcher_elevation_deg": 80.0 + k / 1000}}}


def test_entries_from_many_threads_are_all_committed_in_fewer_transactions(sessions_and_table) -> None:
    sessions, table_id, commits = sessions_and_table
    writer = LaunchLogWriter(sessions)
    # hold SQLite's write lock so that the entries gather in the queue meanwhile, as under load
    blocker = sessions()
    blocker.execute(text("BEGIN IMMEDIATE"))
    futures = {}

    def submit(k: int) -> None:
        futures[k] = writer.submit(_entry(table_id, k))

    threads = [threading.Thread(target=submit, args=(k,)) for k in range(200)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    blocker.rollback()
    blocker.close()
    rows = {k: f.result(timeout=30) for k, f in futures.items()}
    writer.close()
    with session_scope(sessions) as s:
        stored = {r.id: r for r in compensations.list_log(s, limit=500)}
    assert len(stored) == 200 and len({r.id for r in rows.values()}) == 200
    for k, row in rows.items():  # each request got its own entry back, as stored
        assert stored[row.id].inputs == {"k": k} and stored[row.id].created_by == f"op{k}"
    assert len(commits) < 20, f"{len(commits)} transactions for 200 entries: no group commit"


def test_an_entry_that_cannot_be_stored_fails_alone(sessions_and_table) -> None:
    sessions, table_id, _commits = sessions_and_table
    writer = LaunchLogWriter(sessions)
    blocker = sessions()
    blocker.execute(text("BEGIN IMMEDIATE"))  # the three below then share one batch
    good_a = writer.submit(_entry(table_id, 1))
    bad = writer.submit(_entry(table_id + 999, 2))  # no such table: the foreign key refuses it
    good_b = writer.submit(_entry(table_id, 3))
    blocker.rollback()
    blocker.close()
    assert good_a.result(timeout=30).id != good_b.result(timeout=30).id
    with pytest.raises(IntegrityError):
        bad.result(timeout=30)
    writer.close()
    with session_scope(sessions) as s:
        assert sorted(r.inputs["k"] for r in compensations.list_log(s)) == [1, 3]


def test_close_writes_what_is_queued_then_refuses(sessions_and_table) -> None:
    sessions, table_id, _commits = sessions_and_table
    writer = LaunchLogWriter(sessions)
    queued = [writer.submit(_entry(table_id, k)) for k in range(50)]
    writer.close()
    assert all(f.done() and f.exception() is None for f in queued)
    with session_scope(sessions) as s:
        assert compensations.count_log(s) == 50
    with pytest.raises(LaunchLogClosedError):
        writer.submit(_entry(table_id, 99))
