"""Tokens are stored hashed and can be revoked, on both databases."""

from __future__ import annotations

import pytest
from sqlalchemy import select
from sqlalchemy.orm import Session, sessionmaker

from app.db.engine import session_scope
from app.db.models import ApiToken
from app.db.repositories import ConflictError, tokens


def test_only_the_hash_is_stored_and_revoked_tokens_stop_working(sessions: sessionmaker[Session]) -> None:
    with session_scope(sessions) as s:
        row, plain = tokens.create(s, "ops", "operator")
        token_id = row.id
    with session_scope(sessions) as s:
        stored = s.scalars(select(ApiToken)).one()
        assert stored.token_hash == tokens.hash_token(plain) and plain not in stored.token_hash
        assert tokens.find_active(s, plain).name == "ops"
        assert tokens.find_active(s, plain + "x") is None
        tokens.revoke(s, token_id)
    with session_scope(sessions) as s:
        assert tokens.find_active(s, plain) is None
        assert tokens.count_active(s) == 0
        with pytest.raises(ConflictError):
            tokens.revoke(s, token_id)


def test_names_are_unique(sessions: sessionmaker[Session]) -> None:
    with session_scope(sessions) as s:
        tokens.create(s, "a", "viewer")
        with pytest.raises(ConflictError):
            tokens.create(s, "a", "admin")
        assert [t.name for t in tokens.list_all(s)] == ["a"]
