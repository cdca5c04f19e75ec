"""Base model of every request and response schema: strict types, no unknown fields."""

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field


class RequestModel(BaseModel):
    """A request body part: unknown fields are refused, numbers must be numbers."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class ResponseModel(BaseModel):
    model_config = ConfigDict(extra="forbid")


class JobStateOut(ResponseModel):
    """A job as ``GET /v1/jobs/{id}`` shows it (``app.jobs.service.job_out``)."""

    id: str
    kind: str
    status: str = Field(description="queued, running, done, failed or cancelled.")
    progress: float = Field(ge=0.0, le=1.0)
    message: str | None
    error: str | None
    attempts: int
    max_attempts: int
    result_ref: str | None
    created_at: str | None
    started_at: str | None
    finished_at: str | None
    heartbeat_at: str | None
    cancel_requested: bool
    tenant: str = Field(description="The tenant that submitted it (owns what it stores).")


class StoredAnswerJobOut(JobStateOut):
    """A check or transit queued as a job (its POST answered 202), as ``GET /v1/jobs/{id}``
    shows it; its answer is at ``result_ref`` once ``status`` is ``done``."""

    id: str = Field(description="The job's id, which the stored answer keeps.")
    kind: Literal["transit", "ukc_check"]
    status: Literal["queued", "running", "done", "failed", "cancelled"]
    progress: float = Field(ge=0.0, le=1.0, description="Fraction of the route points (a "
                            "transit) or of the searches' checks (a point check) done.")
    cached: bool = Field(description="An identical request's job, queued before.")


class ErrorDetail(BaseModel):
    field: str
    reason: str
    type: str
    loc: list[str] | None = None


class ErrorResponse(BaseModel):
    """Body of every refused request (401, 403, 404, 413, 422, 429)."""

    detail: list[ErrorDetail]


ERROR_RESPONSES = {
    status: {"model": ErrorResponse, "description": text}
    for status, text in ((401, "No valid API key."), (403, "The key lacks the scope."),
                         (404, "No such stored object."), (413, "Request body too large."),
                         (415, "The body is not JSON (Content-Type: application/json)."),
                         (422, "Invalid or physically impossible request: the field and the "
                               "reason."),
                         (429, "Rate limit or job quota exceeded (see Retry-After)."))
}
