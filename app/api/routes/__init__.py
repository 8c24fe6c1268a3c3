"""The routers, one module per resource; app.main includes ROUTERS in this order."""

from __future__ import annotations

from app.api.routes import health, jobs, tokens, vehicles

ROUTERS = [health.router, tokens.router, vehicles.router, jobs.router]
