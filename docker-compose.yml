# windcomp with PostgreSQL and a Dask cluster. Everything is configured by environment variables:
#   WINDCOMP_ADMIN_TOKEN  (required) the first admin bearer token, e.g. `openssl rand -hex 32`
#   POSTGRES_PASSWORD     (default: windcomp) the database password
#   WINDCOMP_PORT         (default: 8000) the port the console and API are published on
#   DASK_WORKERS          (default: 2) how many worker containers run simulation jobs
# Start: WINDCOMP_ADMIN_TOKEN=... docker compose up -d --build ; then open http://localhost:8000/
name: windcomp

x-windcomp-image: &windcomp-image
  build: .
  image: windcomp:latest
  restart: unless-stopped

services:
  db:
    image: postgres:16
    restart: unless-stopped
    environment:
      POSTGRES_USER: windcomp
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-windcomp}
      POSTGRES_DB: windcomp
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U windcomp -d windcomp"]
      interval: 5s
      timeout: 5s
      retries: 20

  scheduler:
    <<: *windcomp-image
    command: ["dask", "scheduler", "--host", "0.0.0.0", "--port", "8786", "--dashboard-address", ":8787"]
    healthcheck:
      test: ["CMD", "python", "-c", "import socket; socket.create_connection(('127.0.0.1', 8786), 3)"]
      interval: 5s
      timeout: 5s
      retries: 20

  worker:
    <<: *windcomp-image
    # One job at a time per worker container: a table is already a batch of trajectories that
    # keeps a core busy. Jobs reach the database with the URL the API gives them.
    command: ["dask", "worker", "tcp://scheduler:8786", "--nworkers", "1", "--nthreads", "1",
              "--memory-limit", "2GiB"]
    deploy:
      replicas: ${DASK_WORKERS:-2}
    depends_on:
      scheduler:
        condition: service_healthy

  api:
    <<: *windcomp-image
    environment:
      WINDCOMP_DATABASE_URL: postgresql+psycopg://windcomp:${POSTGRES_PASSWORD:-windcomp}@db:5432/windcomp
      WINDCOMP_DASK_SCHEDULER: tcp://scheduler:8786
      WINDCOMP_ADMIN_TOKEN: ${WINDCOMP_ADMIN_TOKEN:?set WINDCOMP_ADMIN_TOKEN to the first admin token}
    ports:
      - "${WINDCOMP_PORT:-8000}:8000"
    depends_on:
      db:
        condition: service_healthy
      scheduler:
        condition: service_healthy

volumes:
  pgdata:
