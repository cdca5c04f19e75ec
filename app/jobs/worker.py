"""The worker process: take job ids off the queue and run them, reap stale jobs, re-enqueue
lost ones, and beat in the ``workers`` table.

One job at a time per process (scale out with more processes, on this or other machines,
against the same database and queue).  BLAS is held to one thread per worker process unless
``OPENBLAS_NUM_THREADS`` / ``OMP_NUM_THREADS`` say otherwise.  SIGTERM and SIGINT stop the
worker after the job it is running (a second signal stops it at once; the job is then
re-queued by the reaper when its heartbeat goes stale).  With ``parent_pid`` the worker also
stops when that process is gone (the child of ``ukc serve``).

Every reaper round (``max(UKC_JOB_STALE_S / 3, 1)`` s, and at once when the queue answers again
after an outage) re-queues stale running jobs (``reap_stale_jobs``) and re-enqueues queued jobs
the queue may have lost (``enqueue_lost_jobs``).  A beat thread refreshes the worker's row in
``workers`` every ``UKC_JOB_HEARTBEAT_S`` (``/readyz`` counts live workers); the row is deleted
when the worker stops.
"""

from __future__ import annotations

import os
import signal
import socket
import threading
import time
import uuid

BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def limit_blas_threads() -> None:
    """One BLAS thread unless the environment says otherwise (before numpy is loaded)."""
    for name in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(name, "1")


class WorkerBeat:
    """Refresh this worker's ``workers`` row every ``interval_s`` until stopped, then delete it."""

    def __init__(self, engine, worker_id: str, interval_s: float, log):
        self.engine, self.worker_id, self.interval_s, self.log = engine, worker_id, interval_s, log
        self.stopped = threading.Event()
        self.thread = threading.Thread(target=self.run, name="worker-beat", daemon=True)

    def beat(self) -> None:
        from app.db import repository
        from app.db.engine import session_scope

        with session_scope(self.engine) as session:
            repository.beat_worker(session, self.worker_id, socket.gethostname(), os.getpid())

    def run(self) -> None:
        while True:
            try:
                self.beat()
            except Exception as exc:  # noqa: BLE001 - a missed beat is retried next time
                self.log.warning("worker beat failed", error=f"{type(exc).__name__}: {exc}")
            if self.stopped.wait(self.interval_s):
                return

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        from app.db import repository
        from app.db.engine import session_scope

        self.stopped.set()
        self.thread.join(timeout=10)
        try:
            with session_scope(self.engine) as session:
                repository.remove_worker(session, self.worker_id)
        except Exception as exc:  # noqa: BLE001 - the row goes stale and is pruned later
            self.log.warning("could not remove the worker's row", error=str(exc))


def new_worker_id() -> str:
    """``host:pid:random`` -- unique across machines and restarts."""
    return f"{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:6]}"


def run_worker(settings, stop: threading.Event | None = None, parent_pid: int | None = None,
               max_jobs: int | None = None, worker_id: str | None = None) -> int:
    """Serve jobs until stopped; return the number of jobs run.

    Parameters
    ----------
    settings : Settings
    stop : threading.Event, optional
        Set it to stop the loop (default: SIGTERM/SIGINT set it).
    parent_pid : int, optional
        Stop when this process has gone.
    max_jobs : int, optional
        Stop after this many jobs (tests).
    worker_id : str, optional
        The id written on the jobs it claims and on its ``workers`` row (default
        ``host:pid:random``; ``ukc serve`` names its children so that it knows whose jobs to
        re-queue when one dies).
    """
    limit_blas_threads()
    from app.core.logging import configure_logging, get_logger
    from app.db.engine import get_engine
    from app.jobs.queue import get_queue
    from app.jobs.runner import run_job
    from app.jobs.service import enqueue, enqueue_lost_jobs, reap_stale_jobs

    configure_logging(settings)
    log = get_logger("ukc.worker")
    stop = stop or _signal_stop()
    engine, queue = get_engine(settings), get_queue(settings)
    worker_id = worker_id or new_worker_id()
    log.info("worker started", worker_id=worker_id, pid=os.getpid())
    with WorkerBeat(engine, worker_id, settings.job_heartbeat_s, log):
        ran = _serve_jobs(settings, engine, queue, worker_id, stop, parent_pid, max_jobs, log,
                          run_job=run_job, reap=reap_stale_jobs, sweep=enqueue_lost_jobs,
                          enqueue=enqueue, prune=lambda: prune_dead_workers(engine, settings))
    log.info("worker stopped", worker_id=worker_id, jobs_run=ran)
    return ran


def prune_dead_workers(engine, settings) -> int:
    """Delete the rows of workers silent for ``WORKER_ROW_KEPT_STALE_ROUNDS`` stale periods."""
    from datetime import timedelta

    from app.db import repository
    from app.db.engine import session_scope
    from app.models import utc_now

    with session_scope(engine) as session:
        return repository.prune_workers(session, utc_now() - timedelta(
            seconds=WORKER_ROW_KEPT_STALE_ROUNDS * settings.job_stale_s))


def live_workers_here(settings) -> int:
    """How many workers on this host (``socket.gethostname()``: in a container, the container)
    beat within ``settings.job_stale_s`` — the worker container's health check
    (``ukc worker --check``)."""
    from datetime import timedelta

    from app.db import repository
    from app.db.engine import get_engine, session_scope
    from app.models import utc_now

    with session_scope(get_engine(settings)) as session:
        return repository.count_live_workers(
            session, utc_now() - timedelta(seconds=settings.job_stale_s),
            host=socket.gethostname())


WORKER_ROW_KEPT_STALE_ROUNDS = 10
"""The row of a worker silent for this many ``UKC_JOB_STALE_S`` is deleted (it died unseen)."""


def _serve_jobs(settings, engine, queue, worker_id, stop, parent_pid, max_jobs, log, *, run_job,
                reap, sweep, enqueue, prune) -> int:
    ran, next_reap, idle, queue_was_down = 0, 0.0, 0.05, False
    while not stop.is_set():
        if parent_pid is not None and not _alive(parent_pid):
            log.info("parent process gone: worker stops", parent_pid=parent_pid)
            break
        now = time.monotonic()
        if now >= next_reap:
            for name, step in (
                    ("re-queued stale jobs", lambda: reap(engine, queue, settings.job_stale_s)),
                    ("re-enqueued lost jobs", lambda: sweep(engine, queue,
                                                            settings.job_reenqueue_s)),
                    ("pruned the rows of dead workers", prune)):
                try:
                    done = step()
                    if done:
                        log.warning(name, jobs=done)
                except Exception as exc:  # noqa: BLE001 - the next round tries again
                    log.warning("reaper round failed", step=name,
                                error=f"{type(exc).__name__}: {exc}")
            next_reap = now + max(settings.job_stale_s / 3.0, 1.0)
        try:
            job_id = queue.take()
        except Exception as exc:  # noqa: BLE001 - queue briefly unreachable
            if not queue_was_down:
                log.warning("queue unavailable", error=f"{type(exc).__name__}: {exc}")
            queue_was_down = True
            stop.wait(1.0)
            continue
        if queue_was_down:  # back: look for what it lost at once
            log.info("queue reachable again")
            queue_was_down, next_reap = False, 0.0
        if job_id is None:
            stop.wait(idle)
            idle = min(idle * 1.5, 0.5)
            continue
        idle = 0.05
        try:
            status = run_job(engine, job_id, worker_id, settings.job_heartbeat_s)
        except Exception as exc:  # noqa: BLE001 - the database is down: a failed claim leaves
            # the job queued (the sweep re-enqueues it), a failure after it leaves the job
            # running until the reaper finds its heartbeat stale
            log.warning("could not run the job", job_id=job_id,
                        error=f"{type(exc).__name__}: {exc}")
            stop.wait(1.0)
            continue
        if status == "queued":
            enqueue(engine, queue, [job_id])  # a failed attempt with attempts left
        if status is not None:
            ran += 1
        if max_jobs is not None and ran >= max_jobs:
            break
    return ran


def _alive(parent_pid: int) -> bool:
    """Whether our parent is still ``parent_pid`` (an orphan is re-parented)."""
    return os.getppid() == parent_pid


def _signal_stop() -> threading.Event:
    stop = threading.Event()

    def handle(signum, _frame):
        if stop.is_set():
            raise SystemExit(128 + signum)
        stop.set()

    signal.signal(signal.SIGTERM, handle)
    signal.signal(signal.SIGINT, handle)
    return stop
