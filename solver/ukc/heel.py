"""Heel and what it takes from under the bilge.

Heel in a steady turn (the centrifugal force at G against the lateral hydrodynamic
reaction, taken at the centre of buoyancy; PIANC WG 49 2014; the Finnish transport agency's
squat calculator takes the same form)::

    tan(phi) = U^2 (KG - KB) / (g R GM)                                                  (1)

Heel from beam wind (the wind force at the windage centroid against the lateral reaction at
half draft)::

    F = 1/2 rho_air C_D V_w^2 A_L sin(alpha),   tan(phi) = F z_lever / (Delta g GM)         (2)

with ``Delta`` the mass displacement and ``alpha`` the apparent wind angle off the bow.

The drop of the bilge of a section of beam ``B``, draft ``T`` and bilge radius ``r``, heeled
by ``phi`` about the waterline on the centreline (a wall-sided ship heels at constant
displacement about that axis): the lowest point of the bilge arc sinks by

    delta_T = (B/2 - r) sin(phi) - (T - r) (1 - cos(phi))                                (3)

(``r = 0``: the sharp chine, ``B/2 sin(phi) + T cos(phi) - T``, the calculator's "draught
during turn").
"""

from __future__ import annotations

import math

from solver.constants import GRAVITY_M_S2
from solver.validation import finite_number, non_negative, positive

AIR_DENSITY_KG_M3 = 1.225
"""Air density at 15 C, sea level, kg/m^3."""

WIND_DRAG_COEFFICIENT = 1.14
"""Lateral wind drag coefficient of a ship's above-water profile (the value of the Finnish
transport agency's calculator)."""


def heel_in_turn_rad(speed_m_s: float, turn_radius_m: float, kg_m: float, kb_m: float,
                     gm_m: float, gravity_m_s2: float = GRAVITY_M_S2) -> float:
    """Steady heel in a turn, eq (1), rad (outward when G is above B, inward below it: either
    way one bilge goes down, so the magnitude is returned).

    Parameters
    ----------
    speed_m_s : float
        Speed through the water, m/s.
    turn_radius_m : float
        Radius of the turn, m.
    kg_m, kb_m : float
        Centre of gravity and of buoyancy above the keel, m.
    gm_m : float
        Metacentric height, m (> 0).
    """
    u = non_negative(speed_m_s, "ship.speed_kn")
    radius = positive(turn_radius_m, "heel.turn_radius_m")
    gm = positive(gm_m, "ship.gm_m")
    lever = abs(finite_number(kg_m, "ship.kg_m") - finite_number(kb_m, "kb_m"))
    return math.atan(u * u * lever / (gravity_m_s2 * radius * gm))


def heel_from_wind_rad(wind_speed_m_s: float, lateral_area_m2: float, lever_m: float,
                       displacement_kg: float, gm_m: float, apparent_angle_rad: float,
                       air_density_kg_m3: float = AIR_DENSITY_KG_M3,
                       drag_coefficient: float = WIND_DRAG_COEFFICIENT,
                       gravity_m_s2: float = GRAVITY_M_S2) -> float:
    """Steady heel from wind, eq (2), rad (to leeward).

    Parameters
    ----------
    wind_speed_m_s : float
        Apparent wind speed, m/s.
    lateral_area_m2 : float
        Lateral windage area, m^2.
    lever_m : float
        Height of the windage centroid above half draft, m.
    displacement_kg : float
        Mass displacement, kg.
    gm_m : float
        Metacentric height, m.
    apparent_angle_rad : float
        Apparent wind angle off the bow, rad.
    """
    wind = non_negative(wind_speed_m_s, "heel.wind_speed_m_s")
    area = non_negative(lateral_area_m2, "heel.lateral_area_m2")
    lever = non_negative(lever_m, "heel.wind_lever_m")
    force = 0.5 * air_density_kg_m3 * drag_coefficient * wind * wind * area * abs(
        math.sin(apparent_angle_rad))
    return math.atan(force * lever / (positive(displacement_kg, "displacement_kg")
                                      * gravity_m_s2 * positive(gm_m, "ship.gm_m")))


def bilge_drop_m(heel_rad: float, half_beam_m: float, draft_m: float,
                 bilge_radius_m: float = 0.0) -> float:
    """Sinkage of the lowest bilge point under heel, eq (3), m (never negative)."""
    phi = abs(finite_number(heel_rad, "heel.angle_deg"))
    r = non_negative(bilge_radius_m, "ship.bilge_radius_m")
    drop = (half_beam_m - r) * math.sin(phi) - (draft_m - r) * (1.0 - math.cos(phi))
    return max(drop, 0.0)
