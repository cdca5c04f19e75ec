"""Stored UKC answers (point checks and transits): the shared cache, and the job path of an
answer too large for one request.

A request's stored ships are resolved, its canonical form hashed and looked up in the
``ukc_checks`` table (the cache is shared by every tenant; each asker is recorded as an owner
of the row).  A new answer is computed either within the request -- when its estimated work
is small and it finishes within the request budget -- or as a job of its own kind, which
stores the answer where an inline one is stored, under the job's id: ``GET`` of that id
serves the job's state until the answer is there, then the answer.

The request budget (issue 16 item 6) holds whatever the estimate said: the inline
computation reports each solver step to an :class:`InlineBudget`, which stops it once the
budget is spent; the request is then queued as a job (202), so no request computes for much
longer than the budget and no answer is lost.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from app.db import repository
from app.db.engine import session_scope
from app.jobs.service import job_out, submit_job
from app.models import DEFAULT_TENANT
from app.services.canonical import request_hash
from app.services.ships import NotFound, resolve_stored_ships

MODES = ("auto", "inline", "job")
"""``?mode=`` of the POSTs: by the estimated work (and the request budget), within the
request (up to the budget), always a job."""

PROGRESS_INTERVAL_S = 0.5
"""A job's progress is written at most this often (each report is a database write)."""


@dataclass(frozen=True)
class Computation:
    """How one kind of stored answer is computed, estimated and queued.

    Parameters
    ----------
    kind : str
        ``ukc_checks.kind`` of the stored answers (``point``, ``transit``).
    job_kind : str
        Kind of the job that computes one.
    label : str
        What it is called in messages ("UKC check", "transit").
    id_field : str
        The path parameter naming an answer (``check_id``, ``transit_id``), in 404s/409s.
    request_model : type
        The pydantic request model (a job's payload is validated again by it).
    canonical : callable
        ``canonical(resolved request) -> dict``: the cache key's form.
    compute : callable
        ``compute(resolved, progress=None, context=None) -> dict``: the answer (without ``id``
        and ``cached``); ``progress(fraction, message)`` is called at every step and may
        raise to stop it; ``context`` is the :class:`JobContext`-like ``{"engine",
        "tenant"}`` the computation reads stored inputs with.
    ship_fields : callable
        ``ship_fields(request) -> tuple of str``: the fields that may name stored ships.
    estimated_work : callable
        ``estimated_work(resolved) -> float``, in calm point checks, before computing.
    check_queued : callable
        ``check_queued(resolved)``: refuse (``SolverError``) what the computation would
        refuse before its first step, so that a job is not queued to fail.
    cases : callable
        ``cases(resolved) -> int``: the job's size for the quota.
    """

    kind: str
    job_kind: str
    label: str
    id_field: str
    request_model: type
    canonical: Callable[[Any], dict]
    compute: Callable[..., dict]
    ship_fields: Callable[[Any], tuple[str, ...]]
    estimated_work: Callable[[Any], float]
    check_queued: Callable[[Any], None]
    cases: Callable[[Any], int]

    @property
    def result_ref(self) -> str:
        return "/v1/" + ("ukc-checks" if self.kind == "point" else "transits") + "/{id}"


class BudgetSpent(Exception):
    """The inline computation ran past the request budget (it is queued as a job)."""


class InlineBudget:
    """A progress callback that stops an inline computation once ``budget_s`` seconds have
    passed since its first step (building the case before it is bounded by the request's
    size, and a library's first import is not the request's work)."""

    def __init__(self, budget_s: float):
        self.budget_s = float(budget_s)
        self.deadline: float | None = None

    def __call__(self, fraction: float = 0.0, message: str | None = None) -> None:
        now = time.monotonic()
        if self.deadline is None:
            self.deadline = now + self.budget_s
        elif now > self.deadline:
            raise BudgetSpent(f"over the request budget of {self.budget_s:g} s")


class ResultPending(Exception):
    """The answer's job is not done: ``job`` (as the API shows it) says how far it is."""

    def __init__(self, job: dict):
        super().__init__(job["status"])
        self.job = job


def cached_answer(session_factory, request, canonical, fields: tuple[str, ...],
                  tenant: str = DEFAULT_TENANT, ships_of: str | None = None):
    """``(resolved, key, answer)``: the request with its stored ships resolved (``fields``;
    only those of ``ships_of`` when given), the hash of its canonical form, and the stored
    answer to it (``None`` if there is none; when there is one, ``tenant`` is recorded as an
    owner of it, in a transaction of its own)."""
    with session_factory() as session:
        resolved = resolve_stored_ships(request, session, fields=fields, tenant=ships_of)
        key = request_hash(canonical(resolved))
        row = repository.find_ukc_check(session, key)
        if row is None:
            return resolved, key, None
        owned = repository.owns_ukc_check(session, row.id, tenant)
        answer = {**row.result, "id": row.id, "cached": True, "ship_name": request.ship.name}
        row_id = row.id
    if not owned:  # in a transaction of its own, opened by the write
        with session_factory() as writer:
            repository.own_ukc_check(writer, row_id, tenant)
    return resolved, key, answer


def store_answer(session_factory, key: str, kind: str, request, resolved, answer: dict,
                 api_key_id: str | None = None, job_id: str | None = None,
                 result_id: str | None = None, tenant: str = DEFAULT_TENANT
                 ) -> tuple[dict, bool]:
    """Store a computed check or transit (once, even when two requests race) for ``tenant``:
    the answer as served (``id``, ``cached``) and whether this call stored it."""
    with session_factory() as session:
        row, created = repository.store_ukc_check(
            session, key, kind, request.model_dump(mode="json", by_alias=True), answer,
            verdict=answer["verdict"], ship_name=resolved.ship.name, api_key_id=api_key_id,
            job_id=job_id, id=result_id, tenant=tenant)
        return {**row.result, "id": row.id, "cached": not created}, created


def through_cache(session_factory, request, kind: str, canonical, compute,
                  fields: tuple[str, ...], api_key_id: str | None = None,
                  tenant: str = DEFAULT_TENANT, ships_of: str | None = None
                  ) -> tuple[dict, bool]:
    """The answer to a check (``kind`` ``point``) or transit request and whether it was newly
    computed: stored ships resolved (``fields``; only those of ``ships_of`` when given), the
    canonical form's hash looked up, else ``compute`` run and the answer stored (once, even
    when two requests race).  The cache is shared; ``tenant`` is recorded as an owner of the
    stored row either way (it appears in that tenant's list)."""
    resolved, key, answer = cached_answer(session_factory, request, canonical, fields,
                                          tenant=tenant, ships_of=ships_of)
    if answer is not None:
        return answer, False
    return store_answer(session_factory, key, kind, request, resolved, compute(resolved),
                        api_key_id=api_key_id, tenant=tenant)


def post_answer(computation: Computation, engine, queue, request, mode: str = "auto",
                inline_max_work: float = 500.0, budget_s: float = 2.0,
                api_key_id: str | None = None, max_attempts: int = 3,
                tenant: str = DEFAULT_TENANT, ships_of: str | None = None,
                quota=None) -> tuple[dict, int]:
    """A POST of a check or transit: the answer and its HTTP status, or its job and 202.

    An answer stored before is served from the cache (200).  Otherwise it is computed here
    (201) when ``mode`` is ``inline``, or ``auto`` and the request's estimated work is at
    most ``inline_max_work``, and only while that takes at most ``budget_s`` seconds; else
    (``mode`` ``job``, a large estimate, or the budget spent) the request is checked as far
    as it can be without the solver (a 422 now, not a failed job) and queued as a job (202;
    an identical request queued or running is answered with its job, ``cached: true``).
    ``tenant`` owns the answer or the job; stored ships (and wave runs) are those of
    ``ships_of``; ``quota`` (``app.jobs.service.Quota``) bounds the tenant's queued jobs.
    """
    factory = lambda: session_scope(engine)  # noqa: E731
    resolved, key, answer = cached_answer(factory, request, computation.canonical,
                                          computation.ship_fields(request), tenant=tenant,
                                          ships_of=ships_of)
    if answer is not None:
        return answer, 200
    context = {"engine": engine, "tenant": ships_of}
    if mode == "inline" or (mode == "auto"
                            and computation.estimated_work(resolved) <= inline_max_work):
        try:
            computed = computation.compute(resolved, progress=InlineBudget(budget_s),
                                           context=context)
        except BudgetSpent:
            pass
        else:
            answer, created = store_answer(factory, key, computation.kind, request, resolved,
                                           computed, api_key_id=api_key_id, tenant=tenant)
            return answer, 201 if created else 200
    computation.check_queued(resolved)
    with factory() as session:
        existing = repository.find_live_job(session, computation.job_kind, key, tenant=tenant)
        if existing is not None and existing.status != "done":
            return {**job_out(existing), "cached": True}, 202
    job = submit_job(engine, queue, computation.job_kind, {
        "request": resolved.model_dump(mode="json", by_alias=True, exclude_none=True),
        "request_hash": key, "readable_by": ships_of},
        api_key_id=api_key_id, max_attempts=max_attempts, request_hash=key,
        result_ref=computation.result_ref, tenant=tenant,
        cases=computation.cases(resolved), quota=quota)
    return {**job, "cached": False}, 202


def throttled(progress: Callable[[float, str | None], None],
              interval_s: float = PROGRESS_INTERVAL_S) -> Callable[..., None]:
    """``progress`` called at most every ``interval_s`` seconds (and always at 100 %)."""
    last = [-float("inf")]

    def report(fraction: float, message: str | None = None) -> None:
        now = time.monotonic()
        if fraction >= 1.0 or now - last[0] >= interval_s:
            last[0] = now
            progress(fraction, message)
    return report


def run_answer_job(computation: Computation, ctx) -> dict:
    """The job of a queued check or transit: compute the request and store the answer under
    the job's id (or find it stored already, by an earlier attempt or an identical inline
    request).  Returns the job's result document: ``result_id`` (also under
    ``check_id``/``transit_id``), ``verdict`` and whether it was ``cached``; the answer is
    owned by the job's tenant."""
    payload = ctx.payload
    request = computation.request_model.model_validate_json(json.dumps(payload["request"]))
    key = payload["request_hash"]
    with ctx.session() as session:
        row = repository.find_ukc_check(session, key)
        if row is not None:
            repository.own_ukc_check(session, row.id, ctx.tenant)
            return {computation.id_field: row.id, "verdict": row.verdict, "cached": True}
    answer = computation.compute(request, progress=throttled(ctx.progress),
                                 context={"engine": ctx.engine,
                                          "tenant": payload.get("readable_by", ctx.tenant)})
    stored, created = store_answer(ctx.session, key, computation.kind, request, request,
                                   answer, api_key_id=ctx.api_key_id, job_id=ctx.job_id,
                                   result_id=ctx.job_id, tenant=ctx.tenant)
    return {computation.id_field: stored["id"], "verdict": stored["verdict"],
            "cached": not created}


def stored_result(session, result_id: str, kind: str, tenant: str | None = None) -> dict:
    """A stored check (``kind`` ``point``) or transit by id (one ``tenant`` asked for, when
    given); :class:`NotFound` if none."""
    row = repository.get_ukc_check(session, result_id, kind=kind, tenant=tenant)
    if row is None:
        what = "UKC check" if kind == "point" else kind
        raise NotFound(f"no stored {what} {result_id!r}")
    return {**row.result, "id": row.id, "cached": True}


def stored_or_pending(computation: Computation, session, result_id: str,
                      tenant: str | None = None) -> dict:
    """A stored answer by id -- its own, or the id of the job that computes it (of
    ``tenant`` when given).

    Raises
    ------
    NotFound
        No answer and no job of that id.
    ResultPending
        The job is queued or running, failed or was cancelled.
    """
    try:
        return stored_result(session, result_id, computation.kind, tenant)
    except NotFound:
        job = repository.get_job(session, result_id, tenant=tenant, with_result=True)
        if job is None or job.kind != computation.job_kind:
            raise
        result = job.result if job.status == "done" else None
        stored_id = (result or {}).get(computation.id_field)
        if stored_id and stored_id != result_id:
            return stored_result(session, stored_id, computation.kind, tenant)
        raise ResultPending(job_out(job)) from None


def list_results(session, kind: str, limit: int, offset: int, ship: str | None,
                 verdict: str | None = None, tenant: str | None = None) -> dict:
    """Stored checks or transits (those ``tenant`` asked for, when given), newest first
    (without their answers)."""
    rows, total = repository.list_ukc_checks(session, kind, limit, offset, ship, verdict,
                                             tenant=tenant)
    return {"items": [{"id": r.id, "created_at": r.created_at.isoformat(),
                       "ship_name": r.ship_name, "verdict": r.verdict} for r in rows],
            "total": total, "limit": limit, "offset": offset}
