"""The task registry: what each job kind runs, and the context it runs with.

A task is a function ``task(ctx: JobContext) -> dict``; the dict it returns is stored as the
job's result.  Tasks must be idempotent: a job whose worker died is run again from the start
on another attempt, so a task replaces, never duplicates, what it stores (encounters are keyed
by their request hash; the job result is overwritten).  A task reports progress with
``ctx.progress(fraction, message)``, which also refreshes the job's heartbeat and raises
:class:`JobCancelled` once a cancel has been requested.
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass
from typing import Any

from app.models.tenant import DEFAULT_TENANT

TASKS: dict[str, Callable[[JobContext], dict]] = {}
TASK_MODULES = {"batch": "app.jobs.batch_tasks", "panel_run": "app.jobs.panel_tasks",
                "transit": "app.jobs.ukc_tasks", "ukc_check": "app.jobs.ukc_tasks"}
"""The module whose import registers the task of each job kind (besides ``probe``, here).  A
worker imports one when it first meets a job of that kind, not at start: the solver's
imports (numpy, scipy, xarray: seconds on a loaded machine) would otherwise delay every new
or replaced worker's first heartbeat."""


def known_kind(kind: str) -> bool:
    """Whether jobs of ``kind`` have a task (without importing it)."""
    return kind in TASKS or kind in TASK_MODULES


def task_for(kind: str) -> Callable[[JobContext], dict] | None:
    """The task of jobs of ``kind``, its module imported on first use (``None``: unknown)."""
    if kind not in TASKS and kind in TASK_MODULES:
        import importlib

        importlib.import_module(TASK_MODULES[kind])
    return TASKS.get(kind)


def load_tasks() -> dict[str, Callable[[JobContext], dict]]:
    """Import every task module and return the registry."""
    for kind in TASK_MODULES:
        task_for(kind)
    return TASKS


class JobCancelled(Exception):
    """Raised by ``JobContext.progress`` when the job's cancel was requested."""


def register(kind: str):
    """Decorator: ``@register("batch")`` makes the function the task of jobs of ``kind``."""

    def decorate(function):
        TASKS[kind] = function
        return function

    return decorate


@dataclass
class JobContext:
    """What a running task sees of its job."""

    job_id: str
    kind: str
    payload: dict[str, Any]
    attempt: int
    api_key_id: str | None
    engine: Any
    report: Callable[[float, str | None], None]
    tenant: str = DEFAULT_TENANT
    """The tenant that submitted the job (what the task stores belongs to it)."""

    def progress(self, fraction: float, message: str | None = None) -> None:
        """Record progress (0..1) and a message; refresh the heartbeat; stop if cancelled."""
        self.report(min(max(float(fraction), 0.0), 1.0), message)

    def session(self) -> AbstractContextManager:
        """A database session (committed when the block ends)."""
        from app.db.engine import session_scope

        return session_scope(self.engine)


@register("probe")
def probe(ctx: JobContext) -> dict:
    """Check the job system end to end: sleep ``seconds`` in ``steps`` steps, reporting progress,
    and fail with ``fail_message`` when asked (``fail: true``).  For operators and tests."""
    import time

    seconds = float(ctx.payload.get("seconds", 1.0))
    steps = max(int(ctx.payload.get("steps", 10)), 1)
    for step in range(steps):
        ctx.progress(step / steps, f"step {step + 1} of {steps}")
        time.sleep(seconds / steps)
    if ctx.payload.get("fail"):
        raise RuntimeError(ctx.payload.get("fail_message", "probe asked to fail"))
    return {"slept_s": seconds, "steps": steps, "attempt": ctx.attempt}
