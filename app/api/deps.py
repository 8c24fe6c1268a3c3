"""Dependencies of the routes, as typed aliases: SessionDep, StateDep, and one per role
(ViewerDep, OperatorDep, EngineerDep, AdminDep) that authenticates the bearer token and checks
the role. Roles are ordered: viewer < operator < engineer < admin; each may do what those below do."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Annotated

from fastapi import Depends, HTTPException, Request, status
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy.orm import Session

from app.api.state import AppState
from app.db.engine import session_scope
from app.db.repositories import tokens

ROLE_RANK = {role: rank for rank, role in enumerate(tokens.ROLES)}
_bearer = HTTPBearer(auto_error=False, description="A token from an admin (or printed at first start)")


def get_state(request: Request) -> AppState:
    return request.app.state.windcomp


StateDep = Annotated[AppState, Depends(get_state)]


def get_session(state: StateDep) -> Iterator[Session]:
    """A session per request, committed when the route returns without error."""
    with session_scope(state.sessions) as session:
        yield session


SessionDep = Annotated[Session, Depends(get_session)]


@dataclass(frozen=True)
class Principal:
    """Who is calling: the token's name and role."""

    name: str
    role: str

    def at_least(self, role: str) -> bool:
        return ROLE_RANK[self.role] >= ROLE_RANK[role]


def authenticate(state: StateDep,
                 credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)]) -> Principal:
    if credentials is None or credentials.scheme.lower() != "bearer" or not credentials.credentials:
        raise HTTPException(status.HTTP_401_UNAUTHORIZED, "missing bearer token: send the header "
                            "'Authorization: Bearer <token>'", headers={"WWW-Authenticate": "Bearer"})
    with session_scope(state.sessions) as session:
        row = tokens.find_active(session, credentials.credentials)
        principal = Principal(row.name, row.role) if row is not None else None
    if principal is None:
        raise HTTPException(status.HTTP_401_UNAUTHORIZED, "unknown or revoked token",
                            headers={"WWW-Authenticate": "Bearer"})
    return principal


def require(role: str) -> Callable[[Principal], Principal]:
    def check(principal: Annotated[Principal, Depends(authenticate)]) -> Principal:
        if not principal.at_least(role):
            raise HTTPException(status.HTTP_403_FORBIDDEN,
                                f"this needs the role {role} or higher; token {principal.name!r} has "
                                f"the role {principal.role}")
        return principal

    return check


ViewerDep = Annotated[Principal, Depends(require("viewer"))]
OperatorDep = Annotated[Principal, Depends(require("operator"))]
EngineerDep = Annotated[Principal, Depends(require("engineer"))]
AdminDep = Annotated[Principal, Depends(require("admin"))]
