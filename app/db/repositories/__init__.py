"""Repositories: every query of the service lives in these modules, one per resource. Each function
takes a Session and leaves committing to the caller (app.db.engine.session_scope), except where a
docstring says it commits (the job functions that workers call across processes)."""

from __future__ import annotations


class NotFoundError(LookupError):
    """No row with that key: the API answers 404 naming what was looked for."""

    def __init__(self, what: str, key: object):
        self.what = what
        self.key = key
        super().__init__(f"{what} {key!r} not found")


class ConflictError(RuntimeError):
    """The request contradicts the stored state (a stale base version, a finished job): 409."""
