"""``ukc serve``'s worker supervisor: start the worker children, and replace any that dies.

A watch thread polls the children every ``POLL_S``.  A child found dead (``poll()`` reaps it:
no zombie stays) has its running jobs re-queued at once -- the supervisor named the child
(``--worker-id``), so it knows which jobs were its, and a reaped process cannot still be
running them -- and its ``workers`` row deleted; then a new child is started in its slot after
a back-off that doubles from ``RESTART_FIRST_S`` up to ``UKC_WORKER_RESTART_MAX_S`` while the
slot keeps dying young, and starts again from the first once a child lived ``HEALTHY_AFTER_S``.
Database or queue trouble while re-queueing is retried at every poll (the stale-heartbeat reaper
of the other workers is the safety net).  ``stop`` ends the watch, then SIGTERMs the children
and waits for them to finish their job (``stop_workers``).
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time
import uuid
from dataclasses import dataclass, field

from app.core.logging import get_logger

POLL_S = 0.5
RESTART_FIRST_S = 0.5
HEALTHY_AFTER_S = 60.0

log = get_logger("ukc.supervisor")


@dataclass
class Slot:
    """One worker place: the child in it now, its id, and the restart back-off."""

    index: int
    process: subprocess.Popen | None = None
    worker_id: str = ""
    started: float = 0.0
    backoff_s: float = RESTART_FIRST_S
    restart_at: float | None = None
    orphans: list[tuple[str, str]] = field(default_factory=list)
    """Dead children (worker id, how it ended) whose jobs are still to be re-queued."""


def worker_command(parent_pid: int, worker_id: str) -> list[str]:
    return [sys.executable, "-m", "app.cli", "worker", "--parent-pid", str(parent_pid),
            "--worker-id", worker_id, "--no-migrate"]


def worker_environment() -> dict[str, str]:
    from app.jobs.worker import BLAS_THREAD_VARIABLES

    return {**os.environ, **{name: os.environ.get(name, "1") for name in BLAS_THREAD_VARIABLES}}


def stop_workers(children: list, timeout_s: float = 30.0) -> None:
    """SIGTERM the workers, wait for them to finish their job, then kill what remains."""
    for child in children:
        if child.poll() is None:
            child.terminate()
    for child in children:
        try:
            child.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()


class WorkerSupervisor:
    """Keep ``count`` worker children alive (see the module docstring).

    Parameters
    ----------
    settings : Settings
        The database and queue to re-queue a dead child's jobs on, and
        ``worker_restart_max_s``.
    count : int
        How many children.
    """

    def __init__(self, settings, count: int):
        self.settings = settings
        self.slots = [Slot(index) for index in range(max(count, 0))]
        self.stopping = threading.Event()
        self.thread = threading.Thread(target=self._watch, name="worker-supervisor",
                                       daemon=True)
        self.restarts = 0

    def start(self) -> WorkerSupervisor:
        for slot in self.slots:
            self._spawn(slot)
        if self.slots:
            self.thread.start()
        return self

    def stop(self, timeout_s: float = 30.0) -> None:
        self.stopping.set()
        if self.thread.is_alive():
            self.thread.join(timeout=10)
        stop_workers([s.process for s in self.slots if s.process is not None], timeout_s)

    def children(self) -> list[subprocess.Popen]:
        return [s.process for s in self.slots if s.process is not None]

    def _spawn(self, slot: Slot) -> None:
        slot.worker_id = (f"{socket.gethostname()}:{os.getpid()}:w{slot.index}:"
                          f"{uuid.uuid4().hex[:6]}")
        # A process group of its own: a terminal's Ctrl-C reaches `ukc serve` alone, which then
        # stops its children itself (stop), rather than the children dying first and being
        # "replaced" while the API shuts down.
        slot.process = subprocess.Popen(worker_command(os.getpid(), slot.worker_id),
                                        env=worker_environment(), process_group=0)
        slot.started, slot.restart_at = time.monotonic(), None
        log.info("worker started", worker_id=slot.worker_id, pid=slot.process.pid,
                 slot=slot.index)

    def _watch(self) -> None:
        while not self.stopping.wait(POLL_S):
            for slot in self.slots:
                try:
                    self._check(slot)
                except Exception as exc:  # noqa: BLE001 - never let the watch die
                    log.warning("worker supervision failed", slot=slot.index,
                                error=f"{type(exc).__name__}: {exc}")

    def _check(self, slot: Slot) -> None:
        now = time.monotonic()
        if slot.process is not None:
            code = slot.process.poll()  # reaps a dead child
            if code is not None:
                lived = now - slot.started
                how = f"signal {-code}" if code < 0 else f"exit code {code}"
                log.error("worker died", worker_id=slot.worker_id, pid=slot.process.pid,
                          how=how, lived_s=round(lived, 1))
                slot.orphans.append((slot.worker_id, how))
                slot.backoff_s = RESTART_FIRST_S if lived >= HEALTHY_AFTER_S else \
                    slot.backoff_s
                slot.restart_at = now + slot.backoff_s
                slot.backoff_s = min(slot.backoff_s * 2.0, self.settings.worker_restart_max_s)
                slot.process = None
        if slot.orphans:
            self._requeue_orphans(slot)
        if slot.process is None and slot.restart_at is not None and now >= slot.restart_at \
                and not self.stopping.is_set():
            self.restarts += 1
            self._spawn(slot)

    def _requeue_orphans(self, slot: Slot) -> None:
        from app.db.engine import get_engine
        from app.jobs.queue import get_queue
        from app.jobs.service import requeue_jobs_of_worker

        engine, queue = get_engine(self.settings), get_queue(self.settings)
        while slot.orphans:
            worker_id, how = slot.orphans[0]
            jobs = requeue_jobs_of_worker(engine, queue, worker_id, how)
            if jobs:
                log.warning("re-queued the dead worker's jobs", worker_id=worker_id, jobs=jobs)
            slot.orphans.pop(0)
