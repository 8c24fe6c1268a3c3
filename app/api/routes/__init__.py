"""The routers, one module per resource; app.main includes ROUTERS in this order."""

from __future__ import annotations

from app.api.routes import checks, compensations, health, jobs, soundings, tables, tokens, vehicles

ROUTERS = [health.router, tokens.router, vehicles.router, soundings.router, tables.router, jobs.router,
           compensations.router, checks.router]
