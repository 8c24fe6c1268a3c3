"""Simulation jobs: where they run (executors.py), how the service tracks them (runner.py), what a
worker does with one (worker.py) and the work itself, calling app.method (tasks.py)."""
