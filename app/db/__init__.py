"""Persistence: the engine and sessions (engine.py), the ORM models (models.py), the migrations
(alembic/ at the repository root, applied by migrate.py) and the repositories (every query lives in
one of the repo_*.py modules; routers and jobs call those, never the ORM directly)."""
