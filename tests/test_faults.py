"""Fault injection against real processes (`ukc serve`, its worker children, Redis, PostgreSQL),
on the embedded default (SQLite + the SQLite queue) and on PostgreSQL + Redis.  Every case
asserts that nothing is lost (every stored job ends done) and nothing is run twice (each job
finished once, by one attempt unless a worker was killed under it, its result stored once).

The PostgreSQL + Redis cases run when ``UKC_TEST_POSTGRES_URL`` and ``UKC_TEST_REDIS_URL`` are
set; the Redis they restart is a private ``redis-server`` on a free port, and the database the
"database stopped" case stops is a private PostgreSQL cluster (made with ``initdb``), so the
shared servers are never touched.  Timings are printed (run with ``-s`` to see them), never
asserted: every wait is a hang guard.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from sqlalchemy import select
from sqlalchemy.orm import undefer

from app.core.config import Settings
from app.db.engine import dispose_engines, get_engine, session_scope
from app.db.migrate import upgrade_database
from app.jobs.queue import get_queue
from app.jobs.service import submit_job
from app.models import Job, Worker
from app.schemas.encounter import ENCOUNTER_EXAMPLE
from tests.faults import (
    HANG_GUARD_S,
    KeepAliveLoad,
    PostgresServer,
    RedisServer,
    Serve,
    can_run_postgres,
    process_state,
    service_environment,
    wait_for,
)

POSTGRES_URL = os.environ.get("UKC_TEST_POSTGRES_URL", "")
REDIS_URL = os.environ.get("UKC_TEST_REDIS_URL", "")
STACKS = ["embedded", pytest.param("postgres_redis", marks=[pytest.mark.postgres,
                                                             pytest.mark.redis])]

pytestmark = pytest.mark.slow


def batch_body(separation_m: float = 200.0) -> dict:
    return {"cases": [{**ENCOUNTER_EXAMPLE, "separation_m": separation_m}]}


@dataclass
class Stack:
    """A database and a queue to break: ``queue_down``/``queue_up``/``queue_lost``."""

    name: str
    data_dir: Path
    database_url: str
    queue_url: str
    redis: RedisServer | None = None
    lock: sqlite3.Connection | None = None
    timings: dict = field(default_factory=dict)

    def settings(self, **overrides) -> Settings:
        return Settings(database_url=self.database_url, queue_url=self.queue_url,
                        data_dir=self.data_dir, queue_name="ukc-faults", log_level="warning",
                        **overrides)

    def env(self, **ukc) -> dict[str, str]:
        values = {"UKC_DATABASE_URL": self.database_url, "UKC_QUEUE_URL": self.queue_url,
                  "UKC_QUEUE_NAME": "ukc-faults", "UKC_DATA_DIR": str(self.data_dir),
                  "UKC_JOB_HEARTBEAT_S": "0.5", "UKC_JOB_STALE_S": "5",
                  "UKC_JOB_REENQUEUE_S": "2"}
        values.update(ukc)
        return service_environment(**values)

    def queue_down(self) -> None:
        """Redis: killed.  SQLite queue: an exclusive lock held on its file (every put and
        take fails after huey's busy timeout)."""
        if self.redis is not None:
            self.redis.kill()
            return
        self.lock = sqlite3.connect(self.data_dir / "queue.db", isolation_level=None,
                                    timeout=30)
        self.lock.execute("BEGIN EXCLUSIVE")

    def queue_up(self) -> None:
        if self.redis is not None:
            self.redis.start()
            return
        self.lock.execute("ROLLBACK")
        self.lock.close()
        self.lock = None

    def queue_lost(self) -> None:
        """Redis: killed and restarted empty.  SQLite queue: every message deleted."""
        if self.redis is not None:
            self.redis.restart_empty()
            return
        connection = sqlite3.connect(self.data_dir / "queue.db", timeout=30)
        with connection:
            connection.execute("DELETE FROM task")
        connection.close()


@pytest.fixture(params=STACKS)
def stack(request, database_url, tmp_path):
    if request.param == "postgres_redis":
        if not (POSTGRES_URL and REDIS_URL):
            pytest.skip("UKC_TEST_POSTGRES_URL and UKC_TEST_REDIS_URL not both set: "
                        "PostgreSQL + Redis fault suite skipped")
        if database_url.startswith("sqlite"):
            pytest.skip("the PostgreSQL + Redis stack runs on the PostgreSQL database")
        redis = RedisServer(tmp_path)
        redis.start()
        made = Stack("postgres_redis", tmp_path, database_url, redis.url, redis=redis)
    else:
        if not database_url.startswith("sqlite"):
            pytest.skip("the embedded stack runs on SQLite")
        made = Stack("embedded", tmp_path, database_url,
                     f"sqlite:///{tmp_path / 'queue.db'}")
        redis = None
    upgrade_database(made.database_url)
    try:
        yield made
    finally:
        if made.lock is not None:
            made.lock.close()
        if redis is not None:
            redis.kill()
        dispose_engines()


def jobs(settings: Settings, ids: list[str]) -> list[Job]:
    with session_scope(get_engine(settings)) as session:
        return list(session.scalars(select(Job).options(undefer(Job.result))
                                    .where(Job.id.in_(ids))))


def all_done(settings: Settings, ids: list[str]) -> bool:
    found = jobs(settings, ids)
    failed = [j for j in found if j.status in ("failed", "cancelled")]
    assert not failed, [(j.id, j.status, j.error) for j in failed]
    return len(found) == len(ids) and all(j.status == "done" for j in found)


def submit_probes(settings: Settings, count: int, seconds: float = 0.2) -> list[str]:
    engine, queue = get_engine(settings), get_queue(settings)
    return [submit_job(engine, queue, "probe", {"seconds": seconds, "steps": 2})["id"]
            for _ in range(count)]


def started(serve: Serve) -> Serve:
    try:
        return serve.start()
    except Exception:
        serve.stop()
        raise


# --- 1. queued jobs are never lost -------------------------------------------------------------

def test_jobs_queued_when_the_queue_lost_its_messages_all_run_once(stack, tmp_path):
    """Five jobs queued behind a running one when the queue loses every message (Redis
    killed and restarted empty under the connected worker; the SQLite queue's rows deleted).
    The worker runs all six, each once: the queued ones are re-enqueued from the job table."""
    settings = stack.settings()
    serve = started(Serve(stack.env(UKC_WORKERS="1"), tmp_path / "serve.log"))
    try:
        [busy] = submit_probes(settings, 1, seconds=2.0)
        wait_for(lambda: jobs(settings, [busy])[0].status == "running", what="a job running")
        ids = [busy, *submit_probes(settings, 5)]
        stack.queue_lost()
        lost = time.monotonic()
        assert get_queue(settings).pending() == 0
        wait_for(lambda: all_done(settings, ids), what="every job done")
        print(f"\n[{stack.name}] queue lost with 5 jobs queued: all done "
              f"{time.monotonic() - lost:.1f} s later")
        assert "re-enqueued lost jobs" in serve.log()
    finally:
        serve.stop()
    finished = jobs(settings, ids)
    assert [j.attempts for j in finished] == [1] * len(ids)  # nothing run twice
    assert all(j.result["attempt"] == 1 for j in finished)


def test_submissions_while_the_queue_is_down_are_stored_and_run_once(stack, tmp_path):
    """The queue down while batches are submitted over HTTP: each is answered 202 and stored
    (marked never enqueued), `/readyz` says the queue is not ready; once the queue is back
    every one runs, once."""
    settings = stack.settings()
    serve = started(Serve(stack.env(UKC_WORKERS="1"), tmp_path / "serve.log"))
    try:
        stack.queue_down()
        try:
            answers = [serve.post("/v1/batches", batch_body(150.0 + 10 * i)) for i in range(3)]
            ready_status, ready = serve.get("/readyz")
        finally:
            stack.queue_up()
        assert [status for status, _ in answers] == [202, 202, 202], [a for _, a in answers]
        ids = [answer["id"] for _, answer in answers]
        assert ready_status == 503 and ready["queue"] != "ok", ready
        assert "retry-after" in ready["_headers"]
        print(f"\n[{stack.name}] queue down: 3 submissions answered 202, /readyz 503 "
              f"(queue: {ready['queue']})")
        t0 = time.monotonic()
        wait_for(lambda: all_done(settings, ids), what="every batch done")
        print(f"[{stack.name}] all done {time.monotonic() - t0:.1f} s after the queue was back")
    finally:
        serve.stop()
    finished = jobs(settings, ids)
    assert [j.attempts for j in finished] == [1, 1, 1]
    with session_scope(get_engine(settings)) as session:
        assert session.scalar(select(Job.id).where(Job.id.not_in(ids))) is None  # no extra row


# --- 2. a dead worker is replaced --------------------------------------------------------------

def test_a_worker_killed_mid_job_is_replaced_and_its_job_done_once(stack, tmp_path):
    """SIGKILL of the worker child of `ukc serve` while it runs a job: the child is reaped (no
    zombie), replaced, its job re-queued at once (not after the 120 s stale-heartbeat limit)
    and done once on the second attempt; `/readyz` is not ready while no worker lives."""
    settings = stack.settings()
    serve = started(Serve(stack.env(UKC_WORKERS="1", UKC_JOB_STALE_S="120"),
                          tmp_path / "serve.log"))
    try:
        wait_for(lambda: serve.get("/readyz")[0] == 200, what="a worker to beat")
        [job_id] = submit_probes(settings, 1, seconds=3.0)
        wait_for(lambda: jobs(settings, [job_id])[0].progress > 0.1, what="the job running")
        [first] = serve.live_children()
        first_worker = jobs(settings, [job_id])[0].worker_id
        os.kill(first, signal.SIGKILL)
        killed = time.monotonic()
        states, restarted = [], None
        while time.monotonic() - killed < HANG_GUARD_S:
            status, _ = serve.get("/readyz")
            states.append(status)
            live = [pid for pid in serve.live_children() if pid != first]
            if live and restarted is None:
                restarted = time.monotonic() - killed
            if live and status == 200:
                break
            time.sleep(0.25)
        replaced = time.monotonic() - killed
        wait_for(lambda: all_done(settings, [job_id]), what="the job done")
        done_after = time.monotonic() - killed
        assert process_state(first) is None, "the killed worker was left a zombie"
        [second] = serve.live_children()
    finally:
        serve.stop()
    [done] = jobs(settings, [job_id])
    print(f"\n[{stack.name}] worker killed: new child {restarted:.1f} s later, beating "
          f"(/readyz 200) {replaced:.1f} s later, job done {done_after:.1f} s later; /readyz "
          f"answered 503 {states.count(503)} times in between")
    assert second != first
    assert 503 in states  # not ready while no live worker
    assert done.attempts == 2 and done.result["attempt"] == 2
    assert done.worker_id != first_worker
    assert "re-queued the dead worker's jobs" in serve.log()  # by the supervisor, at once
    with session_scope(get_engine(settings)) as session:
        assert session.scalar(select(Worker.id).where(Worker.id == first_worker)) is None


# --- 4. outages are 503 with Retry-After -------------------------------------------------------

LOAD = [("GET", "/v1/jobs?limit=1", None), ("POST", "/v1/batches", batch_body()),
        ("GET", "/v1/encounters?limit=1", None), ("GET", "/readyz", None)]


def assert_no_500_nor_reset(report, dependency: str) -> None:
    errors = {code: n for code, n in report.statuses.items() if code >= 500 and code != 503}
    assert not errors, f"5xx other than 503: {errors}"
    assert not report.connection_errors, report.connection_errors[:5]
    assert report.missing_retry_after == 0
    assert set(report.reasons) and all(r.startswith(f"the {dependency} is unavailable")
                                       for r in report.reasons), report.reasons


OUTAGE_S = 20.0
"""How long the database is stopped under load."""


@pytest.mark.postgres
@pytest.mark.redis
def test_the_database_stopped_under_load_is_503_and_recovers(tmp_path):
    """PostgreSQL (a private cluster) stopped for ``OUTAGE_S`` (20 s, issue 16's figure) while
    three keep-alive clients read,
    submit batches and probe `/readyz`: 503 with Retry-After naming the database, no other
    5xx, no reset connection; after the restart the same `ukc serve` (not restarted) answers
    again and every batch answered 202 is done, once."""
    if not (POSTGRES_URL and REDIS_URL):
        pytest.skip("UKC_TEST_POSTGRES_URL and UKC_TEST_REDIS_URL not both set")
    why = can_run_postgres()
    if why:
        pytest.skip(why)
    postgres, redis = PostgresServer(), RedisServer(tmp_path)
    serve = None
    try:
        postgres.start()
        redis.start()
        upgrade_database(postgres.url)
        stack = Stack("postgres_redis", tmp_path, postgres.url, redis.url, redis=redis)
        settings = stack.settings()
        serve = started(Serve(stack.env(UKC_WORKERS="1"), tmp_path / "serve.log"))
        with KeepAliveLoad(serve.port, LOAD, threads=3) as load:
            wait_for(lambda: load.report.statuses[202] >= 2, what="the load running")
            postgres.stop()
            stopped = time.monotonic()
            time.sleep(OUTAGE_S)
            postgres.start()
            restarted = time.monotonic()
            wait_for(lambda: load.report.last_ok_at > restarted, what="answers after restart")
            recovered = load.report.last_ok_at - restarted
            time.sleep(2.0)
        report = load.report
        print(f"\n[postgres] stopped {restarted - stopped:.1f} s: {dict(report.statuses)}, "
              f"connection errors {len(report.connection_errors)}, first success "
              f"{recovered:.1f} s after the restart; 503 reasons {dict(report.reasons)}")
        assert report.statuses[503] > 0
        assert_no_500_nor_reset(report, "database")
        ids = report.submitted
        wait_for(lambda: all_done(settings, ids), what="every batch done")
        with session_scope(get_engine(settings)) as session:
            rows = session.execute(select(Job.id, Job.status)).all()
        assert {job_id for job_id, _ in rows} >= set(ids)
        assert all(status == "done" for _, status in rows)  # nothing lost
    finally:
        if serve is not None:
            serve.stop()
        redis.kill()
        postgres.destroy()
        dispose_engines()


def can_mount_tmpfs() -> str | None:
    if os.geteuid() != 0:
        return "mounting a tmpfs needs root"
    return None


def test_a_full_disk_on_the_embedded_default_is_503_and_not_ready(tmp_path):
    """The embedded default's data directory on a 16 MiB tmpfs, filled up: submissions are 503
    with Retry-After naming the database (its disk full), `/readyz` is 503; no other 5xx and
    no reset.  Space freed, the same `ukc serve` is ready again and runs a batch."""
    why = can_mount_tmpfs()
    if why:
        pytest.skip(why)
    data = tmp_path / "tiny"
    data.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16m", "tmpfs", str(data)],
                             capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.strip()}")
    serve = None
    try:
        stack = Stack("embedded", data, f"sqlite:///{data / 'ukc.db'}",
                      f"sqlite:///{data / 'queue.db'}")
        upgrade_database(stack.database_url)
        settings = stack.settings()
        serve = started(Serve(stack.env(UKC_WORKERS="1"), tmp_path / "serve.log"))
        status, first = serve.post("/v1/batches", batch_body())
        assert status == 202
        wait_for(lambda: all_done(settings, [first["id"]]), what="the first batch done")
        filler = data / "filler"
        with open(filler, "wb") as handle:
            try:
                while True:
                    handle.write(b"\0" * (1 << 16))
                    handle.flush()
            except OSError:
                pass
        with KeepAliveLoad(serve.port, LOAD, threads=2) as load:
            wait_for(lambda: load.report.statuses[503] >= 6, what="503s on the full disk")
            ready_status, ready = serve.get("/readyz")
        report = load.report
        print(f"\n[embedded] disk full: {dict(report.statuses)}, connection errors "
              f"{len(report.connection_errors)}, /readyz {ready_status} {ready}")
        assert ready_status == 503 and ready["disk"] != "ok", ready
        assert "retry-after" in ready["_headers"]
        assert_no_500_nor_reset(report, "database")
        assert all("disk is full" in reason for reason in report.reasons), report.reasons
        filler.unlink()
        wait_for(lambda: serve.get("/readyz")[0] == 200, what="ready after space was freed")
        status, after = serve.post("/v1/batches", batch_body(175.0))
        assert status == 202
        ids = [first["id"], after["id"], *report.submitted]
        wait_for(lambda: all_done(settings, ids), what="every batch done")
    finally:
        if serve is not None:
            serve.stop()
        dispose_engines()
        subprocess.run(["umount", "-l", str(data)], capture_output=True)
