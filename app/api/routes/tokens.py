"""Tokens (admin only): create (the plain token is returned once), list, revoke."""

from __future__ import annotations

from fastapi import APIRouter, status

from app.api.deps import AdminDep, SessionDep, StateDep
from app.api.schemas import IdPath, TokenCreate, TokenCreated, TokenPublic
from app.db.repositories import ConflictError, tokens

router = APIRouter(prefix="/api/tokens", tags=["tokens"])


@router.get("", response_model=list[TokenPublic])
def list_tokens(_admin: AdminDep, session: SessionDep) -> list[TokenPublic]:
    return [TokenPublic.model_validate(t) for t in tokens.list_all(session)]


@router.post("", response_model=TokenCreated, status_code=status.HTTP_201_CREATED)
def create_token(body: TokenCreate, _admin: AdminDep, session: SessionDep) -> TokenCreated:
    row, plain = tokens.create(session, body.name, body.role)
    session.flush()
    return TokenCreated(**TokenPublic.model_validate(row).model_dump(), token=plain)


@router.delete("/{token_id}", response_model=TokenPublic)
def revoke_token(token_id: IdPath, admin: AdminDep, state: StateDep, session: SessionDep) -> TokenPublic:
    """Revoke a token; it stops working at once. An admin cannot revoke the token it is using."""
    row = tokens.get(session, token_id)
    if row is not None and row.name == admin.name and row.revoked_at is None:
        raise ConflictError("this is the token of the current request; revoke it with another admin token")
    revoked = TokenPublic.model_validate(tokens.revoke(session, token_id))
    session.commit()
    state.token_cache.clear()  # this process stops accepting it at once
    return revoked
