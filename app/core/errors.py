"""Refusals as the API, the CLI and the services name them: ``{"field", "reason", "type",
"loc"}`` entries, field paths relative to the request body with list indices in brackets
(``ship.hull.sections.x_m[2]``).  Shared by the HTTP error handlers (``app.api.errors``), the
command line and the batch parser; no web framework imported here."""

from __future__ import annotations

from solver.errors import PhysicsError, SolverError


def field_path(loc) -> str:
    """``("body", "ship", "hull", "x_m", 2)`` -> ``"ship.hull.x_m[2]"``."""
    parts: list[str] = []
    for item in loc:
        if item in ("body", "query", "path") and not parts:
            continue
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif "[" in str(item) or "-" in str(item) or ":" in str(item):
            continue  # union tags: pydantic's "function-after[...]", ours "problem:waves"
        else:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts)


DISCRIMINATOR_FIELDS = {"problem_invalid": "problem"}
"""Custom error types of tagged unions, and the field that chooses the member."""


def validation_details(errors) -> list[dict]:
    """Pydantic errors as ``{"field", "reason", "type", "loc"}`` entries (a body that is not
    JSON is named ``body``, with the position and the parser's reason, not as a field)."""
    out = []
    for error in errors:
        if error.get("type") == "json_invalid":
            position = next((x for x in error.get("loc", ())[1:] if isinstance(x, int)), None)
            why = (error.get("ctx") or {}).get("error")
            out.append({"field": "body", "reason": "the request body is not valid JSON"
                        + (f" (at character {position}" if position is not None else "")
                        + (f": {why}" if why else "")
                        + (")" if position is not None else ""),
                        "type": "json_invalid", "loc": ["body"]})
            continue
        reason = error.get("msg", "invalid")
        if reason.startswith("Value error, "):
            reason = reason[len("Value error, "):]
        field = field_path(error.get("loc", ()))
        if error.get("type") in DISCRIMINATOR_FIELDS:
            field = ".".join(p for p in (field, DISCRIMINATOR_FIELDS[error["type"]]) if p)
        out.append({"field": field, "reason": reason,
                    "type": error.get("type", "value_error"),
                    "loc": [str(x) for x in error.get("loc", ())]})
    return out


def solver_details(exc: SolverError) -> list[dict]:
    """A solver refusal (``solver.errors``) as one entry: ``physically_impossible`` for a
    ``PhysicsError``, else ``invalid_input`` (or the error's own ``error_type``)."""
    kind = getattr(exc, "error_type", None) or (
        "physically_impossible" if isinstance(exc, PhysicsError) else "invalid_input")
    parts = exc.field.replace("[", ".").replace("]", "").split(".")
    where = [] if parts[0] == "result" else ["body"]  # a result path, not an input field
    return [{"field": exc.field, "reason": exc.reason, "type": kind, "loc": [*where, *parts]}]
