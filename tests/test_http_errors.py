"""Errors are ordinary responses: an unhandled exception is a logged 500 that leaves the
keep-alive connection usable (checked against a real uvicorn process with ``http.client``), and
an unavailable dependency -- the database, the job queue, a full disk -- is a 503 with
``Retry-After`` and a body naming it."""

from __future__ import annotations

import errno
import http.client
import json
import sqlite3
import subprocess
import sys
import uuid

import psycopg
import pytest
import redis
from fastapi.testclient import TestClient
from sqlalchemy.exc import DBAPIError, IntegrityError, InterfaceError, OperationalError
from sqlalchemy.exc import TimeoutError as PoolTimeout

from app.api.errors import outage_of
from app.core.config import Settings
from app.db.migrate import upgrade_database
from app.main import create_app
from tests.faults import REPO, free_port, service_environment, wait_for


@pytest.fixture
def uvicorn_app(tmp_path):
    """The error app (``tests.error_app``) under ``uvicorn``: its port."""
    url = f"sqlite:///{tmp_path / f'errors-{uuid.uuid4().hex[:8]}.db'}"
    upgrade_database(url)
    port = free_port()
    env = service_environment(UKC_DATABASE_URL=url, UKC_DATA_DIR=str(tmp_path),
                              UKC_LOG_LEVEL="critical")
    log = open(tmp_path / "uvicorn.log", "wb")  # noqa: SIM115 - closed below
    server = subprocess.Popen([sys.executable, "-m", "uvicorn", "tests.error_app:create",
                               "--factory", "--host", "127.0.0.1", "--port", str(port)],
                              cwd=REPO, env=env, stdout=log, stderr=log)
    try:
        wait_for(lambda: _answers(port), what="uvicorn to answer")
        yield port
    finally:
        server.terminate()
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()
        log.close()


def _answers(port: int) -> bool:
    try:
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
        connection.request("GET", "/healthz")
        ok = connection.getresponse().status == 200
        connection.close()
        return ok
    except OSError:
        return False


def test_requests_after_a_500_on_one_keep_alive_connection_all_succeed(uvicorn_app):
    connection = http.client.HTTPConnection("127.0.0.1", uvicorn_app, timeout=30)
    statuses = []
    for round_ in range(100):
        connection.request("GET", "/test/boom", headers={"X-Request-ID": f"boom-{round_}"})
        response = connection.getresponse()
        body = json.loads(response.read())
        assert response.status == 500
        assert body == {"detail": [{"field": "", "type": "internal",
                                    "reason": f"internal error (request id boom-{round_})"}]}
        assert (response.getheader("Connection") or "").lower() != "close"
        for _ in range(3):  # the same connection: never reset, never closed
            connection.request("GET", "/healthz")
            response = connection.getresponse()
            response.read()
            statuses.append(response.status)
    connection.close()
    assert statuses == [200] * 300


@pytest.mark.parametrize("path, retry_after, reason", [
    ("/test/database-down", "5", "the database is unavailable: database is locked"),
    ("/test/disk-full", "30", "the database is unavailable: the disk is full"),
])
def test_an_outage_is_503_with_retry_after_on_a_kept_connection(uvicorn_app, path, retry_after,
                                                                reason):
    connection = http.client.HTTPConnection("127.0.0.1", uvicorn_app, timeout=30)
    for _ in range(20):
        connection.request("GET", path)
        response = connection.getresponse()
        body = json.loads(response.read())
        assert response.status == 503
        assert response.getheader("Retry-After") == retry_after
        assert body["detail"][0]["type"] == "unavailable"
        assert body["detail"][0]["reason"].startswith(reason), body
        connection.request("GET", "/healthz")
        response = connection.getresponse()
        response.read()
        assert response.status == 200
    connection.close()


def _sa(orig: BaseException, kind=OperationalError) -> DBAPIError:
    return kind("SELECT 1", {}, orig)


@pytest.mark.parametrize("exc, dependency", [
    (_sa(sqlite3.OperationalError("database or disk is full")), "database"),
    (_sa(sqlite3.OperationalError("database is locked")), "database"),
    (_sa(sqlite3.OperationalError("attempt to write a readonly database")), "database"),
    (_sa(psycopg.OperationalError("connection refused")), "database"),
    (_sa(psycopg.OperationalError("terminating connection due to administrator command")),
     "database"),
    (_sa(psycopg.InterfaceError("the connection is closed"), InterfaceError), "database"),
    (PoolTimeout("QueuePool limit of size 5 overflow 10 reached"), "database"),
    (redis.ConnectionError("Error 111 connecting to 127.0.0.1:6379"), "job queue"),
    (redis.TimeoutError("Timeout reading from socket"), "job queue"),
    (sqlite3.OperationalError("database is locked"), "job queue"),  # huey's SQLite queue
    (OSError(errno.ENOSPC, "No space left on device"), "database"),
])
def test_outages_are_recognised(exc, dependency):
    outage = outage_of(exc)
    assert outage is not None and outage.dependency == dependency


@pytest.mark.parametrize("exc", [
    RuntimeError("kaboom"),
    _sa(sqlite3.OperationalError("no such table: jobs")),  # a bug, not an outage
    _sa(sqlite3.IntegrityError("UNIQUE constraint failed"), IntegrityError),
    OSError(errno.EACCES, "Permission denied"),
    ValueError("bad"),
])
def test_bugs_are_not_outages(exc):
    assert outage_of(exc) is None


def test_an_exception_wrapped_in_a_group_or_a_cause_is_recognised():
    try:
        try:
            raise redis.ConnectionError("refused")
        except redis.ConnectionError as inner:
            raise RuntimeError("enqueue failed") from inner
    except RuntimeError as outer:
        assert outage_of(outer).dependency == "job queue"
    group = ExceptionGroup("task group", [ValueError("x"), _sa(
        psycopg.OperationalError("server closed the connection unexpectedly"))])
    assert outage_of(group).dependency == "database"


def test_a_queue_outage_from_a_route_is_503_in_process(tmp_path):
    url = f"sqlite:///{tmp_path / 'in-process.db'}"
    upgrade_database(url)
    app = create_app(Settings(database_url=url, data_dir=tmp_path, rate_limit_per_minute=0))

    @app.get("/test/queue-down")
    def queue_down() -> dict:
        raise redis.ConnectionError("Error 111 connecting to 127.0.0.1:6379. Connection refused.")

    response = TestClient(app).get("/test/queue-down")  # raise_server_exceptions: not raised
    assert response.status_code == 503
    assert response.headers["Retry-After"] == "5"
    assert response.json()["detail"][0]["reason"].startswith(
        "the job queue is unavailable: Error 111")
