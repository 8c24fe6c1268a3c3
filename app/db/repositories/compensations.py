"""The launch log: every computation of a weighted wind and a launcher setting."""

from __future__ import annotations

from typing import Any

from sqlalchemy import insert, select
from sqlalchemy.orm import Session

from app.db.models import CompensationRecord, utcnow
from app.db.repositories import NotFoundError

# on the Table, not the mapped class: Session.execute then takes the plain Core path, not the ORM's
# bulk-insert machinery
_TABLE = CompensationRecord.__table__
_INSERT = insert(_TABLE).returning(_TABLE.c.id)


def add(session: Session, *, created_by: str, table_id: int | None, sounding_id: int | None,
        direct: bool, inputs: dict[str, Any], outputs: dict[str, Any]) -> CompensationRecord:
    """Append an entry. A Core INSERT ... RETURNING rather than the ORM's unit of work: this is the
    write of the busiest route, and the entry never changes afterwards."""
    values = {"created_at": utcnow(), "created_by": created_by, "table_id": table_id,
              "sounding_id": sounding_id, "direct": direct, "inputs": inputs, "outputs": outputs}
    new_id = session.execute(_INSERT, values).scalar_one()
    return CompensationRecord(id=new_id, **values)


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
