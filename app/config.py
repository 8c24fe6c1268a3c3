"""Settings of the service, read from the environment (prefix WINDCOMP_) by pydantic-settings.

Nothing here opens a database or starts a pool: `Settings()` only reads values, and
`create_app(settings)` builds the engine and the executor from them.

    WINDCOMP_DATABASE_URL    SQLAlchemy URL; default: the embedded SQLite file <data_dir>/windcomp.sqlite3
    WINDCOMP_DATA_DIR        folder of the embedded database (default: ./data)
    WINDCOMP_DASK_SCHEDULER  address of a Dask scheduler (tcp://host:8786): jobs run there
    WINDCOMP_EXECUTOR        process | dask | inline (default: dask if a scheduler is named, else process)
    WINDCOMP_WORKERS         processes of the default pool, per API process (default 2)
    WINDCOMP_API_PROCESSES   API server processes sharing the port (default 1)
    WINDCOMP_ADMIN_TOKEN     an admin bearer token to install at start (else one is printed on the
                             first start of the embedded database)
    WINDCOMP_FRONTEND_DIR    folder of the console served at / (default: frontend/ of the repository)
    WINDCOMP_LOAD_BUNDLED_VEHICLES  store the vehicles/*.yaml the database does not have yet, at
                             start (default true; stored vehicles are never overwritten by the files)
    WINDCOMP_RECOVERY        resume | fail: what a restart does with jobs left queued or running
    WINDCOMP_MAX_JOB_ATTEMPTS  starts of an interrupted job before it is failed (default 3)
    WINDCOMP_JOB_STALL_S     a running job silent this long is failed as lost (default 600)
    WINDCOMP_DIRECT_WAIT_S   how long a compensation or check waits for its job (default 60)
    WINDCOMP_TOKEN_CACHE_S   how long a checked token is trusted without the database (default 5)
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import SecretStr
from pydantic_settings import BaseSettings, SettingsConfigDict

REPO_ROOT = Path(__file__).resolve().parents[1]


class Settings(BaseSettings):
    """Everything the service reads from its environment."""

    model_config = SettingsConfigDict(env_prefix="WINDCOMP_", extra="ignore")

    database_url: str | None = None
    data_dir: Path = Path("data")
    dask_scheduler: str | None = None
    executor: Literal["process", "dask", "inline"] | None = None
    workers: int = 2
    #: API server processes (`windcomp serve --api-processes`); one of them leads job recovery
    api_processes: int = 1
    admin_token: SecretStr | None = None
    frontend_dir: Path = REPO_ROOT / "frontend"
    load_bundled_vehicles: bool = True
    recovery: Literal["resume", "fail"] = "resume"
    #: how many times a job interrupted by restarts is started again before it is failed
    max_job_attempts: int = 3
    #: a running job whose worker reports nothing for this long is failed as lost (s)
    job_stall_s: float = 600.0
    #: the longest a direct solve may take inside a POST /api/compensations before it answers 202
    direct_wait_s: float = 60.0
    #: how long a checked bearer token is trusted without asking the database again (s)
    token_cache_s: float = 5.0
    #: after start, exempt the long-lived objects from full garbage collections (gc.freeze): they
    #: otherwise stall requests every few seconds; and collect young objects less often. Tests that
    #: build many apps in one process turn it off
    gc_freeze: bool = True
    #: print the generated first admin token (the CLI turns this off for tests)
    print_first_token: bool = True

    @property
    def is_embedded(self) -> bool:
        """True when the service uses its own SQLite file (no database URL given)."""
        return self.database_url is None

    def resolved_database_url(self) -> str:
        if self.database_url:
            return self.database_url
        return f"sqlite:///{(self.data_dir / 'windcomp.sqlite3').resolve()}"

    def executor_kind(self) -> Literal["process", "dask", "inline"]:
        if self.executor is not None:
            return self.executor
        return "dask" if self.dask_scheduler else "process"
