"""Fast JSON responses for large answers (encounter histories): orjson-encoded bytes; and
streamed answers (stored job results, assembled by :mod:`app.services.job_results`)."""

from __future__ import annotations

import itertools
from collections.abc import Iterable

import orjson
from fastapi import Response
from fastapi.responses import StreamingResponse


def json_response(content, status_code: int = 200, location: str | None = None) -> Response:
    """``content`` (plain data) as an ``application/json`` response, encoded by orjson;
    ``location`` (a 201's or 202's resource) as its ``Location`` header."""
    return Response(orjson.dumps(content), status_code=status_code,
                    media_type="application/json",
                    headers=None if location is None else {"Location": location})


def streamed(pieces: Iterable[bytes | str], media_type: str,
             headers: dict[str, str] | None = None) -> Response:
    """A ``StreamingResponse`` of ``pieces``, the first one read before the answer starts, so
    that a database outage met there is still an ordinary 503 (a failure later can only cut the
    body short)."""
    iterator = iter(pieces)
    try:
        first = next(iterator)
    except StopIteration:
        return Response(b"", media_type=media_type, headers=headers)
    return StreamingResponse(itertools.chain([first], iterator), media_type=media_type,
                             headers=headers)
