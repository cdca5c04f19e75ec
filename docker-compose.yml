# The service at scale: the API and job workers on PostgreSQL, with Redis as the job queue (and
# the store of the rate limits, shared by every API replica).
# Scale the workers with `docker compose up --scale worker=4`.
#
# Secrets are not in this file: compose reads them from `.env` beside it (copy `.env.example`
# to `.env`, which git ignores, and set every value), or from the environment, or from the
# file given by `docker compose --env-file FILE`. Compose refuses to start without them.
x-ukc-environment: &ukc-environment
  UKC_DATABASE_URL: "postgresql+psycopg://ukc:${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD in .env (see .env.example)}@postgres:5432/ukc"
  UKC_QUEUE_URL: redis://redis:6379/0
  UKC_API_KEYS: "${UKC_API_KEYS:?set UKC_API_KEYS in .env (see .env.example)}"
  # reverse proxies whose X-Forwarded-For is trusted (empty: none; see .env.example)
  UKC_FORWARDED_ALLOW_IPS: "${UKC_FORWARDED_ALLOW_IPS:-}"

services:
  api:
    build: .
    environment:
      <<: *ukc-environment
      UKC_WORKERS: "0"
    ports:
      - "8000:8000"
    # health check: the image's (GET /healthz)
    depends_on:
      postgres:
        condition: service_healthy
      redis:
        condition: service_healthy
    restart: unless-stopped
  worker:
    build: .
    command: ["ukc", "worker"]
    environment:
      <<: *ukc-environment
    # not the image's HTTP check (a worker serves no HTTP): healthy while a worker process of
    # this container has beaten in the `workers` table within UKC_JOB_STALE_S
    healthcheck:
      test: ["CMD", "ukc", "worker", "--check"]
      interval: 30s
      timeout: 10s
      start_period: 60s
      retries: 3
    # migrations are serialised (an advisory lock): the worker may migrate beside the API
    depends_on:
      postgres:
        condition: service_healthy
      redis:
        condition: service_healthy
    restart: unless-stopped
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: ukc
      POSTGRES_PASSWORD: "${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD in .env (see .env.example)}"
      POSTGRES_DB: ukc
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U ukc"]
      interval: 5s
      retries: 10
    restart: unless-stopped
  redis:
    image: redis:7
    # the append-only file lives in /data, a named volume: queued job ids survive a restart
    command: ["redis-server", "--appendonly", "yes", "--dir", "/data"]
    volumes:
      - redisdata:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      retries: 10
    restart: unless-stopped
volumes:
  pgdata:
  redisdata:
