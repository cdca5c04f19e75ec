"""The huey queue that carries job ids to workers.

The queue message is only the job id: everything else (kind, payload, status, attempts) lives
in the app-owned ``jobs`` table, so a lost or duplicated message cannot lose or double a job.
Embedded default: huey's SQLite storage in ``<data_dir>/queue.db``; ``UKC_QUEUE_URL`` =
``redis://host:port/db`` selects huey's Redis storage.
"""

from __future__ import annotations

import sqlite3
import threading
from pathlib import Path

from huey import RedisHuey, SqliteHuey

from app.core.config import Settings

_queues: dict[tuple[str, str], object] = {}
_lock = threading.Lock()


PING_TIMEOUT_S = 2.0
"""How long ``ping`` waits for the SQLite queue's write lock."""


class JobQueue:
    """Put job ids on the queue and take them off (``None`` when it is empty)."""

    def __init__(self, huey, sqlite_path: str | None = None):
        self.huey = huey
        self.sqlite_path = sqlite_path
        self._task = huey.task(name="run_job", retries=0)(_run_job_placeholder)

    def put(self, job_id: str) -> None:
        self._task(job_id)

    def take(self) -> str | None:
        message = self.huey.dequeue()
        if message is None:
            return None
        return message.args[0]

    def ping(self) -> None:
        """Raise if the queue cannot take a message now: Redis must accept a write (a key
        ``<name>.ping`` that expires), the SQLite queue must grant its write lock within
        ``PING_TIMEOUT_S``."""
        if self.sqlite_path is None:
            self.huey.storage.conn.set(f"{self.huey.name}.ping", "1", ex=60)
            return
        connection = sqlite3.connect(self.sqlite_path, timeout=PING_TIMEOUT_S,
                                     isolation_level=None)
        try:
            connection.execute("BEGIN IMMEDIATE")
            connection.execute("ROLLBACK")
        finally:
            connection.close()

    def pending(self) -> int:
        return self.huey.pending_count()


def _run_job_placeholder(job_id: str) -> None:  # pragma: no cover - executed by JobQueue.take
    raise RuntimeError("job messages are executed by app.jobs.worker, not by huey's consumer")


def queue_url(settings: Settings) -> str:
    """``UKC_QUEUE_URL``, or the embedded SQLite queue file under the data directory."""
    if settings.queue_url:
        return settings.queue_url
    return f"sqlite:///{(settings.data_dir / 'queue.db').resolve()}"


def get_queue(settings: Settings) -> JobQueue:
    """The process-wide queue for ``settings`` (one per URL)."""
    url = queue_url(settings)
    name = settings.queue_name
    with _lock:
        queue = _queues.get((url, name))
        if queue is None:
            if url.startswith("redis://") or url.startswith("rediss://"):
                huey = RedisHuey(name, url=url, results=False, blocking=True,
                                 read_timeout=1)
                path = None
            elif url.startswith("sqlite:///"):
                path = url[len("sqlite:///"):]
                Path(path).parent.mkdir(parents=True, exist_ok=True)
                huey = SqliteHuey(name, filename=path, results=False)
            else:
                raise ValueError("UKC_QUEUE_URL must be redis://... or sqlite:///... "
                                 f"(got {url.split('://')[0]}://...)")
            queue = _queues[(url, name)] = JobQueue(huey, sqlite_path=path)
        return queue
