"""Physical ranges of the request fields, declared once (issue 16, item 3).

Every numeric field of a request model takes one of these types, so that its range is
checked by pydantic (a 422 naming the field) and shown in the OpenAPI schema (``minimum``,
``maximum``, ``exclusiveMinimum``, ...) with a description carrying its unit.  Non-finite
numbers (NaN, infinities) are refused by every one of them.

The ranges are physical, not numerical: they hold every real ship and water from a towing-tank
model (the bundled Ronaess LNG carrier model is 2.28 m long, the Wigley hull scaled by 0.1 is
10 m) to the largest ship afloat, and keep the solver far from overflow.  The solver checks
its own, wider limits again for library users (:mod:`solver.validation`).

A new request model (the UKC check, ...) uses these types, e.g.::

    from app.schemas.units import Depth, Length, Speed

    class UkcCheckRequest(RequestModel):
        depth_m: Depth = Field(description="Charted depth, m.")
        speed_kn: Speed = Field(description="Speed through the water, knots.")

and :func:`quantity` for a range not listed here.
"""

from __future__ import annotations

import math
import re
from datetime import UTC, date, datetime, time
from typing import Annotated, Any

from pydantic import AfterValidator, BeforeValidator, Field


def quantity(unit: str, *, ge: float | None = None, gt: float | None = None,
             le: float | None = None, lt: float | None = None, what: str = "") -> Any:
    """A finite float type in a range, described with its unit (``"m"``, ``"kn"``, ``"-"``).

    A lower bound ``ge=0`` is checked with the words "must not be negative" (as the solver
    says it), and still shown as ``minimum: 0`` in the schema."""
    low = f"{ge:g} <=" if ge is not None else (f"{gt:g} <" if gt is not None else "")
    high = f"<= {le:g}" if le is not None else (f"< {lt:g}" if lt is not None else "")
    words = f"{what}, {unit}" if what else unit
    description = f"{words} ({low} x {high}).".replace("( x", "(x").replace("x )", "x)")
    if ge == 0.0:
        return Annotated[float, Field(gt=gt, le=le, lt=lt, allow_inf_nan=False,
                                      description=description,
                                      json_schema_extra={"minimum": 0.0}),
                         AfterValidator(_not_negative)]
    return Annotated[float, Field(ge=ge, gt=gt, le=le, lt=lt, allow_inf_nan=False,
                                  description=description)]


def _not_negative(value: float) -> float:
    if value < 0.0:
        raise ValueError(f"must not be negative (got {value:g})")
    return value


MIN_LENGTH_M = 0.5
"""Shortest ship length accepted, m (towing-tank models are 2-10 m)."""
MAX_LENGTH_M = 600.0
"""Longest ship length accepted, m (the largest ships afloat are under 460 m)."""
MAX_COORDINATE_M = 10_000.0
"""Largest positions along or across a ship or channel, m (+-10 km)."""
MIN_DEPTH_M, MAX_DEPTH_M = 0.1, 1000.0
"""Water depths of the shallow-water service, m."""
MAX_WAVE_DEPTH_M = 10_000.0
"""Deepest water of a wave run, m (deep water: leave the depth out)."""
MIN_WIDTH_M, MAX_WIDTH_M = 0.1, 20_000.0
"""Canal and trench widths, m (wider is open water)."""
MAX_AREA_M2 = 1e5
"""Largest section area, m^2."""
MAX_VOLUME_M3 = 1e7
"""Largest displaced volume, m^3."""
MAX_SPEED_KN = 60.0
"""Fastest speed through the water, knots."""
MIN_DENSITY_KG_M3, MAX_DENSITY_KG_M3 = 900.0, 1100.0
"""Water densities, kg/m^3 (fresh to heavy brine)."""
MIN_FREQUENCY_RAD_S, MAX_FREQUENCY_RAD_S = 0.01, 20.0
"""Wave frequencies, rad/s."""

Length = quantity("m", ge=MIN_LENGTH_M, le=MAX_LENGTH_M, what="Length")
"""A ship's length (Lpp), m."""
Beam = quantity("m", ge=0.01, le=200.0, what="Beam")
"""A ship's beam, m."""
Draft = quantity("m", ge=0.01, le=100.0, what="Draft")
"""A draft (keel depth below the waterline, or above the base line), m."""
HalfBreadth = quantity("m", ge=0.0, le=100.0, what="Half-breadth")
SectionBeam = quantity("m", ge=0.0, le=200.0, what="Waterline beam")
KeelDepth = quantity("m", ge=0.0, le=100.0, what="Keel depth below the waterline")
Height = quantity("m", ge=-100.0, le=100.0, what="Height")
"""A vertical position (above the base line or the waterline), m."""
Trim = quantity("m", ge=-50.0, le=50.0, what="Trim T_FP - T_AP")
Extent = quantity("m", ge=0.0, le=MAX_LENGTH_M, what="Length")
"""A non-negative length along a ship (overhangs), m."""
Coordinate = quantity("m", ge=-MAX_COORDINATE_M, le=MAX_COORDINATE_M, what="Position")
"""A position along or across a ship or channel (stations, LCB, track offsets), m."""
Area = quantity("m^2", ge=0.0, le=MAX_AREA_M2, what="Area")
Volume = quantity("m^3", ge=1e-4, le=MAX_VOLUME_M3, what="Volume")
Depth = quantity("m", gt=MIN_DEPTH_M, le=MAX_DEPTH_M, what="Water depth")
WaveDepth = quantity("m", gt=MIN_DEPTH_M, le=MAX_WAVE_DEPTH_M, what="Water depth")
Width = quantity("m", ge=MIN_WIDTH_M, le=MAX_WIDTH_M, what="Width")
Distance = quantity("m", ge=0.01, le=2 * MAX_COORDINATE_M, what="Distance")
"""A positive distance between two ships, m."""
Clearance = quantity("m", ge=0.0, le=100.0, what="Keel clearance")
Speed = quantity("kn", ge=0.0, le=MAX_SPEED_KN, what="Speed")
Density = quantity("kg/m^3", ge=MIN_DENSITY_KG_M3, le=MAX_DENSITY_KG_M3, what="Density")
Coefficient = quantity("-", gt=0.0, le=1.0, what="Form coefficient")
Fraction = quantity("-", ge=0.0, le=1.0, what="Fraction")
Scale = quantity("-", ge=0.01, le=20.0, what="Geometric scale factor")
Radius = quantity("m", ge=0.01, le=MAX_LENGTH_M, what="Radius of gyration")
Angle = quantity("deg", ge=-360.0, le=360.0, what="Angle")
Frequency = quantity("rad/s", ge=MIN_FREQUENCY_RAD_S, le=MAX_FREQUENCY_RAD_S,
                     what="Wave frequency")
WavelengthRatio = quantity("-", ge=0.1, le=20.0, what="Wavelength over Lpp")

_EPOCH = re.compile(r"\s*[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?\s*")


def _timestamp(value: Any) -> Any:
    """A date (midnight UTC) or an ISO 8601 time (UTC when it has no zone); never a number."""
    if isinstance(value, bool) or isinstance(value, int | float) or (
            isinstance(value, str) and _EPOCH.fullmatch(value)):
        raise ValueError("must be an ISO 8601 date or date-time (2026-12-21, "
                         "2026-12-21T10:00:00Z), not an epoch number")
    if isinstance(value, str):
        text = value.strip()
        try:
            if len(text) == 10:
                value = datetime.combine(date.fromisoformat(text), time(0), UTC)
            else:
                value = datetime.fromisoformat(text.replace("z", "Z"))
        except ValueError as exc:
            raise ValueError("must be an ISO 8601 date or date-time (2026-12-21, "
                             "2026-12-21T10:00:00Z)") from exc
    if isinstance(value, datetime):
        if value.tzinfo is None:
            value = value.replace(tzinfo=UTC)
        if not math.isfinite(value.timestamp()):
            raise ValueError("is out of range")
    return value


Timestamp = Annotated[datetime, BeforeValidator(_timestamp),
                      Field(description="An ISO 8601 date (midnight UTC) or date-time (UTC "
                            "when it carries no zone).", examples=["2026-12-21T00:00:00Z"])]
"""A point in time given as a date or an ISO 8601 time (query parameters ``since``/``until``)."""
