"""Two ships on parallel courses: sinkage and trim of both through the whole encounter.

Gourlay 2009 in full: the pressure on each ship is its own steady field plus the other ship's
(linear superposition, eq 3 head-on and eq 18 overtaking); the vertical force and trim moment
through time (eq 6-7) give, by hydrostatic balance (eq 8-10, the default), the sinkage at the
LCF, the trim and the bow and stern sinkage of both ships, each taken in turn as the base ship;
or, on request, the dynamic heave and pitch of eq 11-17 (:mod:`solver.passing.dynamics`).

Kinematics
----------
``t = 0`` when the submerged midships are abeam; ``x_cc`` is the longitudinal distance between
the midships, positive while the ships approach:

- head-on:    ``x_cc = -(U_1 + U_2) t``  (eq 5),
- overtaking: ``x_cc = -|U_2 - U_1| t``  (eq 19, with the sign that keeps ``x_cc`` positive on
  approach for whichever ship is taken as base).

One ship may be stopped (moored or at anchor: speed 0); it makes no field of its own in this
theory but feels the other's.

Position grid
-------------
The interaction varies on the scale of the ship lengths near ``x_cc = 0`` (shoulders passing
at ``x_cc ~ +-L/2``) and decays like ``1 / x_cc^2`` far away, so the positions are spaced
uniformly in ``u`` with ``x_cc = c sinh(u)``, ``c = L_max / 2``: spacing ``L_min / 80`` around
the encounter, growing geometrically outwards to ``|x_cc| = 40 max(L_max, beta y_p)``, where
the interaction has fallen below about 0.05 % of its peak.  Peaks are refined by a parabola
through the three grid points around each extreme.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from solver.errors import InputError, PhysicsError
from solver.passing.dynamics import (
    HeavePitchCoefficients,
    integrate_heave_pitch,
    table2_coefficients,
)
from solver.passing.interaction import cross_force_moment
from solver.passing.simplified import SimplifiedEstimate, simplified_estimate
from solver.squat.balance import sinkage_at, sinkage_from_force, trim_from_moment
from solver.squat.sources import DEFAULT_NODES, source_distribution
from solver.squat.steady import SquatResult, check_ship_in_water, steady_squat
from solver.squat.water import Canal, DredgedChannel, Water

KINDS = ("head_on", "overtaking")
NEAR_SPACING_FRACTION = 1.0 / 80.0
MAX_ENCOUNTER_SAMPLES = 2.0e7
"""Most positions x source nodes of the longer hull an encounter is computed with (about
160 MB of float64 per array)."""
FAR_EXTENT = 40.0
CLOSE_SEPARATION_FRACTION = 0.5
LENGTH_RATIO_WARNING = 2.0


@dataclass(frozen=True)
class EncounterShip:
    """One of the two ships: its hull, speed through the water and track offset."""

    hull: object
    speed_m_s: float
    track_offset_m: float = 0.0
    label: str = "ship"


@dataclass(frozen=True)
class Peak:
    """An extreme of a history: its value and when / where it happens."""

    value: float
    time_s: float
    x_cc_m: float


@dataclass(frozen=True)
class ShipHistory:
    """Everything computed for one ship of the pair (SI; sinkage down, trim bow-down)."""

    label: str
    steady: SquatResult
    force_n: np.ndarray
    moment_nm: np.ndarray
    sinkage_lcf_m: np.ndarray
    trim_rad: np.ndarray
    bow_sinkage_m: np.ndarray
    stern_sinkage_m: np.ndarray
    peak_sinkage_lcf: Peak
    peak_bow_sinkage: Peak
    peak_stern_sinkage: Peak
    peak_trim_bow_down: Peak
    peak_trim_stern_down: Peak
    lcf_m: float
    bow_x_m: float
    stern_x_m: float
    min_ukc_m: float
    min_ukc_time_s: float
    min_ukc_at: str
    dynamic: bool
    quasi_steady_sinkage_lcf_m: np.ndarray
    quasi_steady_trim_rad: np.ndarray
    coefficients: HeavePitchCoefficients | None
    simplified: SimplifiedEstimate | None

    @property
    def trim_deg(self) -> np.ndarray:
        return np.degrees(self.trim_rad)


@dataclass(frozen=True)
class EncounterResult:
    """Histories and peaks of both ships; ``ships[0]`` is the base ship as given."""

    kind: str
    separation_m: float
    relative_speed_m_s: float
    time_s: np.ndarray
    x_cc_m: np.ndarray
    ships: tuple[ShipHistory, ShipHistory]
    warnings: tuple[str, ...] = field(default_factory=tuple)


def position_count(length_short: float, length_long: float, lateral_scale: float,
                   extent: float = FAR_EXTENT) -> int:
    """How many positions :func:`position_grid` takes by default."""
    c = 0.5 * length_long
    u_max = math.asinh(extent * max(length_long, lateral_scale) / c)
    du = NEAR_SPACING_FRACTION * length_short / c
    return int(2 * math.ceil(u_max / du)) + 1


def position_grid(length_short: float, length_long: float, lateral_scale: float,
                  n_positions: int | None = None, extent: float = FAR_EXTENT) -> np.ndarray:
    """Positions ``x_cc`` from approach to departure (decreasing), m (see module docstring);
    out to ``extent`` times the larger of the longer length and ``lateral_scale``."""
    c = 0.5 * length_long
    u_max = math.asinh(extent * max(length_long, lateral_scale) / c)
    if n_positions is None:
        n_positions = position_count(length_short, length_long, lateral_scale, extent)
    u = np.linspace(u_max, -u_max, int(n_positions))
    return c * np.sinh(u)


def parabola_through(u0: float, u2: float, y0: float, y1: float, y2: float
                     ) -> tuple[float, float, float]:
    """``(a, b, c)`` of ``y = a u^2 + b u + c`` through ``(u0, y0), (0, y1), (u2, y2)``
    (``u0 != u2``, both non-zero), in closed form::

        c = y1,   a = ((y0 - y1) u2 - (y2 - y1) u0) / D,
        b = ((y2 - y1) u0^2 - (y0 - y1) u2^2) / D,   D = u0 u2 (u0 - u2).
    """
    det = u0 * u2 * (u0 - u2)
    d0, d2 = y0 - y1, y2 - y1
    return (d0 * u2 - d2 * u0) / det, (d2 * u0 * u0 - d0 * u2 * u2) / det, y1


def _refined_extreme(x: np.ndarray, t: np.ndarray, y: np.ndarray, largest: bool) -> Peak:
    """The extreme of ``y`` sampled on ``x``, refined by a parabola through three points."""
    values = y if largest else -y
    i = int(np.argmax(values))
    if 0 < i < y.size - 1:
        xs, ys = x[i - 1:i + 2], values[i - 1:i + 2]
        a, b, c = parabola_through(float(xs[0] - xs[1]), float(xs[2] - xs[1]),
                                   float(ys[0]), float(ys[1]), float(ys[2]))
        if a < 0.0:
            lo, hi = sorted((xs[0] - xs[1], xs[2] - xs[1]))
            offset = float(np.clip(-b / (2.0 * a), lo, hi))
            peak = c + b * offset + a * offset ** 2
            x_peak = xs[1] + offset
            t_peak = float(np.interp(-x_peak, -x, t))
            return Peak(float(peak if largest else -peak), t_peak, float(x_peak))
    return Peak(float(y[i]), float(t[i]), float(x[i]))


def check_encounter_inputs(ship: EncounterShip, other: EncounterShip, water: Water,
                           kind: str, separation: float) -> None:
    """Refuse an encounter that cannot happen (field and reason): the kind, speeds, the
    separation (overlap), both ships stopped, overtaking at equal speeds, ships aground."""
    if kind not in KINDS:
        raise InputError("kind", f"must be one of {', '.join(KINDS)} (got {kind!r})")
    for name, s in (("ship", ship), ("other", other)):
        if not math.isfinite(s.speed_m_s) or s.speed_m_s < 0.0:
            raise InputError(f"{name}.speed_kn", "must be a finite, non-negative speed")
    if not math.isfinite(separation) or separation <= 0.0:
        raise InputError("separation_m", "must be a positive distance between the tracks")
    half_beams = 0.5 * (ship.hull.hydrostatics.beam_m + other.hull.hydrostatics.beam_m)
    if separation <= half_beams:
        raise PhysicsError("separation_m", f"the ships overlap or touch: {separation:g} m "
                           f"between the centrelines is not more than the half-beams "
                           f"together ({half_beams:.2f} m)")
    if ship.speed_m_s == 0.0 and other.speed_m_s == 0.0:
        raise PhysicsError("ship.speed_kn", "both ships are stopped: they never pass")
    if kind == "overtaking" and ship.speed_m_s == other.speed_m_s:
        raise PhysicsError("other.speed_kn", "at equal speeds on parallel courses the ships "
                           "keep station and never pass")
    check_ship_in_water(ship.hull, water, ship.track_offset_m, "ship")
    check_ship_in_water(other.hull, water, other.track_offset_m, "other")
    check_encounter_size(ship, other, water, separation)


def check_encounter_size(ship: EncounterShip, other: EncounterShip, water: Water,
                         separation: float, nodes: int = DEFAULT_NODES) -> None:
    """Refuse an encounter whose position grid times the longer hull's source nodes (both
    hulls sampled at the shorter one's node spacing) exceeds :data:`MAX_ENCOUNTER_SAMPLES`:
    ships of very different lengths, or tracks many ship lengths apart."""
    lengths = [s.hull.submerged_length_m for s in (ship, other)]
    betas = [math.sqrt(abs(1.0 - water.depth_froude(s.speed_m_s) ** 2)) for s in (ship, other)]
    short, long = min(lengths), max(lengths)
    lateral = max(betas) * separation
    samples = position_count(short, long, lateral) * nodes * long / short
    if samples > MAX_ENCOUNTER_SAMPLES:
        field = "separation_m" if lateral > long else (
            "ship.hull" if lengths[0] < lengths[1] else "other.hull")
        raise PhysicsError(field, f"an encounter of ships {lengths[0]:.3g} m and "
                           f"{lengths[1]:.3g} m long, {separation:g} m apart, needs "
                           f"{samples:.3g} samples, more than the {MAX_ENCOUNTER_SAMPLES:.0e} "
                           "this service computes: the slender-body interaction is meant for "
                           "ships of comparable length within a few lengths of each other")


def encounter(ship: EncounterShip, other: EncounterShip, water: Water, kind: str,
              separation_m: float, dynamic: bool = False, n_positions: int | None = None,
              nodes: int = DEFAULT_NODES) -> EncounterResult:
    """Sinkage and trim of two ships on parallel courses through a passing encounter.

    Parameters
    ----------
    ship, other : EncounterShip
        The base ship and the other ship.  In a canal or dredged channel ``track_offset_m``
        of ``other`` is ignored: it sails ``separation_m`` further across than ``ship``.
    water : Water
    kind : {"head_on", "overtaking"}
    separation_m : float
        Transverse distance between the centrelines, m.
    dynamic : bool
        Dynamic heave and pitch (eq 11-17) instead of the quasi-steady balance (eq 8-9).
    n_positions : int, optional
        Number of positions (default from the ship lengths, see the module docstring).
    nodes : int
        Source nodes along the shorter hull (both hulls share its node spacing).

    Returns
    -------
    EncounterResult
    """
    other = EncounterShip(other.hull, other.speed_m_s, ship.track_offset_m + separation_m,
                          other.label)
    check_encounter_inputs(ship, other, water, kind, separation_m)
    sigma = -1 if kind == "head_on" else 1
    u1, u2 = ship.speed_m_s, other.speed_m_s
    relative = u1 + u2 if sigma < 0 else abs(u2 - u1)
    hulls = (ship.hull, other.hull)
    lengths = [h.submerged_length_m for h in hulls]
    warnings: list[str] = []
    steady = []
    for name, s in (("ship", ship), ("other", other)):
        try:
            result = steady_squat(s.hull, s.speed_m_s, water, s.track_offset_m, nodes)
        except (InputError, PhysicsError) as exc:
            raise exc.prefixed(name) if not exc.field.startswith(("ship", "water")) else \
                type(exc)(exc.field.replace("ship.", f"{name}.", 1), exc.reason) from exc
        steady.append(result)
        warnings.extend(f"{s.label}: {w}" for w in result.warnings)
    betas = [math.sqrt(abs(1.0 - water.depth_froude(s.speed_m_s) ** 2)) for s in (ship, other)]
    x_cc = position_grid(min(lengths), max(lengths), max(betas) * separation_m, n_positions)
    time = -x_cc / relative
    spacing = min(lengths) / nodes
    dists = [source_distribution(h, spacing=spacing) for h in hulls]
    own = [source_distribution(h, nodes) for h in hulls]
    # d: the other ship's midships ahead of this one's, along this one's heading.
    if sigma < 0:
        d_first = d_second = x_cc
    else:
        d_first = np.sign(u1 - u2) * x_cc
        d_second = -d_first
    frequency = 4.0 * math.pi * relative / (lengths[0] + lengths[1])
    histories = []
    pairs = ((0, 1, d_first, ship), (1, 0, d_second, other))
    identical = _same_hull(*hulls)
    for me, you, d, s in pairs:
        z_cross, m_cross = cross_force_moment(
            dists[me], dists[you], (u1, u2)[you], water, sigma, d,
            (ship, other)[me].track_offset_m, (ship, other)[you].track_offset_m)
        base = steady[me]
        force = base.vertical_force_n + z_cross
        moment = base.trim_moment_nm + m_cross
        rho, g = water.density_kg_m3, water.gravity_m_s2
        sink_qs = sinkage_from_force(force, rho, g, own[me].waterplane_area)
        trim_qs = trim_from_moment(moment, rho, g, own[me].waterplane_inertia)
        coefficients = None
        sink, trim = sink_qs, trim_qs
        if dynamic:
            coefficients = table2_coefficients(own[me], rho, g, frequency)
            sink, trim = integrate_heave_pitch(time, force, moment, coefficients,
                                               encounter_s=(lengths[0] + lengths[1]) / relative)
        simplified = None
        if identical:
            froudes = [water.depth_froude(u) for u in (u1, u2)]
            simplified = simplified_estimate(base, (u1, u2)[me], (u1, u2)[you], froudes[me],
                                             froudes[you], separation_m, lengths[me])
        histories.append(ship_history(s, base, hulls[me], water, x_cc, time, force, moment, sink,
                                  trim, sink_qs, trim_qs, dynamic, coefficients, simplified))
    warnings.extend(theory_warnings(lengths, separation_m, water, kind, u1, u2))
    return EncounterResult(kind=kind, separation_m=separation_m, relative_speed_m_s=relative,
                           time_s=time, x_cc_m=x_cc, ships=tuple(histories),
                           warnings=tuple(warnings))


def _same_hull(a, b) -> bool:
    if a is b:
        return True
    return (a.x_m.shape == b.x_m.shape and np.array_equal(a.x_m, b.x_m)
            and np.array_equal(a.area_m2, b.area_m2) and np.array_equal(a.beam_m, b.beam_m))


def ship_history(s, base, hull, water, x_cc, time, force, moment, sink, trim, sink_qs,
                 trim_qs, dynamic, coefficients, simplified) -> ShipHistory:
    """One ship's :class:`ShipHistory`: bow and stern sinkage, peaks, least keel clearance."""
    lcf = base.lcf_m
    bow_x, stern_x = hull.fp_m, hull.ap_m
    bow = sinkage_at(bow_x, sink, trim, lcf)
    stern = sinkage_at(stern_x, sink, trim, lcf)
    ukc_bow = water.depth_m - float(hull.keel_depth_at(bow_x)) - bow
    ukc_stern = water.depth_m - float(hull.keel_depth_at(stern_x)) - stern
    i_bow, i_stern = int(np.argmin(ukc_bow)), int(np.argmin(ukc_stern))
    if ukc_bow[i_bow] <= ukc_stern[i_stern]:
        min_ukc, min_time, where = float(ukc_bow[i_bow]), float(time[i_bow]), "bow"
    else:
        min_ukc, min_time, where = float(ukc_stern[i_stern]), float(time[i_stern]), "stern"
    return ShipHistory(
        label=s.label, steady=base, force_n=force, moment_nm=moment, sinkage_lcf_m=sink,
        trim_rad=trim, bow_sinkage_m=bow, stern_sinkage_m=stern,
        peak_sinkage_lcf=_refined_extreme(x_cc, time, sink, True),
        peak_bow_sinkage=_refined_extreme(x_cc, time, bow, True),
        peak_stern_sinkage=_refined_extreme(x_cc, time, stern, True),
        peak_trim_bow_down=_refined_extreme(x_cc, time, trim, True),
        peak_trim_stern_down=_refined_extreme(x_cc, time, trim, False),
        lcf_m=lcf, bow_x_m=bow_x, stern_x_m=stern_x, min_ukc_m=min_ukc,
        min_ukc_time_s=min_time, min_ukc_at=where, dynamic=dynamic,
        quasi_steady_sinkage_lcf_m=sink_qs, quasi_steady_trim_rad=trim_qs,
        coefficients=coefficients, simplified=simplified,
    )


def theory_warnings(lengths, separation, water, kind, u1, u2,
                    far_field: bool = True) -> list[str]:
    """Where the answer leaves its theory: close passing and unequal lengths (the far-field
    assumption of slender-body superposition, ``far_field``), channels, slow overtaking."""
    out = []
    longest = max(lengths)
    if far_field and separation < CLOSE_SEPARATION_FRACTION * longest:
        out.append(f"separation {separation:g} m is less than half the longer ship's submerged "
                   f"length ({longest:.1f} m): the far-field assumption of slender-body "
                   "superposition is stretched and the interaction is less certain")
    ratio = max(lengths) / min(lengths)
    if far_field and ratio > LENGTH_RATIO_WARNING:
        out.append(f"the ships' lengths differ by a factor {ratio:.2f}: the shorter ship lies "
                   "in the near field of the longer one's shoulders, beyond the theory's "
                   "far-field assumption")
    if isinstance(water.channel, Canal | DredgedChannel):
        out.append("channel: both ships' fields are superposed with their images in the "
                   "channel walls or trench edges (Gourlay 2008 suggests this extension)")
    if kind == "overtaking" and min(u1, u2) > 0 and abs(u1 - u2) < 0.1 * max(u1, u2):
        out.append("the speed difference is small: the overtaking lasts long and changes in "
                   "resistance and speed (not modelled) become important")
    return out
