"""The launch log: every computation of a weighted wind and a launcher setting."""

from __future__ import annotations

from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.db.models import CompensationRecord
from app.db.repositories import NotFoundError


def add(session: Session, *, created_by: str, table_id: int | None, sounding_id: int | None,
        direct: bool, inputs: dict[str, Any], outputs: dict[str, Any]) -> CompensationRecord:
    row = CompensationRecord(created_by=created_by, table_id=table_id, sounding_id=sounding_id,
                             direct=direct, inputs=inputs, outputs=outputs)
    session.add(row)
    session.flush()
    return row


def get(session: Session, compensation_id: int) -> CompensationRecord:
    row = session.get(CompensationRecord, compensation_id)
    if row is None:
        raise NotFoundError("compensation", compensation_id)
    return row


def list_log(session: Session, *, limit: int = 50, offset: int = 0,
             table_id: int | None = None) -> list[CompensationRecord]:
    """Newest first."""
    stmt = select(CompensationRecord).order_by(CompensationRecord.id.desc()).limit(limit).offset(offset)
    if table_id is not None:
        stmt = stmt.where(CompensationRecord.table_id == table_id)
    return list(session.scalars(stmt))
