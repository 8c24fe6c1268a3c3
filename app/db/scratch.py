"""A scratch PostgreSQL database: made empty, dropped afterwards (the data-layer tests, the
service benchmark on PostgreSQL)."""

from __future__ import annotations

import uuid
from collections.abc import Iterator
from contextlib import contextmanager

from sqlalchemy import Engine, create_engine, text


def admin_engine(admin_url: str) -> Engine:
    """An engine on the server's maintenance database, for CREATE and DROP DATABASE."""
    return create_engine(admin_url, isolation_level="AUTOCOMMIT")


@contextmanager
def scratch_database(admin: Engine, prefix: str = "windcomp_scratch") -> Iterator[str]:
    """The URL of a new, empty database on admin's server, dropped (connections and all) on exit."""
    name = f"{prefix}_{uuid.uuid4().hex[:12]}"
    with admin.connect() as conn:
        conn.execute(text(f'CREATE DATABASE "{name}"'))
    try:
        yield admin.url.set(database=name).render_as_string(hide_password=False)
    finally:
        with admin.connect() as conn:
            conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
