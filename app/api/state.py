"""What the running service holds: settings, the database, the executor and the job runner. Built by
app.main's lifespan and kept on app.state.windcomp."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any

from sqlalchemy import Engine
from sqlalchemy.orm import Session, sessionmaker

from app.api.launch_log import LaunchLogWriter
from app.config import Settings
from app.jobs.leader import LeaderLock
from app.jobs.runner import JobRunner


@dataclass
class AppState:
    settings: Settings
    engine: Engine
    sessions: sessionmaker[Session]
    runner: JobRunner
    database_url: str
    leader: LeaderLock
    launch_log: LaunchLogWriter
    #: parsed tables by id; a stored table never changes, so this cache needs no invalidation
    table_cache: dict[int, Any] = field(default_factory=dict)
    #: parsed soundings by id (stored soundings never change either)
    sounding_cache: dict[int, Any] = field(default_factory=dict)
    #: bearer token digest -> (Principal, expiry on time.monotonic()); see deps.authenticate
    token_cache: dict[str, Any] = field(default_factory=dict)
    #: vehicle name -> (newest version number, expiry on time.monotonic()); see compensations
    newest_version_cache: dict[str, Any] = field(default_factory=dict)
    cache_lock: threading.Lock = field(default_factory=threading.Lock)

    def cached(self, cache: dict[int, Any], key: int, load: Any, limit: int = 256) -> Any:
        """cache[key], made by load() on a miss; the cache is emptied when it reaches `limit`."""
        value = cache.get(key)
        if value is None:
            value = load()
            with self.cache_lock:
                if len(cache) >= limit:
                    cache.clear()
                cache[key] = value
        return value
