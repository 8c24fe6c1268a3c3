"""The HTTP API: routers per resource (routes/), request and response schemas (schemas.py), shared
dependencies (deps.py: sessions, the caller's role) and error handlers (errors.py). Routers are
thin: they check the caller, call a repository or app.method, and shape the answer."""
