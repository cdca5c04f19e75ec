"""Shared fixtures: databases nobody else uses (a SQLite file, or a fresh PostgreSQL schema)
and applications on them.

PostgreSQL cases run when ``UKC_TEST_POSTGRES_URL`` points at a server (e.g.
``postgresql+psycopg://postgres@127.0.0.1:5432/test``) and are skipped, saying so, otherwise.
Each gets a schema of its own, created for the test and put first on the ``search_path``
through the connection options, dropped afterwards, so parallel or repeated runs never meet.
"""

from __future__ import annotations

import os
import uuid

import pytest
from fastapi.testclient import TestClient

from app.core.config import Settings
from app.db.engine import dispose_engines, make_engine, normalize_url
from app.db.migrate import upgrade_database
from app.main import create_app

BACKENDS = ["sqlite", pytest.param("postgresql", marks=pytest.mark.postgres)]


@pytest.fixture(params=BACKENDS)
def database_url(request, tmp_path):
    """A database nobody else uses: a SQLite file, or a fresh PostgreSQL schema."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / f'ukc-{uuid.uuid4().hex[:8]}.db'}"
        dispose_engines()
        return
    server_url = os.environ.get("UKC_TEST_POSTGRES_URL")
    if not server_url:
        pytest.skip("UKC_TEST_POSTGRES_URL not set: PostgreSQL suite skipped")
    schema = f"ukc_test_{uuid.uuid4().hex[:16]}"
    admin = make_engine(server_url)
    with admin.begin() as connection:
        connection.exec_driver_sql(f'CREATE SCHEMA "{schema}"')
    url = normalize_url(server_url).update_query_dict({"options": f"-csearch_path={schema}"})
    try:
        yield url.render_as_string(hide_password=False)
    finally:
        dispose_engines()
        with admin.begin() as connection:
            connection.exec_driver_sql(f'DROP SCHEMA "{schema}" CASCADE')
        admin.dispose()


def make_client(database_url: str, tmp_path, api_keys: str = "", **overrides) -> TestClient:
    """A client of a service on ``database_url``; rate limits and job quotas are off unless
    ``overrides`` set them (the tests that queue many jobs never run them), and the inline
    request budget is a hang guard (the estimate alone decides inline or job, whatever the
    machine's speed) unless a test sets it."""
    upgrade_database(database_url)
    for name in ("rate_limit_per_minute", "quota_jobs", "quota_cases"):
        overrides.setdefault(name, 0)
    overrides.setdefault("inline_budget_s", 1800.0)
    settings = Settings(api_keys=api_keys, database_url=database_url, data_dir=tmp_path,
                        **overrides)
    return TestClient(create_app(settings))


@pytest.fixture
def client(database_url, tmp_path):
    return make_client(database_url, tmp_path)


@pytest.fixture
def keyed_client(database_url, tmp_path):
    return make_client(database_url, tmp_path, api_keys="r-key:read,c-key:compute,a-key:admin")
