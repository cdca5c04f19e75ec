"""``/v1/batches``: many encounter cases at once (JSON or CSV), run as one job."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, HTTPException, Query, Request, Response
from starlette.concurrency import run_in_threadpool

from app.api.deps import Principal, require_scope
from app.api.responses import json_response, streamed
from app.jobs import batch_tasks  # noqa: F401 - registers the batch task
from app.jobs.queue import get_queue
from app.jobs.service import job_out, submit_job
from app.schemas.base import ERROR_RESPONSES, ErrorResponse
from app.schemas.batch import BatchOut, BatchSubmittedOut
from app.schemas.encounter import ENCOUNTER_EXAMPLE
from app.schemas.units import Clearance
from app.services.batches import (
    BATCH_KIND,
    CSV_INPUT_COLUMNS,
    MAX_CASES,
    MAX_CSV_BYTES,
    RESULT_COLUMNS,
    ParsedBatch,
    batch_case_count,
    batch_submitted,
    iter_batch_cases_json,
    iter_batch_csv,
    parse_batch_csv,
    parse_batch_json,
)
from app.services.job_results import json_array, json_with, load_job

router = APIRouter(prefix="/v1", tags=["batches"], responses=ERROR_RESPONSES)

CSV_TYPES = ("text/csv", "application/csv")
JSON_TYPES = ("application/json",)

_COLUMN_TABLE = "\n".join(f"| `{name}` | {text} |" for name, text in CSV_INPUT_COLUMNS.items())

POST_DESCRIPTION = f"""Queue many encounter cases as one job (kind `batch`).

**Body**, either
- JSON (`Content-Type: application/json`): `{{"cases": [EncounterRequest, ...],
  "required_ukc_m": 1.0}}` (`required_ukc_m` optional: the default of the cases that give
  none) or a bare list of cases; or
- CSV (`Content-Type: text/csv`, UTF-8; the file itself as the body, e.g.
  `curl --data-binary @cases.csv -H 'Content-Type: text/csv'`; multipart uploads are not
  accepted): a header row, then one case per row. Columns in any order; a blank cell takes the
  default:

| column | meaning |
|---|---|
{_COLUMN_TABLE}

At most {MAX_CASES} cases per batch, and a CSV of at most {MAX_CSV_BYTES} bytes (the service's
request body limit applies too). Each case is validated on its own: the invalid ones are
listed in `invalid_rows` (CSV: the spreadsheet row, the header being row 1, and the column;
JSON: the case's position counting from 1, and the field path inside it) and reported again in
the job's result, the others are solved. A batch whose every case is invalid is still
accepted. Only a body that cannot be read as a batch at all is answered 422.

`required_ukc_m` (query) is the default required keel clearance of every case that gives none
(a JSON body's own `required_ukc_m` takes precedence).

Answer 202: the job, `cases`, `valid_cases` and `invalid_rows`. Follow it with
`GET /v1/batches/{{id}}` (or `GET /v1/jobs/{{id}}`)."""

GET_DESCRIPTION = f"""The batch's job (`status`, `progress`, ...), the rows refused at
submission, and, once `status` is `done`, the result document: `summary` (`total`, `done`,
`invalid`, `failed`, `cached`), `page` and `cases`, one flat row per case in row order.

`?limit=&offset=` page the case rows (default: all of them, from the first): `page` gives
`offset`, `limit`, `returned`, `total` and `next`, the address of the next page (null after
the last). Only the stored chunks holding the page are read, and the answer is streamed.

`Accept: text/csv` or `?format=csv` gives the result as CSV with the columns
{", ".join(f"`{c}`" for c in RESULT_COLUMNS)}, streamed row by row: `status` is `done`,
`invalid` (field and reason) or `failed` (reason: the error); per ship (`ship_`, `other_`) the
steady and peak sinkage at the LCF, bow and stern (m, positive down), the steady trim and the
extreme trims bow-down and stern-down (deg, positive bow-down), the minimum keel clearance (m),
where (`bow`/`stern`) and when (s), and the verdict against `required_ukc_m`; warnings joined
with `"; "`. The CSV of a batch that is not done is answered 409."""

REQUEST_BODY = {
    "required": True,
    "content": {
        "application/json": {
            "schema": {
                "title": "BatchRequest",
                "oneOf": [
                    {"type": "object", "additionalProperties": False, "required": ["cases"],
                     "properties": {
                         "cases": {"type": "array", "minItems": 1, "maxItems": MAX_CASES,
                                   "items": {"$ref": "#/components/schemas/EncounterRequest"}},
                         "required_ukc_m": {"anyOf": [{"type": "number", "minimum": 0,
                                                       "maximum": 100}, {"type": "null"}],
                                            "description": "Default required keel "
                                            "clearance, m."}}},
                    {"type": "array", "minItems": 1, "maxItems": MAX_CASES,
                     "items": {"$ref": "#/components/schemas/EncounterRequest"}},
                ],
            },
            "example": {"cases": [ENCOUNTER_EXAMPLE, {**ENCOUNTER_EXAMPLE,
                                                      "separation_m": 120.0}],
                        "required_ukc_m": 1.0},
        },
        "text/csv": {
            "schema": {"type": "string", "description": "Header row, then one case per row."},
            "example": ("ship_name,ship_hull,ship_speed_kn,other_name,other_hull,other_speed_kn,"
                        "kind,separation_m,depth_m,required_ukc_m\n"
                        "Alpha,gourlay_containership,15,Bravo,gourlay_bulk_carrier,10,head_on,"
                        "200,15,1.0\n"),
        },
    },
}


def _media_type(request: Request) -> tuple[str, str | None]:
    """The request's media type (lower case, no parameters) and its charset, if any."""
    header = request.headers.get("content-type", "")
    media, *parameters = (part.strip() for part in header.split(";"))
    charset = None
    for parameter in parameters:
        key, _, value = parameter.partition("=")
        if key.strip().lower() == "charset":
            charset = value.strip().strip('"') or None
    return media.lower(), charset


def _unsupported(media: str) -> HTTPException:
    reason = ("send JSON with Content-Type: application/json, or the CSV file itself as the "
              "body with Content-Type: text/csv")
    if media.startswith("multipart/"):
        reason = "multipart uploads are not accepted: " + reason
    return HTTPException(415, detail=[{"field": "Content-Type", "reason": f"{reason} (got "
                                       f"{media[:100]!r})", "type": "unsupported_media_type"}])


def parse_body(body: bytes, media: str, charset: str | None,
               required_ukc_m: float | None) -> ParsedBatch:
    """The batch in a request body of media type ``media`` (empty: JSON or CSV, by its first
    character)."""
    if not media:
        media = "application/json" if body.lstrip()[:1] in (b"{", b"[") else "text/csv"
    if media in JSON_TYPES or media.endswith("+json"):
        return parse_batch_json(body, required_ukc_m)
    if media in CSV_TYPES:
        return parse_batch_csv(body, required_ukc_m, charset=charset)
    raise _unsupported(media)


def _submit(request: Request, body: bytes, media: str, charset: str | None,
            required_ukc_m: float | None, principal: Principal) -> dict:
    batch = parse_body(body, media, charset, required_ukc_m)
    state, settings = request.app.state, request.app.state.settings
    queue = getattr(state, "queue", None) or get_queue(settings)
    job = submit_job(state.engine, queue, "batch", batch.payload(), api_key_id=principal.key_id,
                     max_attempts=settings.job_max_attempts, result_ref="/v1/batches/{id}")
    return {**job, "cases": batch.total,
            "valid_cases": len(batch.cases), "invalid_rows": batch.invalid_rows}


@router.post("/batches", status_code=202, response_model=BatchSubmittedOut,
             summary="Queue many encounter cases (JSON or CSV)", description=POST_DESCRIPTION,
             openapi_extra={"requestBody": REQUEST_BODY},
             responses={415: {"model": ErrorResponse, "description": "Neither JSON nor CSV."}})
async def post_batch(request: Request,
                     principal: Annotated[Principal, Depends(require_scope("compute"))],
                     required_ukc_m: Annotated[Clearance | None, Query(
                         description="Default required keel clearance of the cases that "
                         "give none, m.")] = None) -> Response:
    body = await request.body()
    media, charset = _media_type(request)
    answer = await run_in_threadpool(_submit, request, body, media, charset, required_ukc_m,
                                     principal)
    response = json_response(answer, status_code=202)
    response.headers["Location"] = answer["result_ref"]
    return response


def _not_found(batch_id: str) -> HTTPException:
    return HTTPException(404, detail=[{"field": "batch_id", "reason": f"no batch {batch_id!r}",
                                       "type": "not_found"}])


@router.get("/batches/{batch_id}", summary="A batch: its job and, when done, its results "
            "(JSON, a page at a time, or CSV)", description=GET_DESCRIPTION,
            response_model=BatchOut,
            responses={200: {"description": "The batch (JSON), or its results (CSV).",
                             "content": {"text/csv": {"schema": {"type": "string"}}}},
                       409: {"model": ErrorResponse,
                             "description": "CSV asked for a batch that is not done."}},
            dependencies=[Depends(require_scope("read"))])
def read_batch(batch_id: str, request: Request,
               format: Annotated[Literal["json", "csv"] | None, Query(
                   description="csv: the results as CSV (as `Accept: text/csv`).")] = None,
               limit: Annotated[int, Query(ge=1, le=MAX_CASES, description="JSON: at most "
                                           "this many case rows (default: all).")] = MAX_CASES,
               offset: Annotated[int, Query(ge=0, le=MAX_CASES, description="JSON: the "
                                            "first case row given, counting from 0.")] = 0
               ) -> Response:
    engine = request.app.state.engine
    job = load_job(engine, batch_id, BATCH_KIND, with_payload=False)
    if job is None:
        raise _not_found(batch_id)
    wants_csv = format == "csv" or (format is None and "text/csv" in request.headers.get(
        "accept", ""))
    done = job.status == "done" and job.result is not None
    if wants_csv:
        if not done:
            raise HTTPException(409, detail=[{
                "field": "batch_id", "reason": f"the batch is {job.status}: its results are "
                "ready when its status is done", "type": "not_ready"}])
        return streamed((row.encode() for row in iter_batch_csv(engine, job.id, job.result)),
                        "text/csv", headers={
                            "Content-Disposition": f'attachment; filename="batch-{job.id}.csv"'})
    valid, invalid_rows = batch_submitted(engine, job.id)
    head = {**job_out(job), "cases": valid + len(invalid_rows), "invalid_rows": invalid_rows}
    if not done:
        return json_response({**head, "result": None})
    total = batch_case_count(job.result)
    following = offset + limit
    page = {"offset": offset, "limit": limit, "returned": max(0, min(limit, total - offset)),
            "total": total, "next": f"/v1/batches/{job.id}?offset={following}&limit={limit}"
            if following < total else None}
    rows = json_array(iter_batch_cases_json(engine, job.id, job.result, offset, limit))
    result = json_with({"summary": job.result["summary"], "page": page}, "cases", rows)
    return streamed(json_with(head, "result", result), "application/json")
