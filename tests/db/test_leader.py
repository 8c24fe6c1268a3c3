"""One process leads job recovery (app.jobs.leader): the file lock beside a SQLite file and the
advisory lock of PostgreSQL (here, beside the other PostgreSQL tests)."""

from __future__ import annotations

from pathlib import Path

from sqlalchemy import create_engine

from app.db.engine import make_engine
from app.jobs.leader import LeaderLock, lock_file_for


def test_file_lock_admits_one_holder_at_a_time(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'db.sqlite3'}"
    lock_file = lock_file_for(url)
    assert lock_file == tmp_path / "db.sqlite3.leader.lock"
    engine = make_engine(url)
    first, second = LeaderLock(engine, lock_file), LeaderLock(engine, lock_file)
    assert first.try_acquire() and first.held
    assert not second.try_acquire() and not second.held
    first.release()
    assert second.try_acquire()
    second.release()
    assert lock_file_for("postgresql+psycopg://h/db") is None


def test_advisory_lock_admits_one_holder_at_a_time(postgres_url: str) -> None:
    engines = [create_engine(postgres_url), create_engine(postgres_url)]
    try:
        first, second = (LeaderLock(e, None) for e in engines)
        assert first.try_acquire()
        assert not second.try_acquire()
        first.release()
        assert second.try_acquire()
        second.release()
    finally:
        for engine in engines:
            engine.dispose()
