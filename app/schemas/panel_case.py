"""``GET /v1/panel-cases``: the bundled two-ship wave cases of Yuan, Incecik & Day 2014 section 5,
and ready ``POST /v1/panel-runs`` bodies that rerun them."""

from __future__ import annotations

from pydantic import Field

from app.schemas.base import ResponseModel


class CaseRadiiOut(ResponseModel):
    """Radii of gyration about axes through the centre of gravity, m."""

    roll_m: float
    pitch_m: float
    yaw_m: float


class SetupCorrectionsOut(ResponseModel):
    """Additional inertia, damping and restoring of a model's set-up (Yuan, Incecik & Day 2014
    Table 3), non-dimensional (``solver.panel.cases.SetupCorrections``), for ``ij`` = 33, 55, 35."""

    modes: list[str] = Field(description="The ij of each value: 33, 55, 35 (= 53).")
    inertia: list[float] = Field(description="I33 / (rho V), I55 / (rho V L^2), "
                                 "I35 / (rho V L).")
    damping: list[float] = Field(description="B33 / (rho V sqrt(g/L)), B55 / (rho V L^2 "
                                 "sqrt(g/L)), B35 / (rho V L sqrt(g/L)).")
    restoring: list[float] = Field(description="C33 / (rho g A_w), C55 / (rho g A_w L^2), "
                                   "C35 / (rho g A_w L).")
    source: str


class CaseShipOut(ResponseModel):
    """One ship of a case, as the paper's tables give it."""

    name: str
    hull: str = Field(description="Bundled hull (GET /v1/hulls).")
    lpp_m: float
    mass_kg: float = Field(description="The table's displacement.")
    hull_mass_kg: float = Field(description="rho x the displaced volume of the bundled hull: "
                                "the mass a wave run gives the ship.")
    lcg_from_midships_m: float = Field(description="The table's X_G, forward of midships.")
    lcg_m: float = Field(description="The same from the AP (the request's lcg_m).")
    vcg_m: float = Field(description="The table's Z_G, above the calm waterline (negative: "
                         "below).")
    radii_of_gyration: CaseRadiiOut
    restrained_dofs: list[str]
    free_dofs: list[str]
    n_body_panels: int = Field(description="Panels on its wetted surface in the paper.")
    roll_damping_fraction: float | None = Field(description="Fraction of critical roll "
                                                "damping (Yuan, Incecik & Day 2014 eq 42), when "
                                                "the paper gives one.")
    viscous_roll_damping_ratio: float | None = Field(description="B44v / B44 at the case's "
                                                     "speed, when the paper gives it instead.")
    viscous_roll_damping_ratio_zero_speed: float | None
    roll_centre_z_m: float | None = Field(description="Height above the calm waterline of the "
                                          "axis the set-up makes the model roll about.")
    setup_corrections: SetupCorrectionsOut | None
    source: str


class CaseFreeSurfaceOut(ResponseModel):
    """The paper's free-surface truncation and panel counts
    (Yuan, Incecik & Day 2014 Figs 8, 11)."""

    upstream_m: float
    downstream_m: float
    beside_a_m: float
    beside_b_m: float
    n_free_surface_panels: int
    n_control_surface_panels: int
    note: str


class CaseWavePatternOut(ResponseModel):
    """A wave-pattern figure of the paper."""

    figures: str
    wavelength_over_length_b: float = Field(description="lambda / L_b.")
    froude_number: float = Field(description="On L_a.")
    tau: float = Field(description="U omega_e / g.")


class PanelCaseOut(ResponseModel):
    """A bundled two-ship wave case (``solver.panel.cases.WaveCase``)."""

    name: str
    description: str
    source: str
    ships: list[CaseShipOut] = Field(description="Ship_a, then Ship_b.")
    ship_b_side: str = Field(description="\"port\" or \"starboard\" of Ship_a.")
    transverse_distance_m: float = Field(description="d_t, between the centre planes.")
    longitudinal_distance_m: float = Field(description="d_l = x_G^a - x_G^b: Ship_a's G "
                                           "ahead of Ship_b's.")
    midships_offset_m: float = Field(description="Ship_b's midships ahead of Ship_a's (the "
                                     "request's longitudinal_offset_m).")
    speed_m_s: float
    speed_kn: float
    froude_number: float = Field(description="U / sqrt(g L_a).")
    heading_deg: float = Field(description="180: head seas.")
    density_kg_m3: float
    gravity_m_s2: float
    depth_m: float | None = Field(description="None: deep water.")
    wavelength_over_length_range: list[float] = Field(description="lambda / L_a assumed to "
                                                      "span the paper's motion figures.")
    named_wavelength_over_length: list[float] = Field(description="lambda / L_a the text "
                                                      "names.")
    comparison_speeds_m_s: list[float]
    comparison_speeds_kn: list[float]
    single_ship_comparison: bool = Field(description="Whether the paper also computed each "
                                         "ship alone.")
    free_surface: CaseFreeSurfaceOut
    wave_pattern_cases: list[CaseWavePatternOut]
    notes: list[str] = Field(description="What the case assumes.")


class PanelCaseListOut(ResponseModel):
    cases: list[PanelCaseOut]


class PanelCaseRequestOut(ResponseModel):
    """A case and the ``POST /v1/panel-runs`` body that reruns it."""

    case: PanelCaseOut
    speed_kn: float = Field(description="Speed of the request (the case's unless "
                            "overridden).")
    speed_m_s: float
    froude_number: float = Field(description="Of the request's speed, on L_a.")
    n_wavelengths: int = Field(description="Wavelengths in the request.")
    request: dict = Field(description="Ready to POST to /v1/panel-runs (validated as its "
                          "\"problem\": \"waves\" body).")
    notes: list[str] = Field(description="What the request leaves out of the case or "
                             "assumes.")
