# windcomp: the API with its console, and (same image) the Dask scheduler and workers.
# Configured by environment variables only (see app/config.py and docker-compose.yml).
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    WINDCOMP_DATA_DIR=/data \
    NUMBA_CACHE_DIR=/var/cache/windcomp/numba

RUN useradd --create-home --uid 10001 windcomp \
    && mkdir -p /data /var/cache/windcomp/numba \
    && chown windcomp:windcomp /data /var/cache/windcomp/numba

WORKDIR /srv/windcomp
# The dependencies first (a layer that survives edits of the code), then the project itself.
COPY pyproject.toml README.md ./
RUN mkdir app && touch app/__init__.py && pip install . && pip uninstall -y windcomp && rm -rf app build
COPY app ./app
COPY alembic ./alembic
COPY alembic.ini ./
COPY vehicles ./vehicles
COPY frontend ./frontend
# Editable, so that the service finds alembic/, vehicles/ and frontend/ beside the package. The
# kernels are compiled here, into NUMBA_CACHE_DIR, so that no container compiles on its first job.
RUN pip install --no-deps -e . \
    && python -m app.warmup \
    && chown -R windcomp:windcomp /var/cache/windcomp

USER windcomp
VOLUME ["/data"]
EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=60s --retries=3 \
    CMD python -c "import urllib.request, sys; sys.exit(urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=4).status != 200)"
CMD ["windcomp", "serve", "--host", "0.0.0.0", "--port", "8000"]
