"""Every refused request is answered with a JSON body naming the field and the reason.

Body of a 422: ``{"detail": [{"field": "ship.hull.sections.x_m[2]", "reason": "...",
"type": "...", "loc": [...]}]}``.  Field paths are relative to the request body, with list
indices in brackets.

An unavailable dependency is a 503 with ``Retry-After`` (``outage_of`` names it; the request
middleware answers it): ``{"detail": [{"field": "", "reason": "the database is unavailable:
...", "type": "unavailable"}]}`` -- the database unreachable or refusing work (SQLAlchemy
``OperationalError``/``InterfaceError``, a connection invalidated, the pool exhausted; on
SQLite only the outage messages: locked, full, read-only, I/O error, cannot open), the job
queue unreachable (Redis ``ConnectionError``/``TimeoutError``), or the disk full (``ENOSPC``).

A body that cannot be read at all is a 422 on ``body`` saying why (``unreadable_body``): not
UTF-8, not JSON, or nested too deeply to be read.  A 405 lists in ``Allow`` every method the
path has (``RouteTemplates.allowed_methods``, kept in ``app.state.route_templates`` by
``install_operations``), not only those of the first route matching it.
"""

from __future__ import annotations

import errno
import sqlite3
from dataclasses import dataclass

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from app.core.errors import solver_details, validation_details
from solver.errors import SolverError

RETRY_AFTER_S = 5
"""``Retry-After`` of a 503 for an unreachable database or queue, s."""
DISK_FULL_RETRY_AFTER_S = 30
"""``Retry-After`` of a 503 for a full disk, s (freeing space takes an operator)."""
QUOTA_RETRY_AFTER_S = 30
"""``Retry-After`` of a 429 for a tenant over its job quota, s (jobs take a while to end)."""

SQLITE_OUTAGE_MESSAGES = ("database or disk is full", "database is locked", "database is busy",
                          "disk i/o error", "unable to open database file",
                          "attempt to write a readonly database", "database table is locked")
"""SQLite ``OperationalError`` texts that mean the database cannot serve now (the other
``OperationalError`` texts -- ``no such table``, syntax errors -- are bugs: 500)."""
DISK_FULL_MESSAGES = ("database or disk is full", "no space left on device")


@dataclass(frozen=True)
class Outage:
    """An unavailable dependency: which (``database``, ``job queue``), why, when to retry."""

    dependency: str
    reason: str
    retry_after_s: int

    def detail(self) -> list[dict]:
        return [{"field": "", "type": "unavailable",
                 "reason": f"the {self.dependency} is unavailable: {self.reason}"}]


def _chain(exc: BaseException):
    """``exc``, the exceptions it wraps (cause, context, ``orig``) and group members."""
    seen: set[int] = set()
    todo = [exc]
    while todo:
        current = todo.pop(0)
        if current is None or id(current) in seen:
            continue
        seen.add(id(current))
        yield current
        todo.extend(getattr(current, "exceptions", ()) or ())
        todo.extend((getattr(current, "orig", None), current.__cause__, current.__context__))


def _short(exc: BaseException) -> str:
    text = str(getattr(exc, "orig", None) or exc).strip().splitlines()
    return (text[0] if text else type(exc).__name__)[:200]


def outage_of(exc: BaseException) -> Outage | None:
    """The unavailable dependency ``exc`` reveals, or ``None`` (an ordinary failure: a 500)."""
    from sqlalchemy import exc as sa_exc

    try:
        from redis import exceptions as redis_exc
        redis_errors: tuple[type[BaseException], ...] = (redis_exc.ConnectionError,
                                                         redis_exc.TimeoutError)
    except ImportError:  # pragma: no cover - redis is a dependency
        redis_errors = ()
    for current in _chain(exc):
        text = str(current).lower()
        if any(m in text for m in DISK_FULL_MESSAGES) or (
                isinstance(current, OSError) and current.errno == errno.ENOSPC):
            dependency = "job queue" if isinstance(current, sqlite3.Error) and \
                not isinstance(exc, sa_exc.SQLAlchemyError) else "database"
            return Outage(dependency, f"the disk is full ({_short(current)})",
                          DISK_FULL_RETRY_AFTER_S)
        if redis_errors and isinstance(current, redis_errors):
            return Outage("job queue", _short(current), RETRY_AFTER_S)
        if isinstance(current, sa_exc.DBAPIError):
            if current.connection_invalidated or isinstance(current, sa_exc.InterfaceError):
                return Outage("database", _short(current), RETRY_AFTER_S)
            if isinstance(current, sa_exc.OperationalError):
                if not isinstance(current.orig, sqlite3.Error) or \
                        any(m in text for m in SQLITE_OUTAGE_MESSAGES):
                    return Outage("database", _short(current), RETRY_AFTER_S)
        if isinstance(current, sa_exc.TimeoutError):  # the connection pool is exhausted
            return Outage("database", _short(current), RETRY_AFTER_S)
        if isinstance(current, sqlite3.OperationalError) and \
                any(m in text for m in SQLITE_OUTAGE_MESSAGES):
            return Outage("job queue", _short(current), RETRY_AFTER_S)
    return None


def unreadable_body(cause: BaseException | None) -> dict:
    """The 422 detail of a request body FastAPI could not parse (its 400), from the exception
    that stopped it: nesting too deep (``RecursionError``), bytes that are not UTF-8, or JSON
    that is not well formed."""
    if isinstance(cause, RecursionError):
        return {"field": "body", "reason": "the request body is nested too deeply to be read "
                "(no request needs more than a few levels of JSON nesting)",
                "type": "json_too_deep", "loc": ["body"]}
    if isinstance(cause, UnicodeError):
        return {"field": "body", "reason": "the request body is not valid UTF-8",
                "type": "json_invalid", "loc": ["body"]}
    return {"field": "body", "reason": "the request body is not valid JSON",
            "type": "json_invalid", "loc": ["body"]}


def not_json_body(request: Request, errors) -> bool:
    """Whether a JSON body was refused only because it came as another media type (a form, a
    text): FastAPI then sees no object at ``body``.  Such a request is a 415, not a 422."""
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if not kind or kind == "application/json" or kind.endswith("+json"):
        return False
    return any(tuple(e.get("loc", ())) == ("body",)
               and e.get("type") in ("model_attributes_type", "dict_type", "missing")
               for e in errors)


def quota_details(exc) -> list[dict]:
    """The body entries of a 429 for ``app.jobs.service.QuotaExceeded``: the field names the
    quota (``quota.jobs`` or ``quota.cases``)."""
    return [{"field": f"quota.{exc.quota}", "reason": str(exc), "type": "quota_exceeded"}]


def install_error_handlers(app: FastAPI) -> None:
    from app.jobs.service import QuotaExceeded

    @app.exception_handler(QuotaExceeded)
    async def _quota(request: Request, exc: QuotaExceeded):
        return JSONResponse(status_code=429, content={"detail": quota_details(exc)},
                            headers={"Retry-After": str(QUOTA_RETRY_AFTER_S)})

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError):
        errors = exc.errors()
        if not_json_body(request, errors):
            kind = request.headers.get("content-type", "").split(";")[0].strip()
            return JSONResponse(status_code=415, content={"detail": [{
                "field": "body", "reason": f"the request body must be JSON (Content-Type: "
                f"application/json), not {kind}", "type": "unsupported_media_type",
                "loc": ["body"]}]})
        return JSONResponse(status_code=422, content={"detail": validation_details(errors)})

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException):
        if exc.status_code == 400:  # a body that cannot be parsed at all: bad input too
            return JSONResponse(status_code=422,
                                content={"detail": [unreadable_body(exc.__cause__)]})
        detail = exc.detail
        if not isinstance(detail, list):
            detail = [{"field": "", "reason": str(detail), "type": "http_error"}]
        headers = getattr(exc, "headers", None)
        templates = getattr(request.app.state, "route_templates", None)
        if exc.status_code == 405 and templates is not None:
            methods = templates.allowed_methods(request.scope)
            if methods:
                headers = {**(headers or {}), "Allow": ", ".join(methods)}
        return JSONResponse(status_code=exc.status_code, content={"detail": detail},
                            headers=headers)

    @app.exception_handler(SolverError)
    async def _solver(request: Request, exc: SolverError):
        return JSONResponse(status_code=422, content={"detail": solver_details(exc)})
