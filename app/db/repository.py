"""Storage operations of the UKC service: plain functions taking a ``Session``.

They add and flush (so ids, defaults and constraint violations appear at once) but never
commit: the caller owns the transaction (``app.db.engine.session_scope``).  Listings return
``(items, total)``, newest first; ``total`` counts every row matching the filters, not only the
page.  Bad arguments raise ``ValueError`` naming the argument.
"""

from __future__ import annotations

import hashlib
import secrets
from collections.abc import Sequence
from datetime import datetime
from typing import Any, TypeVar

from sqlalchemy import ColumnElement, Select, delete, func, or_, select, text, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session, defer, undefer

from app.models import (
    API_KEY_SCOPES,
    JOB_STATUSES,
    READINESS_PROBE_ID,
    ApiKey,
    Encounter,
    Job,
    JobResult,
    ReadinessProbe,
    Ship,
    UkcCheck,
    Worker,
)
from app.models.base import KIND_LENGTH, NAME_LENGTH, new_id, require_aware, utc_now

API_KEY_TOKEN_BYTES = 32
API_KEY_MARKER = "ukc_"
REQUEST_HASH_LENGTH = 64

Row = TypeVar("Row")


def _check_text(field: str, value: str, max_length: int) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"{field} must be a non-empty string")
    if len(value) > max_length:
        raise ValueError(f"{field} must be at most {max_length} characters (got {len(value)})")
    return value


def _check_optional_text(field: str, value: str | None, max_length: int) -> str | None:
    return None if value is None else _check_text(field, value, max_length)


def _check_page(limit: int, offset: int) -> None:
    if limit < 1:
        raise ValueError(f"limit must be at least 1 (got {limit})")
    if offset < 0:
        raise ValueError(f"offset must not be negative (got {offset})")


def _page(session: Session, statement: Select[tuple[Row]], conditions: list[ColumnElement[bool]],
          order_by: Sequence[Any], limit: int, offset: int) -> tuple[list[Row], int]:
    _check_page(limit, offset)
    entity = statement.column_descriptions[0]["entity"]
    total = session.scalar(select(func.count()).select_from(entity).where(*conditions))
    items = session.scalars(statement.where(*conditions).order_by(*order_by)
                            .limit(limit).offset(offset)).all()
    return list(items), int(total or 0)


# --- ships -------------------------------------------------------------------------------------

def _insert_once(session: Session, row, find_existing) -> tuple[Any, bool]:
    """Insert ``row`` inside a savepoint; when a unique index refuses it (another session
    stored the same request first) roll the savepoint back and return ``find_existing()``.
    ``(row, created)``."""
    try:
        with session.begin_nested():
            session.add(row)
    except IntegrityError:
        existing = find_existing()
        if existing is None:  # not the unique index: a foreign key, a NOT NULL, ...
            raise
        return existing, False
    return row, True


def create_ship(session: Session, name: str, spec: dict[str, Any],
                api_key_id: str | None = None) -> Ship:
    """Store the ship description ``spec`` under ``name`` (names need not be unique)."""
    ship = Ship(name=_check_text("name", name, NAME_LENGTH), spec=spec, api_key_id=api_key_id)
    session.add(ship)
    session.flush()
    return ship


def get_ship(session: Session, id: str) -> Ship | None:
    """The stored ship ``id``, or ``None``."""
    return session.get(Ship, id)


def list_ships(session: Session, limit: int, offset: int,
               name: str | None = None) -> tuple[list[Ship], int]:
    """Stored ships, newest first, optionally only those called exactly ``name``."""
    conditions = [] if name is None else [Ship.name == name]
    return _page(session, select(Ship), conditions, (Ship.created_at.desc(), Ship.id.desc()),
                 limit, offset)


# --- encounters --------------------------------------------------------------------------------

def find_encounter(session: Session, request_hash: str) -> Encounter | None:
    """The encounter computed for the request of SHA-256 ``request_hash``, or ``None``."""
    return session.scalar(select(Encounter).where(Encounter.request_hash == request_hash))


def store_encounter(session: Session, request_hash: str, request: dict[str, Any],
                    canonical: dict[str, Any], result: dict[str, Any], ship_name: str | None,
                    other_name: str | None, kind: str, api_key_id: str | None = None,
                    job_id: str | None = None) -> tuple[Encounter, bool]:
    """Store a computed encounter, unless one with the same ``request_hash`` exists.

    Safe against a race: the row is inserted inside a savepoint, and when the unique index on
    ``request_hash`` refuses it (another session stored the same request first) the savepoint
    is rolled back — the caller's transaction goes on — and the stored row is returned.  The
    insert comes first, without a prior look-up, so that on SQLite the transaction takes the
    write lock (waiting for the other writer) before it has read anything.  On PostgreSQL this
    relies on the default READ COMMITTED isolation to see the other session's row.

    ``ship_name`` and ``other_name`` are the ships' labels, ``None`` for an unnamed ship (which
    ``list_encounters(ship=...)`` then never matches).

    Returns
    -------
    (Encounter, bool)
        The stored encounter, and whether this call created it (``False``: the existing row,
        with its own result, is returned and the given one discarded).
    """
    if not isinstance(request_hash, str) or len(request_hash) != REQUEST_HASH_LENGTH:
        raise ValueError("request_hash must be the 64-character hex SHA-256 of the request")
    encounter = Encounter(
        request_hash=request_hash, request=request, canonical=canonical, result=result,
        ship_name=_check_optional_text("ship_name", ship_name, NAME_LENGTH),
        other_name=_check_optional_text("other_name", other_name, NAME_LENGTH),
        kind=_check_text("kind", kind, KIND_LENGTH), api_key_id=api_key_id, job_id=job_id)
    return _insert_once(session, encounter, lambda: find_encounter(session, request_hash))


def get_encounter(session: Session, id: str) -> Encounter | None:
    """The stored encounter ``id`` with its full result, or ``None``."""
    return session.get(Encounter, id)


def list_encounters(session: Session, limit: int, offset: int, ship: str | None = None,
                    since: datetime | None = None,
                    until: datetime | None = None) -> tuple[list[Encounter], int]:
    """Stored encounters, newest first, without their ``result`` (use ``get_encounter``).

    Parameters
    ----------
    ship : str, optional
        Only encounters in which a ship of exactly this name took part (either ship).
    since, until : datetime, optional
        Only encounters stored at or after ``since`` and before ``until`` (timezone-aware).

    The items' ``result`` is not loaded, and reading it raises
    ``sqlalchemy.exc.InvalidRequestError`` rather than quietly fetching it row by row.
    """
    conditions: list[ColumnElement[bool]] = []
    if ship is not None:
        conditions.append(or_(Encounter.ship_name == ship, Encounter.other_name == ship))
    if since is not None:
        conditions.append(Encounter.created_at >= require_aware(since, "since"))
    if until is not None:
        conditions.append(Encounter.created_at < require_aware(until, "until"))
    statement = select(Encounter).options(defer(Encounter.result, raiseload=True))
    return _page(session, statement, conditions,
                 (Encounter.created_at.desc(), Encounter.id.desc()), limit, offset)


# --- UKC checks and transits -------------------------------------------------------------------

def find_ukc_check(session: Session, request_hash: str) -> UkcCheck | None:
    """The check or transit computed for the request of SHA-256 ``request_hash``, or ``None``."""
    return session.scalar(select(UkcCheck).where(UkcCheck.request_hash == request_hash))


def store_ukc_check(session: Session, request_hash: str, kind: str, request: dict[str, Any],
                    result: dict[str, Any], verdict: str, ship_name: str | None,
                    api_key_id: str | None = None,
                    job_id: str | None = None) -> tuple[UkcCheck, bool]:
    """Store a computed check or transit unless one with the same ``request_hash`` exists
    (race-safe as :func:`store_encounter`); ``(row, created)``."""
    if not isinstance(request_hash, str) or len(request_hash) != REQUEST_HASH_LENGTH:
        raise ValueError("request_hash must be the 64-character hex SHA-256 of the request")
    row = UkcCheck(request_hash=request_hash, kind=_check_text("kind", kind, KIND_LENGTH),
                   request=request, result=result,
                   verdict=_check_text("verdict", verdict, KIND_LENGTH),
                   ship_name=_check_optional_text("ship_name", ship_name, NAME_LENGTH),
                   api_key_id=api_key_id, job_id=job_id)
    return _insert_once(session, row, lambda: find_ukc_check(session, request_hash))


def get_ukc_check(session: Session, id: str, kind: str | None = None) -> UkcCheck | None:
    """The stored check or transit ``id`` (of ``kind`` when given), or ``None``."""
    row = session.get(UkcCheck, id)
    if row is None or (kind is not None and row.kind != kind):
        return None
    return row


def list_ukc_checks(session: Session, kind: str, limit: int, offset: int,
                    ship: str | None = None, verdict: str | None = None
                    ) -> tuple[list[UkcCheck], int]:
    """Stored checks (``kind`` ``point``) or transits, newest first, without their result."""
    conditions: list[ColumnElement[bool]] = [UkcCheck.kind == kind]
    if ship is not None:
        conditions.append(UkcCheck.ship_name == ship)
    if verdict is not None:
        conditions.append(UkcCheck.verdict == verdict)
    statement = select(UkcCheck).options(defer(UkcCheck.result, raiseload=True),
                                         defer(UkcCheck.request, raiseload=True))
    return _page(session, statement, conditions,
                 (UkcCheck.created_at.desc(), UkcCheck.id.desc()), limit, offset)


# --- API keys ----------------------------------------------------------------------------------

def hash_api_key(plaintext: str) -> str:
    """The SHA-256 hex digest under which the key ``plaintext`` is stored."""
    return hashlib.sha256(plaintext.encode("utf-8")).hexdigest()


def create_api_key(session: Session, name: str, scope: str) -> tuple[ApiKey, str]:
    """A new API key ``ukc_<43 random URL-safe characters>`` (256 bits) with ``scope``.

    Returns
    -------
    (ApiKey, str)
        The stored key (its hash and the first 8 characters only) and the key itself, which is
        not kept anywhere: show it to the user once.
    """
    if scope not in API_KEY_SCOPES:
        raise ValueError(f"scope must be one of {', '.join(API_KEY_SCOPES)} (got {scope!r})")
    plaintext = API_KEY_MARKER + secrets.token_urlsafe(API_KEY_TOKEN_BYTES)
    key = ApiKey(name=_check_text("name", name, NAME_LENGTH), scope=scope,
                 prefix=plaintext[:8], key_hash=hash_api_key(plaintext))
    session.add(key)
    session.flush()
    return key, plaintext


def find_api_key(session: Session, plaintext: str) -> ApiKey | None:
    """The key whose text is ``plaintext``, if it exists and is not revoked."""
    return session.scalar(select(ApiKey).where(ApiKey.key_hash == hash_api_key(plaintext),
                                               ApiKey.revoked_at.is_(None)))


def revoke_api_key(session: Session, id: str) -> ApiKey | None:
    """Revoke the key ``id`` (revoking twice keeps the first time); ``None`` if unknown."""
    key = session.get(ApiKey, id)
    if key is not None and key.revoked_at is None:
        key.revoked_at = utc_now()
        session.flush()
    return key


def list_api_keys(session: Session) -> list[ApiKey]:
    """Every key, revoked ones included, oldest first."""
    return list(session.scalars(select(ApiKey).order_by(ApiKey.created_at, ApiKey.id)))


def touch_api_key(session: Session, key: ApiKey) -> None:
    """Record that ``key`` has just been used."""
    key.last_used_at = utc_now()
    session.flush()


# --- jobs --------------------------------------------------------------------------------------

def create_job(session: Session, kind: str, payload: dict[str, Any],
               api_key_id: str | None = None, max_attempts: int = 3,
               request_hash: str | None = None, result_ref: str | None = None) -> Job:
    """Queue a job of ``kind`` with ``payload`` (status ``queued``, no attempt made yet,
    ``enqueued_at`` now: the caller puts it on the queue next); ``request_hash`` is the
    canonical hash of what it computes, if it is cacheable; ``result_ref`` where its result
    will be read, ``{id}`` standing for the job's id (``"/v1/batches/{id}"``)."""
    if max_attempts < 1:
        raise ValueError(f"max_attempts must be at least 1 (got {max_attempts})")
    job_id = new_id()
    job = Job(id=job_id, kind=_check_text("kind", kind, KIND_LENGTH), payload=payload,
              result_ref=None if result_ref is None else result_ref.format(id=job_id),
              api_key_id=api_key_id, max_attempts=max_attempts, status="queued", attempts=0,
              progress=0.0, cancel_requested=False, request_hash=request_hash,
              enqueued_at=utc_now())
    session.add(job)
    session.flush()
    return job


def find_live_job(session: Session, kind: str, request_hash: str) -> Job | None:
    """The newest job of ``kind`` computing ``request_hash`` that is queued, running or done."""
    return session.execute(
        select(Job).where(Job.kind == kind, Job.request_hash == request_hash,
                          Job.status.in_(("queued", "running", "done")))
        .order_by(Job.created_at.desc()).limit(1)).scalar_one_or_none()


def get_job(session: Session, id: str) -> Job | None:
    """The job ``id``, or ``None``."""
    return session.get(Job, id)


def list_jobs(session: Session, limit: int, offset: int, status: str | None = None,
              kind: str | None = None) -> tuple[list[Job], int]:
    """Jobs, newest first, optionally only those in ``status`` and/or of ``kind``."""
    conditions: list[ColumnElement[bool]] = []
    if status is not None:
        if status not in JOB_STATUSES:
            raise ValueError(f"status must be one of {', '.join(JOB_STATUSES)} (got {status!r})")
        conditions.append(Job.status == status)
    if kind is not None:
        conditions.append(Job.kind == kind)
    return _page(session, select(Job), conditions, (Job.created_at.desc(), Job.id.desc()),
                 limit, offset)


def get_job_with_result(session: Session, id: str, kind: str | None = None,
                        with_payload: bool = True) -> Job | None:
    """The job ``id`` (of ``kind`` when given) with its ``result`` summary loaded, or ``None``;
    without its ``payload`` (a batch's thousands of case requests) unless ``with_payload``
    (reading it then raises rather than quietly fetching it)."""
    options = [undefer(Job.result)]
    if not with_payload:
        options.append(defer(Job.payload, raiseload=True))
    job = session.get(Job, id, options=options)
    if job is None or (kind is not None and job.kind != kind):
        return None
    return job


def batch_submission(session: Session, id: str) -> tuple[int, list[dict[str, Any]]]:
    """How many valid cases the batch job ``id`` was given and its rows refused at submission,
    read inside the database from its payload (which is not fetched whole)."""
    if session.get_bind().dialect.name == "postgresql":
        count = func.jsonb_array_length(Job.payload["cases"])
    else:
        count = func.json_array_length(Job.payload, "$.cases")
    row = session.execute(select(count, Job.payload["invalid_rows"])
                          .where(Job.id == id)).one_or_none()
    if row is None:
        return 0, []
    return int(row[0] or 0), list(row[1] or [])


# --- job results (large parts, out of the job row) ---------------------------------------------

def replace_job_results(session: Session, job_id: str, chunks: Sequence[dict[str, Any]]) -> None:
    """Store ``chunks`` as the result parts of job ``job_id``, replacing any earlier attempt's.

    Each chunk is a mapping with ``part``, ``seq``, ``media_type``, ``items`` (``None`` for
    plain bytes), ``size_bytes`` and ``data``; ``(part, seq)`` must be unique.
    """
    session.execute(delete(JobResult).where(JobResult.job_id == job_id))
    if chunks:
        session.execute(JobResult.__table__.insert(),
                        [{**chunk, "job_id": job_id} for chunk in chunks])


def job_result_index(session: Session, job_id: str, part: str) -> list[tuple[int, int | None, int]]:
    """``(seq, items, size_bytes)`` of every chunk of ``part`` of job ``job_id``, in order;
    the data is not read."""
    return [tuple(row) for row in session.execute(
        select(JobResult.seq, JobResult.items, JobResult.size_bytes)
        .where(JobResult.job_id == job_id, JobResult.part == part).order_by(JobResult.seq))]


def job_result_chunks(session: Session, job_id: str, part: str, first_seq: int,
                      last_seq: int) -> list[bytes]:
    """The data of the chunks ``first_seq`` to ``last_seq`` (inclusive) of ``part``, in order."""
    return [bytes(data) for data in session.scalars(
        select(JobResult.data).where(JobResult.job_id == job_id, JobResult.part == part,
                                     JobResult.seq >= first_seq, JobResult.seq <= last_seq)
        .order_by(JobResult.seq))]


# --- workers and readiness ---------------------------------------------------------------------

def beat_worker(session: Session, worker_id: str, host: str, pid: int) -> None:
    """Record that worker ``worker_id`` is alive now (its row is made at the first beat)."""
    now = utc_now()
    seen = session.execute(update(Worker).where(Worker.id == worker_id)
                           .values(last_seen_at=now)).rowcount
    if not seen:
        session.add(Worker(id=_check_text("worker_id", worker_id, NAME_LENGTH),
                           host=host[:NAME_LENGTH], pid=pid, started_at=now, last_seen_at=now))
        session.flush()


def remove_worker(session: Session, worker_id: str) -> None:
    """Forget worker ``worker_id`` (it stopped, or was found dead)."""
    session.execute(delete(Worker).where(Worker.id == worker_id))


def count_live_workers(session: Session, seen_since: datetime) -> int:
    """How many workers beat at or after ``seen_since``."""
    since = require_aware(seen_since, "seen_since")
    return int(session.scalar(select(func.count()).select_from(Worker)
                              .where(Worker.last_seen_at >= since)) or 0)


def prune_workers(session: Session, seen_before: datetime) -> int:
    """Delete the rows of workers silent since before ``seen_before``; how many went."""
    before = require_aware(seen_before, "seen_before")
    return session.execute(delete(Worker).where(Worker.last_seen_at < before)).rowcount


def touch_readiness_probe(session: Session) -> None:
    """Write the readiness row (made if missing), proving that the database takes writes."""
    now = utc_now()
    written = session.execute(update(ReadinessProbe)
                              .where(ReadinessProbe.id == READINESS_PROBE_ID)
                              .values(checked_at=now)).rowcount
    if not written:
        session.add(ReadinessProbe(id=READINESS_PROBE_ID, checked_at=now))
        session.flush()


def readiness_write(session: Session, workers_seen_since: datetime, lock_wait_ms: int,
                    restore_lock_wait_ms: int) -> int:
    """``/readyz``'s database check: write the readiness row (the caller commits) and count the
    workers seen since ``workers_seen_since``.  On SQLite the write waits at most
    ``lock_wait_ms`` for the write lock (then ``restore_lock_wait_ms`` is set back)."""
    sqlite = session.get_bind().dialect.name == "sqlite"
    if sqlite:
        session.execute(text(f"PRAGMA busy_timeout = {int(lock_wait_ms)}"))
    try:
        touch_readiness_probe(session)
        return count_live_workers(session, workers_seen_since)
    finally:
        if sqlite:
            session.execute(text(f"PRAGMA busy_timeout = {int(restore_lock_wait_ms)}"))
