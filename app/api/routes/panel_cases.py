"""``/v1/panel-cases``: the bundled two-ship wave cases of Yuan, Incecik & Day 2014 section 5, and
ready ``POST /v1/panel-runs`` bodies that rerun them."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, HTTPException, Path, Query

from app.api.deps import require_scope
from app.schemas.base import ERROR_RESPONSES
from app.schemas.panel_case import PanelCaseListOut, PanelCaseRequestOut
from app.schemas.units import Speed
from app.services.panel_cases import (
    DEFAULT_WAVELENGTHS,
    MAX_WAVELENGTHS,
    UnknownCase,
    case_request,
    list_cases,
)
from solver.panel.cases import WAVE_CASES

router = APIRouter(prefix="/v1", tags=["panel cases"], responses=ERROR_RESPONSES)

CASE_DESCRIPTION = """One bundled case and `request`: a body for `POST /v1/panel-runs`
(`"problem": "waves"`) that reruns the paper's condition -- both ships on their bundled hulls
with the tables' centres of gravity, radii of gyration, the experiments' restraints and the
paper's roll damping fractions, Ship_b to port at the paper's distances, the paper's forward
speed (or `speed_kn`), head seas, the case's water, and wavelengths over the figures' range
(`n_wavelengths` evenly spaced, plus the ratios the text names). `notes` says what the request
cannot carry (the table mass when it differs from the hull's displacement, the set-up
corrections, viscous roll damping as B44v/B44, the set-up's roll centre, the paper's
free-surface truncation) and what it assumes."""


@router.get("/panel-cases", response_model=PanelCaseListOut,
            summary="The bundled two-ship wave cases of Yuan, Incecik & Day 2014 (section 5)",
            dependencies=[Depends(require_scope("read"))])
def read_panel_cases() -> dict:
    return {"cases": list_cases()}


@router.get("/panel-cases/{name}", response_model=PanelCaseRequestOut,
            summary="A bundled wave case and the panel-run body that reruns it",
            description=CASE_DESCRIPTION, dependencies=[Depends(require_scope("read"))])
def read_panel_case(
        name: Annotated[str, Path(examples=list(WAVE_CASES)[:1],
                                  description="A bundled case (GET /v1/panel-cases).")],
        speed_kn: Annotated[Speed | None, Query(
            description="Forward speed, knots (default: the paper's; 0 for its zero-speed "
            "comparison).")] = None,
        n_wavelengths: Annotated[int, Query(
            ge=2, le=MAX_WAVELENGTHS, description="Evenly spaced wavelengths over the case's "
            "range (the ratios the paper names are added).")] = DEFAULT_WAVELENGTHS) -> dict:
    try:
        return case_request(name, n_wavelengths=n_wavelengths, speed_kn=speed_kn)
    except UnknownCase as exc:
        raise HTTPException(404, detail=[{"field": "name", "reason": exc.reason,
                                          "type": "not_found"}]) from exc
