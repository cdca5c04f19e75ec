"""``/v1/batches``: many encounter cases run as one job.

The request body is parsed by :mod:`app.services.batches` (each case is validated on its own,
so that one bad case does not refuse the batch); the models here document the answers.  The
job fields are those of ``GET /v1/jobs/{id}`` and may grow, so these models allow more fields.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from app.services.batches import MAX_CASES


class _Open(BaseModel):
    model_config = ConfigDict(extra="allow")


class InvalidRowOut(_Open):
    """A case refused by its validation: where, which field, and why."""

    row: int = Field(description="CSV: the spreadsheet row (the header is row 1, the first "
                     "case row 2). JSON: the case's position in `cases`, counting from 1.")
    field: str = Field(description="The input at fault: a CSV column name, or the field path "
                       "inside the JSON case (`ship.speed_kn`); empty when no single field is.")
    reason: str
    ship_name: str | None = None
    other_name: str | None = None


class BatchCaseOut(_Open):
    """One case of a batch's result: a flat, CSV-friendly row (see the CSV columns)."""

    row: int
    status: Literal["done", "invalid", "failed"]
    encounter_id: str | None = Field(description="GET /v1/encounters/{id} gives the full "
                                     "answer with its histories.")
    cached: bool | None = Field(description="Served from a stored encounter.")
    ship_name: str | None
    other_name: str | None
    warnings: list[str]
    field: str | None = Field(description="Invalid cases: the input at fault.")
    reason: str | None = Field(description="Invalid cases: why; failed cases: the error.")


class BatchSummaryOut(BaseModel):
    model_config = ConfigDict(extra="forbid")

    total: int
    done: int
    invalid: int
    failed: int
    cached: int = Field(description="Done cases served from stored encounters.")


class BatchPageOut(BaseModel):
    """Which case rows ``cases`` holds (``?offset=&limit=``)."""

    model_config = ConfigDict(extra="forbid")

    offset: int = Field(ge=0, le=MAX_CASES, description="Position of the first row given, "
                        "from 0.")
    limit: int = Field(ge=1, le=MAX_CASES, description="Most rows asked for.")
    returned: int = Field(ge=0, le=MAX_CASES, description="Rows given in `cases`.")
    total: int = Field(ge=0, le=MAX_CASES, description="Rows of the whole result (one per "
                       "case).")
    next: str | None = Field(description="The next page, or null after the last.")


class BatchResultOut(BaseModel):
    model_config = ConfigDict(extra="forbid")

    summary: BatchSummaryOut
    page: BatchPageOut
    cases: list[BatchCaseOut] = Field(description="One row per case, in row order: the rows "
                                      "of the page asked for (default: all).")


class BatchSubmittedOut(_Open):
    """``POST /v1/batches``: the queued job, and what the validation already refused."""

    id: str = Field(description="The job id: GET /v1/batches/{id} (or GET /v1/jobs/{id}).")
    status: str
    progress: float
    cases: int = Field(description="Cases in the batch, valid or not.")
    valid_cases: int = Field(description="Cases that passed validation and will be solved.")
    invalid_rows: list[InvalidRowOut]


class BatchOut(_Open):
    """``GET /v1/batches/{id}``: the job, and its result document once it is done."""

    id: str
    status: str = Field(description="queued, running, done, failed or cancelled.")
    progress: float
    cases: int
    invalid_rows: list[InvalidRowOut] = Field(description="Cases refused at submission.")
    result: BatchResultOut | None = Field(description="When the job is done.")
