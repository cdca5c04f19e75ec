"""The UKC check at one place: every allowance at every keel point, against a policy.

At each keel point ``P`` (bow and stern on the keel line at the perpendiculars, the port and
starboard bilges at the widest section, and the point of least clearance along the keel)::

    net UKC(P) = h_0 + delta_nb - k(P) - delta_FW - s(P) - h_heel(P) - z_wave(P) - sum A_i

with ``h_0`` the water depth (charted depth plus water level), ``delta_nb`` a nautical-bottom
offset, ``k(P)`` the static keel depth at the drafts as read, ``delta_FW`` the fresh-water
sinkage (:mod:`solver.ukc.loading`, eq 1), ``s(P)`` the squat (slender-body theory, an
empirical formula, their envelope, or the peak of a passing encounter at that point),
``h_heel`` the bilge drop (:mod:`solver.ukc.heel`, eq 3), ``z_wave`` the wave-induced
vertical motion at its exceedance level and ``A_i`` the fixed allowances.  The check passes
(``go``) when the least net UKC is at least the policy's requirement and the gross ratio
``h / T`` is met; ``margin_m`` is the least net UKC minus the requirement.

The squat and the motions do not depend on the water level except through the depth; a
transit (:mod:`solver.ukc.transit`) therefore evaluates them once per leg.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from solver.constants import GRAVITY_M_S2, KNOT_M_S, SEAWATER_DENSITY_KG_M3
from solver.empirical import FORMULAS, empirical_case, evaluate_all
from solver.errors import InputError, PhysicsError, SolverError
from solver.hull import SectionHull
from solver.passing import EncounterShip, encounter
from solver.squat import Canal, DredgedChannel, OpenWater, Water, steady_squat
from solver.squat.balance import sinkage_at
from solver.ukc.heel import (
    AIR_DENSITY_KG_M3,
    WIND_DRAG_COEFFICIENT,
    bilge_drop_m,
    heel_from_wind_rad,
    heel_in_turn_rad,
)
from solver.ukc.loading import (
    LARGE_DRAFT_CHANGE,
    bilge_radius_m,
    draft_change_fraction,
    fresh_water_sinkage_m,
    metacentric_height_m,
    refloat_wall_sided,
    transverse_metacentre_m,
)
from solver.ukc.policy import Policy
from solver.validation import finite_number, non_negative, positive

SPEED_STEP_KN = 0.1
"""Resolution of the safe-speed search, kn."""
DRAFT_STEP_M = 0.01
"""Resolution of the sailing-draft search, m."""
SPEED_TABLE_FROM_KN = 3.0
KEEL_SCAN_POINTS = 41
SQUAT_METHODS = ("slender_body", "envelope", *FORMULAS)
MOTION_METHODS = ("fast", "strip_theory", "closed_form", "panel", "dvk")
SLENDER_BODY_SOURCE = ("Tuck 1966 (subcritical), Tuck 1967 (supercritical); canals by images; "
                       "dredged channels after Beck, Newman & Tuck 1975")
PASSING_SOURCE = "Gourlay 2009 (two ships passing in shallow water, eq 3, 18)"


# ============================================================================= the inputs
@dataclass(frozen=True)
class UkcShip:
    """The ship as loaded.

    Parameters
    ----------
    hull : SectionHull
        The hull at its own floating position.
    speed_m_s : float
        Speed through the water, m/s.
    draft_aft_m, draft_fwd_m : float, optional
        Drafts at the AP and FP as read in water of ``draft_density_kg_m3``, m (default: the
        hull's own keel depths there).
    heading_deg : float
        Course, degrees true (for the wave direction).
    draft_density_kg_m3 : float
        Density of the water the drafts were read in.
    gm_m, kg_m : float, optional
        Metacentric height, or centre of gravity above the keel, m (heel and roll need one).
    bilge_radius_m : float, optional
        Default: from the midship coefficient (:func:`solver.ukc.loading.bilge_radius_m`).
    roll_radius_m, pitch_radius_m : float, optional
        Radii of gyration, m: roll with the added inertia, pitch of the mass (defaults by
        ``ship_type``, :func:`solver.ukc.gyration.default_radii`).
    ship_type : str
        One of :data:`solver.ukc.gyration.SHIP_TYPES` (default ``unspecified``: the roll
        radius from the IMO weather criterion's roll period, pitch L / sqrt(12)).
    draft_uncertainty_m : float
        Allowance for the uncertainty of the drafts, m.
    track_offset_m : float
        Distance of the track from the channel centreline, m.
    hull_at : callable, optional
        ``hull_at(draft_aft_m, draft_fwd_m) -> SectionHull``: the hull at other drafts (exact
        for an offsets table); default: wall-sided re-flotation of ``hull``.
    """

    hull: SectionHull
    speed_m_s: float
    draft_aft_m: float | None = None
    draft_fwd_m: float | None = None
    heading_deg: float = 0.0
    draft_density_kg_m3: float = SEAWATER_DENSITY_KG_M3
    gm_m: float | None = None
    kg_m: float | None = None
    bilge_radius_m: float | None = None
    roll_radius_m: float | None = None
    pitch_radius_m: float | None = None
    ship_type: str = "unspecified"
    roll_damping_fraction: float | None = None
    draft_uncertainty_m: float = 0.0
    track_offset_m: float = 0.0
    hull_at: Callable[[float, float], SectionHull] | None = None
    floated: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    """Hulls re-floated at drafts already asked for (their source distributions are reused)."""

    def drafts(self) -> tuple[float, float]:
        """``(aft, fwd)`` drafts as read, m."""
        own = self.hull.keel_depth_at(np.array([0.0, self.hull.lpp_m]))
        aft = float(own[0]) if self.draft_aft_m is None else self.draft_aft_m
        fwd = float(own[1]) if self.draft_fwd_m is None else self.draft_fwd_m
        return aft, fwd


@dataclass(frozen=True)
class Site:
    """The water at the place.

    Parameters
    ----------
    depth_m : float
        Water depth now (charted depth plus water level), m.
    density_kg_m3 : float
    channel : OpenWater | Canal | DredgedChannel
    nautical_bottom_offset_m : float
        Depth of the nautical bottom below the charted (echo-sounded) bottom, m: added to the
        depth available to the keel, not to the depth the squat is computed in.
    charted_depth_m, water_level_m : float, optional
        The two parts of ``depth_m`` when known (echoed in the answer).
    """

    depth_m: float
    density_kg_m3: float = SEAWATER_DENSITY_KG_M3
    channel: OpenWater | Canal | DredgedChannel = field(default_factory=OpenWater)
    nautical_bottom_offset_m: float = 0.0
    charted_depth_m: float | None = None
    water_level_m: float | None = None

    def water(self, depth_m: float | None = None) -> Water:
        return Water(self.depth_m if depth_m is None else depth_m, self.density_kg_m3,
                     self.channel)


@dataclass(frozen=True)
class HeelInput:
    """What heels the ship (each part optional; the angles add, to one side).

    ``angle_deg`` a given heel; ``turn_radius_m`` or ``rate_of_turn_deg_min`` a steady turn;
    ``wind_speed_m_s`` with ``wind_direction_deg`` (from, true), ``lateral_area_m2`` and
    ``wind_lever_m`` (windage centroid above half draft; default ``A_L / (2 Lpp) + T / 2``).
    """

    angle_deg: float | None = None
    turn_radius_m: float | None = None
    rate_of_turn_deg_min: float | None = None
    wind_speed_m_s: float | None = None
    wind_direction_deg: float | None = None
    lateral_area_m2: float | None = None
    wind_lever_m: float | None = None


@dataclass(frozen=True)
class PassingInput:
    """The other ship of an encounter: the squat term becomes the encounter's peak."""

    hull: SectionHull
    speed_m_s: float
    separation_m: float
    kind: str = "head_on"


@dataclass(frozen=True)
class Methods:
    """``squat``: ``slender_body``, ``envelope`` (the largest of slender-body theory and the
    empirical formulas inside their validity range at each point) or one empirical formula;
    ``motions``: spectral keel-point statistics with the RAOs of ``strip_theory`` (heave,
    pitch and sway-roll by strip theory in the water depth), ``closed_form``
    (Jensen, Mansour & Olsen 2004 with the finite-depth incident wave) or ``fast`` (strip
    theory where the hull's sections allow it, else the closed form), ``panel`` (the RAO
    table ``raos`` of a 3-D wave run of this ship, run once and reused); or ``dvk`` (the
    Finnish calculator's regular-wave pitch allowance)."""

    squat: str = "slender_body"
    motions: str = "fast"
    raos: object | None = field(default=None, compare=False)
    """``motions = "panel"``: the RAO table of a 3-D wave run of this ship
    (:func:`solver.seakeeping.raos.rao_table_from_dataset`)."""

    def __post_init__(self):
        if self.squat not in SQUAT_METHODS:
            raise InputError("methods.squat", f"must be one of {', '.join(SQUAT_METHODS)} "
                             f"(got {self.squat!r})")
        if self.motions not in MOTION_METHODS:
            raise InputError("methods.motions", f"must be one of {', '.join(MOTION_METHODS)} "
                             f"(got {self.motions!r})")
        if self.motions == "panel" and not callable(getattr(self.raos, "at", None)):
            raise InputError("methods.wave_run_id", "the panel motions need the RAO table of "
                             "a wave run of this ship")


@dataclass(frozen=True)
class UkcCase:
    """One check: the ship, the site, what acts on her and the policy."""

    ship: UkcShip
    site: Site
    policy: Policy
    waves: object | None = None
    heel: HeelInput | None = None
    passing: PassingInput | None = None
    allowances_m: tuple[tuple[str, float], ...] = ()
    methods: Methods = field(default_factory=Methods)


# ============================================================================= the answer
@dataclass(frozen=True)
class KeelPoint:
    name: str
    x_m: float
    y_m: float
    static_keel_depth_m: float
    allowances_m: dict[str, float]
    net_ukc_m: float


@dataclass(frozen=True)
class Allowance:
    term: str
    value_m: float
    method: str
    source: str


@dataclass(frozen=True)
class UkcResult:
    verdict: str
    margin_m: float
    required_net_ukc_m: float
    least_net_ukc_m: float
    limiting_point: str
    limiting_term: str
    depth_m: float
    available_depth_m: float
    static_draft_m: float
    draft_aft_m: float
    draft_fwd_m: float
    gross_ukc_ratio: float
    points: tuple[KeelPoint, ...]
    allowances: tuple[Allowance, ...]
    depth_froude: float
    policy: str
    warnings: tuple[str, ...]
    defaults_used: tuple[str, ...]

    @property
    def passes(self) -> bool:
        return self.verdict == "go"


# ============================================================================= the terms
@dataclass(frozen=True)
class _Points:
    names: tuple[str, ...]
    x: np.ndarray
    y: np.ndarray


def keel_points(hull: SectionHull) -> _Points:
    """Bow, stern, both bilges at the widest section, and a scan along the keel line."""
    hydro = hull.hydrostatics
    x_bilge = hydro.x_max_section_m
    half = 0.5 * float(hull.beam_at(x_bilge))
    x_scan = np.linspace(max(hull.ap_m, hull.x_aft_m), min(hull.fp_m, hull.x_fwd_m),
                         KEEL_SCAN_POINTS)
    names = ("bow", "stern", "bilge_port", "bilge_starboard") + ("scan",) * x_scan.size
    x = np.concatenate([[hull.fp_m, hull.ap_m, x_bilge, x_bilge], x_scan])
    y = np.concatenate([[0.0, 0.0, half, -half], np.zeros(x_scan.size)])
    return _Points(names, x, y)


def _empirical_at_points(result, hull, x: np.ndarray) -> np.ndarray:
    """An empirical squat along the keel: bow and stern values joined linearly (the rigid
    hull), or the maximum everywhere when the formula gives no split."""
    if result.bow_squat_m is not None and result.stern_squat_m is not None:
        return result.stern_squat_m + (result.bow_squat_m - result.stern_squat_m) * x / hull.lpp_m
    return np.full(x.shape, float(result.max_squat_m))


def squat_term(case: UkcCase, hull: SectionHull, speed: float, water: Water,
               x: np.ndarray) -> tuple[np.ndarray, str, str, list[str], float]:
    """Squat at the keel points ``x``: ``(values, method, source, warnings, Fh)``."""
    warnings: list[str] = []
    steady = steady_squat(hull, speed, water, track_offset_m=case.ship.track_offset_m)
    warnings.extend(steady.warnings)
    sb = sinkage_at(x, steady.sinkage_lcf_m, steady.trim_rad, steady.lcf_m)
    method, source = "slender_body", SLENDER_BODY_SOURCE
    values = np.asarray(sb, dtype=float)
    chosen = case.methods.squat
    if case.passing is not None:
        p = case.passing
        try:
            result = encounter(EncounterShip(hull, speed, case.ship.track_offset_m, "ship"),
                               EncounterShip(p.hull, p.speed_m_s, 0.0, "other"), water,
                               p.kind, p.separation_m)
        except SolverError as exc:
            field_name = exc.field
            if field_name in ("separation_m", "kind") or field_name.startswith("other"):
                field_name = f"passing.{field_name}" if not field_name.startswith("other") \
                    else field_name
            raise type(exc)(field_name, exc.reason) from exc
        mine = result.ships[0]
        history = np.asarray(mine.sinkage_lcf_m)[:, None] + np.asarray(mine.trim_rad)[:, None] \
            * (x[None, :] - mine.lcf_m)
        values = history.max(axis=0)
        method, source = "slender_body_passing", PASSING_SOURCE
        warnings.extend(w for w in result.warnings if w not in warnings)
    if chosen not in ("slender_body",):
        try:
            empirical = evaluate_all(empirical_case(hull, speed, water))
        except SolverError as exc:
            if chosen != "envelope":
                raise PhysicsError("methods.squat", f"the empirical formulas cannot be "
                                   f"evaluated for this ship: {exc}") from exc
            warnings.append(f"envelope: the empirical formulas cannot be evaluated ({exc})")
            empirical = ()
        if chosen == "envelope":
            used = [r for r in empirical if r.applicable and r.in_validity_range
                    and r.max_squat_m is not None]
            for r in used:
                values = np.maximum(values, _empirical_at_points(r, hull, x))
            method = "envelope"
            source = "the largest of " + ", ".join(
                [source] + [r.reference for r in used]) + " at each point"
            if not used:
                warnings.append("envelope: no empirical formula is inside its validity range "
                                "here; the squat is the slender-body value alone")
        else:
            r = next(r for r in empirical if r.name == chosen)
            if not r.applicable or r.max_squat_m is None:
                raise PhysicsError("methods.squat", f"{chosen} does not apply here: "
                                   + "; ".join(r.notes))
            if not r.in_validity_range:
                warnings.append(f"{chosen} is outside its validity range: " + "; ".join(r.notes))
            emp = _empirical_at_points(r, hull, x)
            if case.passing is not None:
                emp = emp + (values - sb)  # the passing ship's extra sinkage on top
            values, method, source = emp, chosen, r.reference
    if (chosen == "slender_body" and hull.has_transom
            and hull.hydrostatics.block_coefficient > 0.7):
        warnings.append("slender-body theory underestimates the bow-down trim of full "
                        "transom-stern hulls; methods.squat = 'envelope' adds the empirical "
                        "formulas as a conservative bound")
    return values, method, source, warnings, steady.depth_froude


def _relative_angle_rad(from_deg: float, heading_deg: float) -> float:
    """Angle of a direction (coming from, true) off the bow, rad in [0, pi]."""
    a = math.radians((from_deg - heading_deg + 180.0) % 360.0 - 180.0)
    return abs(a)


def heel_term(case: UkcCase, hull: SectionHull, speed: float, water: Water,
              defaults: list[str]) -> tuple[float, str, str]:
    """Total heel angle, rad, with its method and source."""
    h = case.heel
    if h is None:
        return 0.0, "none", ""
    phi = 0.0
    methods, sources = [], []
    if h.angle_deg is not None:
        phi += math.radians(finite_number(h.angle_deg, "heel.angle_deg"))
        methods.append("given angle")
    needs_gm = h.turn_radius_m is not None or h.rate_of_turn_deg_min is not None or \
        h.wind_speed_m_s is not None
    if needs_gm:
        gm, kg = metacentric_height_m(hull, case.ship.gm_m, case.ship.kg_m)
        kb, _ = transverse_metacentre_m(hull)
        radius = h.turn_radius_m
        if radius is None and h.rate_of_turn_deg_min is not None:
            rate = positive(h.rate_of_turn_deg_min, "heel.rate_of_turn_deg_min")
            radius = speed / math.radians(rate / 60.0) if speed > 0 else math.inf
            if not radius >= 1.0:
                raise PhysicsError("heel.rate_of_turn_deg_min", f"at {rate:g} deg/min and this "
                                   f"speed the turn radius would be {radius:.3g} m")
        if radius is not None and math.isfinite(radius):
            phi += heel_in_turn_rad(speed, radius, kg, kb, gm, water.gravity_m_s2)
            methods.append("steady turn")
            sources.append("PIANC 2014 (Report 121) heel in a turn, tan(phi) = U^2 (KG - KB) / "
                           "(g R GM)")
        if h.wind_speed_m_s is not None:
            area = h.lateral_area_m2
            if area is None:
                raise InputError("heel.lateral_area_m2", "the lateral windage area is needed "
                                 "for the heel from wind")
            lever = h.wind_lever_m
            if lever is None:
                lever = area / (2.0 * hull.lpp_m) + 0.5 * hull.hydrostatics.draft_m
                defaults.append(f"heel.wind_lever_m: {lever:.2f} m (windage centroid at "
                                "A_L / (2 Lpp) above the waterline, reaction at half draft)")
            direction = h.wind_direction_deg
            if direction is None:
                direction = case.ship.heading_deg + 90.0
                defaults.append("heel.wind_direction_deg: beam wind")
            # apparent wind: true wind plus the head wind of the ship's own speed
            rel = _relative_angle_rad(direction, case.ship.heading_deg)
            vw = non_negative(h.wind_speed_m_s, "heel.wind_speed_m_s")
            wx, wy = vw * math.cos(rel) + speed, vw * math.sin(rel)
            apparent = math.hypot(wx, wy)
            angle = math.atan2(wy, wx)
            mass = hull.hydrostatics.displacement_m3 * water.density_kg_m3
            phi += heel_from_wind_rad(apparent, area, lever, mass, gm, angle,
                                      AIR_DENSITY_KG_M3, WIND_DRAG_COEFFICIENT,
                                      water.gravity_m_s2)
            methods.append("beam wind")
            sources.append("wind heel, tan(phi) = F z / (Delta g GM), F = 1/2 rho_air C_D "
                           "V^2 A_L sin(alpha), C_D 1.14")
    return phi, " + ".join(methods) or "none", "; ".join(sources)


def dvk_wave_allowance_m(significant_height_m: float, period_s: float, depth_m: float,
                         lpp_m: float, gravity_m_s2: float = GRAVITY_M_S2) -> float:
    """The regular-wave pitch allowance of the Finnish transport agency's squat calculator.

    ``A = R(lambda/L) k H L / 4``: the bow's vertical excursion ``(L/2) theta`` of a pitch
    ``theta = R k H / 2`` with the empirical pitch response ``R = 0.7061 ln(lambda/L) +
    0.3453`` clipped to [0, 1] (0 below lambda/L 0.65, 1 above 2.6), the wavelength from the
    finite-depth dispersion relation.
    """
    from solver.panel.radiation import finite_depth_wavenumber

    omega = 2.0 * math.pi / positive(period_s, "waves.peak_period_s")
    k = finite_depth_wavenumber(omega, depth_m, gravity_m_s2)
    ratio = 2.0 * math.pi / k / lpp_m
    if ratio > 2.6:
        response = 1.0
    elif ratio < 0.65:
        response = 0.0
    else:
        response = math.log(ratio) * 0.7061 + 0.3453
    return response * k * non_negative(significant_height_m, "waves.significant_height_m") \
        * lpp_m / 4.0


def wave_term(case: UkcCase, hull: SectionHull, speed: float, water: Water, points: _Points,
              gm_kg: tuple[float, float] | None, defaults: list[str]
              ) -> tuple[np.ndarray, str, str, list[str]]:
    """Wave-induced downward motion at the keel points at the policy's exceedance level."""
    waves = case.waves
    zero = np.zeros(points.x.shape)
    if waves is None:
        return zero, "none", "", []
    warnings: list[str] = []
    if case.methods.motions == "dvk":
        total = 0.0
        for component in waves.components:
            total += dvk_wave_allowance_m(component.significant_height_m,
                                          component.peak_period_s, water.depth_m, hull.lpp_m,
                                          water.gravity_m_s2) ** 2
        return (np.full(points.x.shape, math.sqrt(total)), "dvk",
                "Finnish transport agency squat calculator (regular-wave pitch at the bow, "
                "applied at every point)", warnings)
    from solver.seakeeping import MotionShip, keel_motion

    hydro = hull.hydrostatics
    gm, kg = gm_kg if gm_kg is not None else (None, None)
    if gm is None:
        raise InputError("ship.gm_m", "the metacentric height (gm_m) or kg_m is needed for the "
                         "roll in waves")
    from solver.ukc.gyration import default_radii

    typical = default_radii(case.ship.ship_type, hydro.lpp_m, hydro.beam_m, hydro.draft_m)
    roll_radius, pitch_radius = case.ship.roll_radius_m, case.ship.pitch_radius_m
    ship_kwargs = dict(lpp_m=hydro.lpp_m, beam_m=hydro.beam_m, draft_m=hydro.draft_m,
                       block_coefficient=min(hydro.block_coefficient, 1.0), gm_m=gm, kg_m=kg,
                       roll_radius_m=typical.roll_radius_m if roll_radius is None
                       else roll_radius,
                       pitch_radius_m=typical.pitch_radius_m if pitch_radius is None
                       else pitch_radius,
                       waterplane_coefficient=min(hydro.waterplane_coefficient, 1.0))
    if case.ship.roll_damping_fraction is not None:
        ship_kwargs["roll_damping_fraction"] = case.ship.roll_damping_fraction
    motion_ship = MotionShip(**ship_kwargs)
    if roll_radius is None:
        defaults.append(f"ship.roll_radius_m: {motion_ship.roll_radius:.2f} m with the added "
                        f"inertia, for ship_type {case.ship.ship_type} ({typical.roll_source})")
    if pitch_radius is None:
        defaults.append(f"ship.pitch_radius_m: {motion_ship.pitch_radius:.2f} m, for "
                        f"ship_type {case.ship.ship_type} ({typical.pitch_source})")
    if case.ship.roll_damping_fraction is None:
        defaults.append(f"ship.roll_damping_fraction: {motion_ship.roll_damping_fraction:g} of "
                        "critical")
    if getattr(waves, "depth_m", None) != water.depth_m:
        waves = replace(waves, depth_m=water.depth_m)  # the sea at the depth checked
    raos = None
    if case.methods.motions in ("fast", "strip_theory"):
        raos = _strip_raos(case, hull, motion_ship, speed, water, kg, warnings)
    elif case.methods.motions == "panel":
        raos = case.methods.raos
    motion = keel_motion(motion_ship, waves, speed, case.ship.heading_deg,
                         points.x, points.y, case.policy.exposure_s, raos=raos)
    sigma = np.asarray(motion.sigma_m, dtype=float)
    p = case.policy.wave_exceedance_probability
    if p is None:
        values = np.asarray(motion.mpm_m, dtype=float)
        level = f"most probable maximum in {case.policy.exposure_s:g} s"
    else:
        tz = np.asarray(motion.tz_s, dtype=float)
        n = np.maximum(case.policy.exposure_s / tz, 1.0)
        values = sigma * np.sqrt(2.0 * np.log(np.maximum(n / -math.log1p(-p), 1.0)))
        level = f"exceeded with probability {p:g} in {case.policy.exposure_s:g} s"
    warnings.extend(motion.warnings)
    if raos is None and any(_relative_angle_rad(c.direction_deg, case.ship.heading_deg)
                            < math.radians(60.0) for c in waves.components):
        warnings.append("closed-form motions in head and bow-quartering seas: 15-40 % below "
                        "a 3-D panel solution at the bow and stern at h/T 1.5 (the box form "
                        "and deep-water coefficients; docs/seakeeping.md); add a margin or "
                        "use methods.motions strip_theory")
    return values, f"{motion.method} ({level})", motion.source, warnings


def _strip_raos(case: UkcCase, hull: SectionHull, motion_ship, speed: float, water: Water,
                kg: float | None, warnings: list[str]):
    """Strip-theory RAOs of this hull in this depth (the sections and their finite-depth
    table cached on the ship), or ``None`` for the closed form where ``fast`` allows it."""
    from solver.seakeeping.strip_theory import (
        STRIP_STATIONS,
        StripTheoryRaos,
        strip_section_table,
        table_depth_m,
    )
    from solver.strip import strip_hull_from_section_hull

    ship = case.ship
    key = ("strip", id(hull))
    strips = ship.floated.get(key)
    try:
        if isinstance(strips, InputError):
            raise strips
        if strips is None:
            try:
                strips = strip_hull_from_section_hull(hull, STRIP_STATIONS,
                                                      waterline_only=True)
            except InputError as error:
                ship.floated[key] = error
                raise
            ship.floated[key] = strips
        draft = float(-strips.contour_z.min())
        table_key = ("strip_table", id(hull), table_depth_m(water.depth_m, draft))
        table = ship.floated.get(table_key)
        if table is None:
            table = strip_section_table(strips, water.depth_m, water.gravity_m_s2)
            if len(ship.floated) < 256:
                ship.floated[table_key] = table
    except InputError as error:
        if case.methods.motions == "strip_theory":
            raise
        warnings.append(f"closed-form motions: strip theory cannot take this hull "
                        f"({error.reason})")
        return None
    vcg = None if kg is None else kg - hull.hydrostatics.draft_m
    return StripTheoryRaos(motion_ship, strips, table, speed, depth_m=water.depth_m, vcg_m=vcg,
                           rho=water.density_kg_m3, gravity=water.gravity_m_s2)


# ============================================================================= the check
def _evaluate(case: UkcCase, hull: SectionHull, drafts: tuple[float, float],
              speed: float, motion_hull: SectionHull | None = None) -> UkcResult:
    ship, site, policy = case.ship, case.site, case.policy
    warnings: list[str] = []
    defaults: list[str] = []
    water = site.water()
    draft_aft, draft_fwd = drafts
    fwa = fresh_water_sinkage_m(hull.hydrostatics.displacement_m3,
                                hull.hydrostatics.waterplane_area_m2,
                                ship.draft_density_kg_m3, site.density_kg_m3)
    static_draft = max(draft_aft, draft_fwd, hull.max_keel_depth_m)
    local_draft = static_draft + fwa
    if local_draft >= water.depth_m:
        raise PhysicsError("water.depth_m", f"the ship's draft in this water "
                           f"({local_draft:.2f} m) is not less than the water depth "
                           f"({water.depth_m:.2f} m): she would be aground")
    points = ship.floated.get(("points", id(hull)))
    if points is None:
        points = ship.floated[("points", id(hull))] = keel_points(hull)
    keel = hull.keel_depth_at(points.x)
    squat, squat_method, squat_source, squat_warnings, froude = squat_term(
        case, hull, speed, water, points.x)
    warnings.extend(squat_warnings)
    heel, heel_method, heel_source = heel_term(case, hull, speed, water, defaults)
    gm_kg = None
    if case.waves is not None and case.methods.motions != "dvk":
        gm_kg = metacentric_height_m(hull, ship.gm_m, ship.kg_m)
    radius = ship.bilge_radius_m
    if heel and radius is None:
        radius = bilge_radius_m(hull.hydrostatics.beam_m, hull.hydrostatics.draft_m,
                                hull.hydrostatics.midship_coefficient)
        defaults.append(f"ship.bilge_radius_m: {radius:.2f} m (from the midship coefficient)")
    is_bilge = np.array([n.startswith("bilge") for n in points.names])
    heel_drop = np.zeros(points.x.shape)
    if heel:
        heel_drop[is_bilge] = bilge_drop_m(heel, np.abs(points.y[is_bilge]).max(),
                                           float(hull.keel_depth_at(points.x[2])), radius or 0.0)
    motion, motion_method, motion_source, motion_warnings = wave_term(
        case, hull if motion_hull is None else motion_hull, speed, water, points, gm_kg,
        defaults)
    warnings.extend(motion_warnings)
    fixed = [(name, non_negative(value, f"allowances_m.{name}"))
             for name, value in case.allowances_m]
    if ship.draft_uncertainty_m:
        fixed.append(("draft_uncertainty", non_negative(ship.draft_uncertainty_m,
                                                        "ship.draft_uncertainty_m")))
    fixed_total = sum(v for _, v in fixed)
    available = water.depth_m + non_negative(site.nautical_bottom_offset_m,
                                             "water.nautical_bottom_offset_m")
    net = available - keel - fwa - squat - heel_drop - motion - fixed_total
    scan = np.flatnonzero(np.array([n == "scan" for n in points.names]))
    i_least = int(scan[np.argmin(net[scan])])
    chosen = [0, 1, 2, 3, i_least]
    required = policy.required_net_ukc_m(local_draft)
    terms = {"fresh_water": np.full(net.shape, fwa), "squat": squat, "heel": heel_drop,
             "wave_motion": motion}
    point_list = []
    for i in chosen:
        name = "least" if i == i_least else points.names[i]
        allowances = {term: float(values[i]) for term, values in terms.items()}
        allowances.update({n: float(v) for n, v in fixed})
        point_list.append(KeelPoint(name=name, x_m=float(points.x[i]), y_m=float(points.y[i]),
                                    static_keel_depth_m=float(keel[i]), allowances_m=allowances,
                                    net_ukc_m=float(net[i])))
    least = min(point_list, key=lambda p: p.net_ukc_m)
    margin = least.net_ukc_m - required
    gross = water.depth_m / local_draft
    limiting_term = max(least.allowances_m, key=lambda t: least.allowances_m[t])
    verdict = "go" if margin >= 0.0 else "no_go"
    limiting_point = least.name
    if policy.gross_ukc_ratio is not None and gross < policy.gross_ukc_ratio:
        verdict = "no_go"
        gross_margin = (gross - policy.gross_ukc_ratio) * local_draft
        if policy.net_ukc_m is None and policy.net_ukc_percent_of_draft is None:
            margin = gross_margin
        else:
            margin = min(margin, gross_margin)
        limiting_term, limiting_point = "gross_ukc_ratio", "static"
    allowance_table = [
        Allowance("fresh_water", fwa, "displacement and waterplane area",
                  f"parallel sinkage V (rho_0/rho - 1) / A_WP from {ship.draft_density_kg_m3:g} "
                  f"to {site.density_kg_m3:g} kg/m^3"),
        Allowance("squat", float(least.allowances_m["squat"]), squat_method, squat_source),
        Allowance("heel", float(heel_drop.max()), heel_method,
                  heel_source + (f"; bilge drop at {math.degrees(heel):.2f} deg"
                                 if heel else "")),
        Allowance("wave_motion", float(least.allowances_m["wave_motion"]), motion_method,
                  motion_source),
        *(Allowance(n, v, "fixed", "the request") for n, v in fixed),
    ]
    fraction = draft_change_fraction(case.ship.hull, *drafts)
    if case.ship.hull_at is None and fraction > LARGE_DRAFT_CHANGE:
        warnings.append(f"the drafts differ from the hull description's by {100 * fraction:.0f} "
                        "% of its draft: re-floated with wall sides (first order in the draft "
                        "change); give the hull at these drafts (offsets) for an exact answer")
    return UkcResult(
        verdict=verdict, margin_m=float(margin), required_net_ukc_m=float(required),
        least_net_ukc_m=float(least.net_ukc_m), limiting_point=limiting_point,
        limiting_term=limiting_term, depth_m=float(water.depth_m),
        available_depth_m=float(available), static_draft_m=float(local_draft),
        draft_aft_m=float(draft_aft), draft_fwd_m=float(draft_fwd), gross_ukc_ratio=float(gross),
        points=tuple(point_list), allowances=tuple(allowance_table), depth_froude=float(froude),
        policy=policy.describe(), warnings=tuple(dict.fromkeys(warnings)),
        defaults_used=tuple(dict.fromkeys(defaults)))


def hull_at_drafts(ship: UkcShip, draft_aft_m: float, draft_fwd_m: float) -> SectionHull:
    """The hull at the given drafts (the ship's own re-flotation, or wall-sided)."""
    key = (round(draft_aft_m, 9), round(draft_fwd_m, 9))
    hull = ship.floated.get(key)
    if hull is not None:
        return hull
    own = ship.hull.keel_depth_at(np.array([0.0, ship.hull.lpp_m]))
    if abs(own[0] - draft_aft_m) < 1e-9 and abs(own[1] - draft_fwd_m) < 1e-9:
        hull = ship.hull
    elif ship.hull_at is not None:
        hull = ship.hull_at(draft_aft_m, draft_fwd_m)
    else:
        hull = refloat_wall_sided(ship.hull, draft_aft_m, draft_fwd_m)
    if len(ship.floated) < 64:
        ship.floated[key] = hull
    return hull


def check_ukc(case: UkcCase, speed_m_s: float | None = None,
              drafts: tuple[float, float] | None = None) -> UkcResult:
    """The UKC check of ``case`` (optionally at another speed or other drafts).

    Raises
    ------
    SolverError
        Input the check cannot accept (field path relative to the request).
    """
    speed = case.ship.speed_m_s if speed_m_s is None else speed_m_s
    speed = non_negative(speed, "ship.speed_kn")
    drafts = case.ship.drafts() if drafts is None else drafts
    hull = hull_at_drafts(case.ship, *drafts)
    return _evaluate(case, hull, drafts, speed)


def _passes(case: UkcCase, speed: float, drafts=None, nominal_motions: bool = False) -> bool:
    """Whether the check passes; ``nominal_motions``: the wave response of the ship at her
    requested drafts (a search's trial drafts then reuse its RAOs)."""
    try:
        if not nominal_motions or case.waves is None:
            return check_ukc(case, speed, drafts).passes
        hull = hull_at_drafts(case.ship, *drafts)
        nominal = hull_at_drafts(case.ship, *case.ship.drafts())
        return _evaluate(case, hull, drafts, speed, motion_hull=nominal).passes
    except PhysicsError:
        return False  # aground, transcritical, unstable: not a passing condition


MAX_SEARCH_SPEED_KN = 40.0
"""Upper end of the safe-speed search, kn."""


def _search_upper_kn(depth_m: float) -> float:
    """The top of the safe-speed search: the lower of :data:`MAX_SEARCH_SPEED_KN` and the
    depth Froude number 0.9 (where the transcritical band begins), kn."""
    critical = 0.9 * math.sqrt(GRAVITY_M_S2 * depth_m) / KNOT_M_S
    return min(MAX_SEARCH_SPEED_KN, critical)


def _counted(on_evaluation: Callable[[], None] | None, passes: Callable[..., bool]):
    """``passes`` with ``on_evaluation`` called before each of its checks."""
    if on_evaluation is None:
        return passes

    def counted(*args, **kwargs) -> bool:
        on_evaluation()
        return passes(*args, **kwargs)
    return counted


def max_speed(case: UkcCase, upper_kn: float | None = None, *,
              on_evaluation: Callable[[], None] | None = None) -> float | None:
    """Highest speed on a 0.1-kn grid at which the check passes, kn (``None`` if it fails
    even at rest).

    The net UKC falls with speed (squat grows as ``U^2 / sqrt(1 - Fh^2)``), so the grid from
    rest to ``upper_kn`` (default :func:`_search_upper_kn`) is bisected; a refused speed
    (transcritical) fails.  ``on_evaluation``, if given, is called before each check (at
    most :func:`search_evaluations` of them); it may raise to stop the search.
    """
    passes = _counted(on_evaluation, _passes)
    if upper_kn is None:
        upper_kn = _search_upper_kn(case.site.depth_m)
    n_top = int(math.floor(upper_kn / SPEED_STEP_KN + 1e-9))
    if passes(case, n_top * SPEED_STEP_KN * KNOT_M_S):
        return round(n_top * SPEED_STEP_KN, 1)
    if not passes(case, 0.0):
        return None
    lo, hi = 0, n_top  # lo passes, hi fails
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if passes(case, mid * SPEED_STEP_KN * KNOT_M_S):
            lo = mid
        else:
            hi = mid
    return round(lo * SPEED_STEP_KN, 1)


def max_draft(case: UkcCase, *, on_evaluation: Callable[[], None] | None = None
              ) -> float | None:
    """Deepest mean sailing draft (the requested trim kept; 0.01-m grid) at which the check
    passes at the requested speed, m (``None`` if even a draft of 0.3 T fails).

    The net UKC falls as the draft grows, so the grid is bisected.  With waves, the trial
    drafts take the wave response of the ship at her requested drafts (the RAOs change
    little over the search and are not rebuilt at each step); the answer is then checked in
    full at its own draft and lowered by 0.01 m until it passes.  ``on_evaluation`` as
    :func:`max_speed`.
    """
    checked = _counted(on_evaluation, _passes)
    aft, fwd = case.ship.drafts()
    trim = fwd - aft
    mean = 0.5 * (aft + fwd)
    depth = case.site.depth_m

    def drafts(m: float) -> tuple[float, float]:
        return (m - 0.5 * trim, m + 0.5 * trim)

    def passes(m: float) -> bool:
        return checked(case, case.ship.speed_m_s, drafts(m), nominal_motions=True)

    lo = max(0.3 * mean, 0.5 * abs(trim) + DRAFT_STEP_M)
    if not passes(lo):
        return None
    hi = depth - 0.5 * abs(trim)
    lo_n, hi_n = int(math.ceil(lo / DRAFT_STEP_M)), int(math.floor(hi / DRAFT_STEP_M))
    if passes(hi_n * DRAFT_STEP_M):
        lo_n = hi_n
    while hi_n - lo_n > 1:
        mid = (lo_n + hi_n) // 2
        if passes(mid * DRAFT_STEP_M):
            lo_n = mid
        else:
            hi_n = mid
    if case.waves is not None:
        floor_n = int(math.ceil(lo / DRAFT_STEP_M))
        for _ in range(MAX_DRAFT_VERIFY_STEPS):
            if lo_n < floor_n:
                return None
            if checked(case, case.ship.speed_m_s, drafts(lo_n * DRAFT_STEP_M)):
                break
            lo_n -= 1
        else:
            return None
    return round(lo_n * DRAFT_STEP_M, 2)


MAX_DRAFT_VERIFY_STEPS = 50
"""Steps of 0.01 m by which :func:`max_draft` lowers an answer that fails in full."""


def _table_speeds_kn(case: UkcCase, step_kn: float) -> list[float]:
    top = case.ship.speed_m_s / KNOT_M_S
    speeds = list(np.arange(SPEED_TABLE_FROM_KN, top, step_kn)) if top > SPEED_TABLE_FROM_KN \
        else []
    speeds.append(top)
    return speeds


def speed_table(case: UkcCase, step_kn: float = 1.0, *,
                on_evaluation: Callable[[], None] | None = None
                ) -> list[tuple[float, float | None, str]]:
    """``(speed_kn, least net UKC m or None, verdict)`` from 3 kn to the requested speed;
    ``on_evaluation`` as :func:`max_speed`."""
    rows = []
    for kn in _table_speeds_kn(case, step_kn):
        if on_evaluation is not None:
            on_evaluation()
        try:
            r = check_ukc(case, float(kn) * KNOT_M_S)
            rows.append((round(float(kn), 2), r.least_net_ukc_m, r.verdict))
        except PhysicsError as exc:
            rows.append((round(float(kn), 2), None, f"refused: {exc.reason}"))
    return rows


def search_evaluations(depth_m: float, speed_m_s: float, waves: bool, *, speed: bool = True,
                       draft: bool = True, table: bool = True, step_kn: float = 1.0) -> int:
    """An estimate of the checks one point check and its :func:`max_speed`,
    :func:`max_draft` and :func:`speed_table` (those asked for) make, from the water depth
    (m), the requested speed (m/s) and whether there are waves, without building the case:
    the bisections' ``2 + ceil(log2 n)`` on their grids, the draft search's verification with
    waves counted as two checks (usually one to a few; at most
    :data:`MAX_DRAFT_VERIFY_STEPS`), one per row of the table."""
    count = 1
    if speed:
        n_top = max(int(_search_upper_kn(depth_m) / SPEED_STEP_KN), 1)
        count += 2 + math.ceil(math.log2(n_top + 1))
    if draft:
        n = max(int(depth_m / DRAFT_STEP_M), 1)
        count += 2 + math.ceil(math.log2(n + 1)) + (2 if waves else 0)
    if table:
        top = speed_m_s / KNOT_M_S
        count += 1 + max(math.ceil((top - SPEED_TABLE_FROM_KN) / step_kn), 0)
    return count


def with_speed(case: UkcCase, speed_m_s: float) -> UkcCase:
    return replace(case, ship=replace(case.ship, speed_m_s=speed_m_s))


def elapsed_ms(start: float) -> float:
    return round((time.perf_counter() - start) * 1e3, 3)
