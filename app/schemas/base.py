"""Base model of every request and response schema: strict types, no unknown fields."""

from pydantic import BaseModel, ConfigDict


class RequestModel(BaseModel):
    """A request body part: unknown fields are refused, numbers must be numbers."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


class ResponseModel(BaseModel):
    model_config = ConfigDict(extra="forbid")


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
                         (422, "Invalid or physically impossible request: the field and the "
                               "reason."),
                         (429, "Rate limit or job quota exceeded (see Retry-After)."))
}
