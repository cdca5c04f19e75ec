"""The job system with real worker processes, on SQLite or PostgreSQL and on the SQLite or the
Redis queue: at-least-once delivery, stale-heartbeat recovery after kill -9, exclusive claims,
bounded retries, cancellation, and `ukc serve` shutting down its workers cleanly."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
import urllib.request
import uuid

import pytest
from sqlalchemy import func, select

from app.core.config import Settings
from app.db.engine import get_engine, session_scope
from app.db.migrate import upgrade_database
from app.jobs.queue import get_queue
from app.jobs.service import cancel_job, enqueue_lost_jobs, submit_job
from app.jobs.worker import run_worker
from app.models import Job

REDIS_URL = os.environ.get("UKC_TEST_REDIS_URL", "")
QUEUES = ["sqlite", pytest.param("redis", marks=pytest.mark.redis)]


@pytest.fixture(params=QUEUES)
def settings(request, database_url, tmp_path):
    if request.param == "redis":
        if not REDIS_URL:
            pytest.skip("UKC_TEST_REDIS_URL not set: Redis suite skipped")
        queue_url = REDIS_URL
    else:
        queue_url = f"sqlite:///{tmp_path / 'queue.db'}"
    upgrade_database(database_url)
    return Settings(database_url=database_url, queue_url=queue_url, data_dir=tmp_path,
                    queue_name=f"ukc-test-{uuid.uuid4().hex[:10]}", job_heartbeat_s=0.3,
                    job_stale_s=1.5, log_level="warning")


def environment(settings: Settings) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("UKC_")}
    env.update({"UKC_DATABASE_URL": settings.database_url, "UKC_QUEUE_URL": settings.queue_url,
                "UKC_QUEUE_NAME": settings.queue_name, "UKC_DATA_DIR": str(settings.data_dir),
                "UKC_JOB_HEARTBEAT_S": str(settings.job_heartbeat_s),
                "UKC_JOB_STALE_S": str(settings.job_stale_s), "UKC_LOG_LEVEL": "warning"})
    return env


def start_worker(settings: Settings) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "app.cli", "worker"], env=environment(settings),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def job(settings: Settings, job_id: str) -> Job:
    with session_scope(get_engine(settings)) as session:
        return session.get(Job, job_id)


def wait_for(predicate, timeout_s: float = 60.0, interval_s: float = 0.1):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval_s)
    raise AssertionError("timed out waiting")


def submit(settings: Settings, payload: dict, max_attempts: int = 3) -> str:
    return submit_job(get_engine(settings), get_queue(settings), "probe", payload,
                      max_attempts=max_attempts)["id"]


def stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()


def test_kill_9_mid_job_finishes_on_another_attempt(settings):
    job_id = submit(settings, {"seconds": 4.0, "steps": 40})
    first = start_worker(settings)
    try:
        wait_for(lambda: job(settings, job_id).progress > 0.15)
        assert job(settings, job_id).status == "running"
        first.send_signal(signal.SIGKILL)
        first.wait(timeout=10)
        second = start_worker(settings)
        try:
            done = wait_for(lambda: job(settings, job_id).status == "done" and
                            job(settings, job_id), timeout_s=900)
        finally:
            stop(second)
    finally:
        stop(first)
    assert done.attempts == 2
    assert done.progress == 1.0
    with session_scope(get_engine(settings)) as session:
        stored = session.execute(select(Job.result).where(Job.id == job_id)).scalar_one()
        assert stored["attempt"] == 2  # the result of the finishing attempt, stored once
        assert session.execute(select(func.count()).select_from(Job)).scalar_one() == 1


def test_two_workers_never_run_the_same_job(settings):
    ids = [submit(settings, {"seconds": 0.3, "steps": 3}) for _ in range(8)]
    queue = get_queue(settings)
    for job_id in ids[:4]:
        queue.put(job_id)  # duplicate deliveries must do nothing
    workers = [start_worker(settings), start_worker(settings)]
    try:
        wait_for(lambda: all(job(settings, i).status == "done" for i in ids), timeout_s=900)
    finally:
        for w in workers:
            stop(w)
    finished = [job(settings, i) for i in ids]
    assert all(j.attempts == 1 for j in finished)
    assert len({j.worker_id for j in finished}) == 2  # both workers took jobs


def test_a_job_that_always_fails_ends_failed_with_its_error(settings):
    job_id = submit(settings, {"seconds": 0.0, "steps": 1, "fail": True,
                               "fail_message": "the probe's deliberate failure"},
                    max_attempts=2)
    stop_event = threading.Event()
    thread = threading.Thread(target=run_worker, args=(settings, stop_event), daemon=True)
    thread.start()
    try:
        failed = wait_for(lambda: job(settings, job_id).status == "failed" and
                          job(settings, job_id), timeout_s=30)
    finally:
        stop_event.set()
        thread.join(timeout=10)
    assert failed.attempts == 2
    assert "the probe's deliberate failure" in failed.error


def test_cancel_queued_and_running_jobs(settings):
    engine = get_engine(settings)
    queued = submit(settings, {"seconds": 0.1})
    assert cancel_job(engine, queued)["status"] == "cancelled"
    running = submit(settings, {"seconds": 20.0, "steps": 200})
    stop_event = threading.Event()
    thread = threading.Thread(target=run_worker, args=(settings, stop_event), daemon=True)
    thread.start()
    try:
        wait_for(lambda: job(settings, running).status == "running")
        assert cancel_job(engine, running)["cancel_requested"] is True
        cancelled = wait_for(lambda: job(settings, running).status == "cancelled" and
                             job(settings, running), timeout_s=10)
    finally:
        stop_event.set()
        thread.join(timeout=10)
    assert cancelled.progress < 0.5
    assert job(settings, queued).attempts == 0  # never started


def test_jobs_api(settings, tmp_path):
    from fastapi.testclient import TestClient

    from app.main import create_app

    client = TestClient(create_app(settings.model_copy(update={"rate_limit_per_minute": 0})))
    job_id = submit(settings, {"seconds": 0.1})
    listed = client.get("/v1/jobs?status=queued").json()
    assert listed["total"] == 1 and listed["items"][0]["id"] == job_id
    assert client.get(f"/v1/jobs/{job_id}").json()["status"] == "queued"
    assert client.delete(f"/v1/jobs/{job_id}").json()["status"] == "cancelled"
    assert client.get("/v1/jobs/unknown").status_code == 404
    assert client.get("/readyz").json()["queue"] == "ok"


def test_serve_runs_a_worker_and_stops_everything_on_sigterm(settings, tmp_path):
    port = 18000 + os.getpid() % 1000
    env = {**environment(settings), "UKC_PORT": str(port), "UKC_WORKERS": "1"}
    server = subprocess.Popen([sys.executable, "-m", "app.cli", "serve"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for(lambda: _healthy(port), timeout_s=60)
        job_id = submit(settings, {"seconds": 0.2, "steps": 2})
        wait_for(lambda: job(settings, job_id).status == "done", timeout_s=900)
        children = _children(server.pid)
        assert children, "ukc serve started no worker process"
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=40)
        wait_for(lambda: not any(_running(pid) for pid in children), timeout_s=20)
    finally:
        stop(server)


def _healthy(port: int) -> bool:
    try:
        return urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=1).status == 200
    except OSError:
        return False


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True,
                         text=True).stdout
    return [int(p) for p in out.split()]


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().split()[2] != "Z"
    except FileNotFoundError:
        return False


# --- delivery: the job table is the truth, whatever happened to the queue ----------------------

class DownQueue:
    """A queue that cannot be reached."""

    def put(self, job_id: str) -> None:
        raise ConnectionError("the queue is down")

    def pending(self) -> int:
        raise ConnectionError("the queue is down")


def test_a_job_submitted_while_the_queue_is_down_is_stored_and_enqueued_later(settings):
    engine, queue = get_engine(settings), get_queue(settings)
    out = submit_job(engine, DownQueue(), "probe", {"seconds": 0.0})
    assert out["status"] == "queued" and "unreachable" in out["message"]
    stored = job(settings, out["id"])
    assert stored.status == "queued" and stored.enqueued_at is None
    with pytest.raises(ConnectionError):
        enqueue_lost_jobs(engine, DownQueue(), reenqueue_after_s=3600)
    assert enqueue_lost_jobs(engine, queue, reenqueue_after_s=3600) == [out["id"]]
    assert queue.take() == out["id"]
    assert job(settings, out["id"]).enqueued_at is not None
    assert job(settings, out["id"]).message is None
    assert enqueue_lost_jobs(engine, queue, reenqueue_after_s=3600) == []


def test_the_sweep_refills_a_queue_that_lost_its_messages_and_leaves_a_full_one_alone(settings):
    engine, queue = get_engine(settings), get_queue(settings)
    ids = [submit(settings, {"seconds": 0.0}) for _ in range(3)]
    assert enqueue_lost_jobs(engine, queue, reenqueue_after_s=0) == []  # each has its message
    assert queue.pending() == 3
    queue.huey.flush()  # the queue forgets everything (a Redis restarted empty)
    assert enqueue_lost_jobs(engine, queue, reenqueue_after_s=3600) == []  # too recent to tell
    assert sorted(enqueue_lost_jobs(engine, queue, reenqueue_after_s=0)) == sorted(ids)
    assert queue.pending() == 3
    assert enqueue_lost_jobs(engine, queue, reenqueue_after_s=0) == []


def test_the_jobs_of_a_dead_worker_are_requeued_at_once(settings):
    from app.jobs.runner import claim
    from app.jobs.service import requeue_jobs_of_worker

    engine, queue = get_engine(settings), get_queue(settings)
    mine, last, other = (submit(settings, {"seconds": 0.0}, max_attempts=m) for m in (3, 1, 3))
    for job_id, worker in ((mine, "dead"), (last, "dead"), (other, "alive")):
        queue.take()
        assert claim(engine, job_id, worker) is not None
    assert requeue_jobs_of_worker(engine, queue, "dead", "signal 9") == [mine]
    assert job(settings, mine).status == "queued" and "signal 9" in job(settings, mine).message
    assert job(settings, last).status == "failed"  # its only attempt
    assert job(settings, other).status == "running"  # another worker's: untouched
    assert queue.take() == mine


def test_readyz_wants_a_live_worker_when_asked_to(settings):
    from fastapi.testclient import TestClient

    from app.db import repository
    from app.main import create_app

    client = TestClient(create_app(settings.model_copy(update={"rate_limit_per_minute": 0,
                                                               "ready_min_workers": 1})))
    response = client.get("/readyz")
    assert response.status_code == 503 and response.headers["Retry-After"]
    assert response.json()["workers"] == "0 live, 1 required"
    assert response.json()["database"] == "ok"  # it wrote its probe row
    with session_scope(get_engine(settings)) as session:
        repository.beat_worker(session, "worker-1", "here", 1)
    assert client.get("/readyz").json() == {"status": "ready", "database": "ok", "disk": "ok",
                                            "queue": "ok", "workers": "ok", "live_workers": 1}


def test_the_supervisor_backs_off_a_worker_that_keeps_dying(settings, monkeypatch):
    from app.jobs import supervisor as supervision

    class Dead:
        pid, returncode = 4242, 1

        def poll(self):
            return 1

    clock = [1000.0]
    monkeypatch.setattr(supervision.time, "monotonic", lambda: clock[0])
    boss = supervision.WorkerSupervisor(settings.model_copy(
        update={"worker_restart_max_s": 4.0}), 1)
    spawned = []

    def spawn(slot):
        spawned.append(clock[0])
        slot.worker_id, slot.process, slot.started, slot.restart_at = \
            f"w{len(spawned)}", Dead(), clock[0], None

    monkeypatch.setattr(boss, "_spawn", spawn)
    spawn(boss.slots[0])
    delays = []
    for _ in range(5):
        boss._check(boss.slots[0])  # finds it dead: schedules the restart
        slot = boss.slots[0]
        delays.append(slot.restart_at - clock[0])
        clock[0] = slot.restart_at
        boss._check(slot)  # restarts it
    assert delays == [0.5, 1.0, 2.0, 4.0, 4.0]
    assert len(spawned) == 6 and boss.restarts == 5
    clock[0] += supervision.HEALTHY_AFTER_S  # a child that lived long starts the back-off anew
    boss._check(boss.slots[0])
    assert boss.slots[0].restart_at - clock[0] == 0.5


def test_each_job_kind_names_the_module_that_registers_its_task():
    from app.jobs import tasks

    registered = dict(tasks.load_tasks())
    assert set(registered) - {"probe"} == set(tasks.TASK_MODULES)
    for kind, module in tasks.TASK_MODULES.items():
        assert registered[kind].__module__ == module


def test_a_starting_worker_imports_no_solver_until_its_first_job():
    """A new or replaced worker beats (and is counted ready) within the time of its own
    imports: the solver's (numpy, scipy, xarray) wait for a job that needs them."""
    code = ("import sys\nimport app.cli\nfrom app.jobs import worker, runner, service, queue\n"
            "from app.db import engine\n"
            "print(sorted(m for m in ('numpy', 'scipy', 'xarray') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=600, check=True)  # a hang guard only
    assert out.stdout.strip() == "[]", out.stdout + out.stderr
