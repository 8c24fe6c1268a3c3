"""Pure numerics: atmosphere, wind, vehicle, equations of motion, integrators, flights.

Nothing here imports a web framework, a database or a job system (tests/core/test_purity.py).
"""
