"""Fast JSON responses for large answers (encounter histories): orjson-encoded bytes; and
streamed answers (stored job results), assembled from pieces without holding them whole."""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator

import orjson
from fastapi import Response
from fastapi.responses import StreamingResponse


def json_response(content, status_code: int = 200) -> Response:
    """``content`` (plain data) as an ``application/json`` response, encoded by orjson."""
    return Response(orjson.dumps(content), status_code=status_code,
                    media_type="application/json")


def json_with(document: dict, key: str, value: Iterable[bytes]) -> Iterator[bytes]:
    """The JSON object ``document`` with ``key`` added last, its value the encoded JSON given
    in pieces (``value``, e.g. :func:`json_array` or chunks of a stored document)."""
    if not document or key in document:
        raise ValueError("json_with needs a non-empty document without the key")
    yield orjson.dumps(document)[:-1] + b"," + orjson.dumps(key) + b":"
    yield from value
    yield b"}"


def json_array(pieces: Iterable[list[bytes]]) -> Iterator[bytes]:
    """A JSON array of encoded elements given a list at a time."""
    yield b"["
    first = True
    for elements in pieces:
        if elements:
            yield (b"" if first else b",") + b",".join(elements)
            first = False
    yield b"]"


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
