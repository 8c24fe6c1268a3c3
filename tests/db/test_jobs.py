"""The job life cycle and its attempt guard, on both databases."""

from __future__ import annotations

import pytest
from sqlalchemy.orm import Session, sessionmaker

from app.db.engine import session_scope
from app.db.repositories import ConflictError, NotFoundError, jobs


def _new(sessions: sessionmaker[Session], key: str = "k") -> str:
    with session_scope(sessions) as s:
        return jobs.create(s, "sensitivity", {"vehicle_version_id": 1}, key, "eng").id


def test_life_cycle_and_reuse_lookup(sessions: sessionmaker[Session]) -> None:
    job_id = _new(sessions)
    with session_scope(sessions) as s:
        assert jobs.find_active(s, "k").id == job_id
        assert jobs.start(s, job_id, 1)
        assert not jobs.start(s, job_id, 1)  # only once
        assert jobs.report(s, job_id, 1, 0.5, "half")
        assert jobs.still_wanted(s, job_id, 1)
        assert jobs.finish(s, job_id, 1, "succeeded", message="done", result={"x": 1})
    with session_scope(sessions) as s:
        job = jobs.get(s, job_id)
        assert (job.status, job.progress, job.result, job.message) == ("succeeded", 1.0, {"x": 1}, "done")
        assert job.started_at is not None and job.finished_at >= job.started_at
        assert jobs.find_active(s, "k") is None  # finished jobs are not reused
        assert not jobs.finish(s, job_id, 1, "failed", message="late")  # a finished job stays finished


def test_cancel_stops_the_worker_and_finished_jobs_cannot_be_cancelled(
        sessions: sessionmaker[Session]) -> None:
    job_id = _new(sessions)
    with session_scope(sessions) as s:
        jobs.start(s, job_id, 1)
        assert jobs.cancel(s, job_id, "ops").status == "cancelled"
    with session_scope(sessions) as s:
        assert not jobs.still_wanted(s, job_id, 1)
        assert not jobs.report(s, job_id, 1, 0.9, "still going")
        assert not jobs.finish(s, job_id, 1, "succeeded", message="done")
        assert jobs.get(s, job_id).message == "cancelled by ops"
        with pytest.raises(ConflictError, match="cancelled already"):
            jobs.cancel(s, job_id, "ops")
        with pytest.raises(NotFoundError):
            jobs.cancel(s, "nope", "ops")


def test_a_restart_supersedes_the_old_attempt(sessions: sessionmaker[Session]) -> None:
    job_id = _new(sessions)
    with session_scope(sessions) as s:
        jobs.start(s, job_id, 1)
        assert [j.id for j in jobs.unfinished(s)] == [job_id]
        job = jobs.restart(s, job_id, "resumed")
        assert (job.attempt, job.status) == (2, "queued")
    with session_scope(sessions) as s:
        # the run of attempt 1, if still alive somewhere, can no longer write
        assert not jobs.report(s, job_id, 1, 0.7, "old")
        assert not jobs.still_wanted(s, job_id, 1)
        assert not jobs.start(s, job_id, 1)
        assert jobs.start(s, job_id, 2)
        jobs.fail(s, job_id, "given up")
    with session_scope(sessions) as s:
        job = jobs.get(s, job_id)
        assert (job.status, job.message, job.error) == ("failed", "given up", {"message": "given up"})
        assert jobs.unfinished(s) == []
