"""Large job results, kept out of the job row (``job_results``) and read back in chunks.

A task returns its whole result document; a *splitter* registered for the job's kind
(:func:`register_splitter`) turns it into a small summary, kept in ``jobs.result``, and named
parts -- a batch's case rows as NDJSON (one JSON row per line), a panel run's result document
as JSON, a wave run's netCDF dataset as bytes -- stored in chunks (:func:`chunk_parts`) in the
transaction that marks the job done (:func:`app.jobs.runner.run_job`).  The summary carries
the index of its parts under :data:`PARTS_KEY` (media type, size, records); a result without
it was stored whole in the job row by an earlier release and is read from there.

Reading never loads more than it serves: :func:`iter_part` yields a part chunk by chunk, each
read in its own short transaction; :func:`iter_record_page` reads only the chunks that hold a page
of records.

Why a table in the same database rather than files (or an S3-compatible store): the chunks are
written in the job's own final transaction, so a job is ``done`` with all its parts or not at
all on SQLite and PostgreSQL alike, a re-run replaces them atomically, they go with their job
(``ON DELETE CASCADE``) and backups, replicas and the readiness probe cover them with no other
service to run; results are megabytes (a 5,000-case batch about 6 MB, a wave run's dataset a
few MB), far below the size where object storage pays for its second consistency domain.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import orjson

from app.db import repository
from app.db.engine import session_scope

PARTS_KEY = "stored_parts"
"""Key of the parts index in a job's summary (``jobs.result``)."""
CHUNK_BYTES = 2 ** 20
"""Largest chunk of a part of plain bytes (netCDF, a JSON document), bytes."""
RECORDS_PER_CHUNK = 100
"""Records (NDJSON lines) per chunk of a record part: the granularity of a page read."""
NDJSON = "application/x-ndjson"
JSON = "application/json"
NETCDF = "application/x-netcdf"


@dataclass(frozen=True)
class Part:
    """A named part of a result: plain ``data`` bytes, or ``records`` (one JSON each)."""

    name: str
    media_type: str
    data: bytes | None = None
    records: list[Any] | None = None


Splitter = Callable[[str, dict], tuple[dict, list[Part]]]
"""``(job_id, result) -> (summary, parts)``."""

SPLITTERS: dict[str, Splitter] = {}


def register_splitter(kind: str):
    """Decorator: the function splits the results of jobs of ``kind`` into summary and parts."""

    def decorate(function: Splitter) -> Splitter:
        SPLITTERS[kind] = function
        return function

    return decorate


def chunk_parts(parts: Iterable[Part]) -> tuple[dict[str, dict], list[dict]]:
    """The index of ``parts`` and their chunks as rows of ``job_results``.

    Records are written as NDJSON, :data:`RECORDS_PER_CHUNK` per chunk; bytes in chunks of
    :data:`CHUNK_BYTES`.

    Returns
    -------
    (dict, list of dict)
        ``{name: {"media_type", "size_bytes", "items", "chunks"}}`` (``items`` ``None`` for
        plain bytes) and the chunk rows (``part``, ``seq``, ``media_type``, ``items``,
        ``size_bytes``, ``data``).
    """
    index: dict[str, dict] = {}
    rows: list[dict] = []
    for part in parts:
        if part.records is not None:
            pieces = [(b"".join(orjson.dumps(r) + b"\n"
                                for r in part.records[s:s + RECORDS_PER_CHUNK]),
                       len(part.records[s:s + RECORDS_PER_CHUNK]))
                      for s in range(0, len(part.records), RECORDS_PER_CHUNK)]
            items: int | None = len(part.records)
        else:
            data = part.data or b""
            pieces = [(data[s:s + CHUNK_BYTES], None) for s in range(0, len(data), CHUNK_BYTES)]
            items = None
        for seq, (data, count) in enumerate(pieces):
            rows.append({"part": part.name, "seq": seq, "media_type": part.media_type,
                         "items": count, "size_bytes": len(data), "data": data})
        index[part.name] = {"media_type": part.media_type,
                            "size_bytes": sum(len(d) for d, _ in pieces), "items": items,
                            "chunks": len(pieces)}
    return index, rows


def split_result(kind: str, job_id: str, result: dict) -> tuple[dict, list[dict]]:
    """What a finished job stores: the summary for ``jobs.result`` (with the parts index under
    :data:`PARTS_KEY`) and the chunk rows; a kind without a splitter keeps its whole result in
    the job row (no rows)."""
    splitter = SPLITTERS.get(kind)
    if splitter is None:
        return result, []
    summary, parts = splitter(job_id, result)
    index, rows = chunk_parts(parts)
    return {**summary, PARTS_KEY: index}, rows


def part_info(result: dict | None, part: str) -> dict | None:
    """The index entry of ``part`` in a job's summary; ``None`` for a result stored whole in
    the job row (an earlier release) or without that part."""
    if not result:
        return None
    return (result.get(PARTS_KEY) or {}).get(part)


def _groups(chunks: list[tuple[int, int]]) -> list[list[int]]:
    """Consecutive ``(seq, size_bytes)`` chunks gathered up to :data:`CHUNK_BYTES` a group
    (at least one chunk each): what one read fetches."""
    groups: list[list[int]] = []
    size = 0
    for seq, chunk_bytes in chunks:
        if groups and size + chunk_bytes <= CHUNK_BYTES:
            groups[-1].append(seq)
            size += chunk_bytes
        else:
            groups.append([seq])
            size = chunk_bytes
    return groups


def iter_part(engine, job_id: str, part: str) -> Iterator[bytes]:
    """The bytes of ``part`` of job ``job_id`` in pieces of about :data:`CHUNK_BYTES`: the
    chunk index is read first, then consecutive chunks together up to that size, each group in
    a short transaction of its own."""
    with session_scope(engine) as session:
        index = repository.job_result_index(session, job_id, part)
    for group in _groups([(seq, size) for seq, _items, size in index]):
        with session_scope(engine) as session:
            yield b"".join(repository.job_result_chunks(session, job_id, part, group[0],
                                                        group[-1]))


def read_part(engine, job_id: str, part: str) -> bytes:
    """The whole of ``part`` of job ``job_id`` (for the routes that need all of it)."""
    return b"".join(iter_part(engine, job_id, part))


def iter_record_page(engine, job_id: str, part: str, offset: int, limit: int
                     ) -> Iterator[list[bytes]]:
    """The records ``offset`` to ``offset + limit - 1`` of the NDJSON ``part`` of job
    ``job_id`` (each one JSON document, without its newline), about :data:`CHUNK_BYTES` of
    stored records at a time.

    The chunk index is read first (no data), then only the chunks that hold the page,
    consecutive ones together up to that size, each group in a short transaction of its own.
    """
    with session_scope(engine) as session:
        index = repository.job_result_index(session, job_id, part)
    wanted: dict[int, tuple[int, int]] = {}
    sizes: list[tuple[int, int]] = []
    position, end = 0, offset + limit
    for seq, items, size in index:
        count = items or 0
        low, high = max(offset - position, 0), min(end - position, count)
        if high > low:
            wanted[seq] = (low, high)
            sizes.append((seq, size))
        position += count
        if position >= end:
            break
    for group in _groups(sizes):
        with session_scope(engine) as session:
            chunks = repository.job_result_chunks(session, job_id, part, group[0], group[-1])
        lines: list[bytes] = []
        for seq, data in zip(group, chunks, strict=True):
            low, high = wanted[seq]
            lines.extend(data.splitlines()[low:high])
        yield lines


def iter_records(engine, job_id: str, part: str) -> Iterator[list[Any]]:
    """The records of the NDJSON ``part``, parsed, a piece of :func:`iter_part` at a time."""
    for data in iter_part(engine, job_id, part):
        yield orjson.loads(b"[" + b",".join(line for line in data.splitlines() if line) + b"]")


# --- JSON assembled from pieces (streamed answers) ---------------------------------------------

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


def load_job(engine, job_id: str, kind: str, with_payload: bool = True):
    """The job ``job_id`` of ``kind`` with its summary (``jobs.result``), and its payload
    unless not ``with_payload``, read in a short transaction of its own (a streamed answer
    then reads the parts in others); ``None`` if there is none."""
    with session_scope(engine) as session:
        return repository.get_job_with_result(session, job_id, kind, with_payload=with_payload)
