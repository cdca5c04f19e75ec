"""The ship at her sailing drafts: re-flotation, fresh-water allowance, metacentric height.

A ship's drafts are read (or planned) in water of one density ``rho_0`` (the loading density,
usually 1025 kg/m^3).  In water of density ``rho`` she keeps her mass, so her displaced volume
becomes ``V rho_0 / rho`` and, wall-sided at the waterline, she sinks in parallel by

    delta_T = V (rho_0 / rho - 1) / A_WP                                              (1)

(with ``rho_0 = 1025``, ``rho = 1000`` this is the classical fresh-water allowance
``FWA = Delta / (4 TPC)``, ``Delta`` in tonnes, ``TPC`` in tonnes per cm, FWA in mm).  The
change of trim from the shift of the centre of buoyancy is second order and left out.
"""

from __future__ import annotations

import math

import numpy as np

from solver.errors import InputError, PhysicsError
from solver.hull import SectionHull
from solver.validation import finite_number, positive

LARGE_DRAFT_CHANGE = 0.15
"""Re-flotation by wall sides is first order in the draft change: above this fraction of the
hull's own draft the answer warns."""


def fresh_water_sinkage_m(displacement_m3: float, waterplane_area_m2: float,
                          draft_density_kg_m3: float, density_kg_m3: float) -> float:
    """Parallel sinkage from the loading density to the local one, eq (1), m (positive down).

    Parameters
    ----------
    displacement_m3 : float
        Displaced volume in water of the loading density, m^3.
    waterplane_area_m2 : float
        Waterplane area, m^2.
    draft_density_kg_m3 : float
        Density of the water the drafts were read in, kg/m^3.
    density_kg_m3 : float
        Density of the water here, kg/m^3.
    """
    volume = positive(displacement_m3, "displacement_m3")
    area = positive(waterplane_area_m2, "waterplane_area_m2")
    rho0 = positive(draft_density_kg_m3, "ship.draft_density_kg_m3")
    rho = positive(density_kg_m3, "water.density_kg_m3")
    return volume * (rho0 / rho - 1.0) / area


def refloat_wall_sided(hull: SectionHull, draft_aft_m: float, draft_fwd_m: float) -> SectionHull:
    """The hull floating at drafts ``draft_aft_m`` (at the AP) and ``draft_fwd_m`` (at the FP).

    Each section's waterline moves by ``delta(x) = T(x) - k(x)``, the new keel depth (linear
    between the perpendiculars) minus the hull's own; its area becomes ``S + B delta`` (wall
    sides at the waterline, clipped at zero), its beam is kept.  First order in ``delta``:
    exact for wall-sided ships, and the usual approximation of a loading condition near the
    hull's own.

    Parameters
    ----------
    hull : SectionHull
        The hull at its own floating position.
    draft_aft_m, draft_fwd_m : float
        Drafts at the aft and forward perpendiculars, m.
    """
    aft = positive(draft_aft_m, "ship.draft_aft_m")
    fwd = positive(draft_fwd_m, "ship.draft_fwd_m")
    x = hull.x_m
    keel_new = aft + (fwd - aft) * x / hull.lpp_m
    if np.any(keel_new <= 0.0):
        raise PhysicsError("ship.draft_fwd_m", "the trim lifts an end of the keel out of the "
                           "water: the drafts give a negative keel depth at the hull's end")
    delta = keel_new - hull.keel_depth_at(x)
    area = np.maximum(hull.area_m2 + hull.beam_m * delta, 0.0)
    if not np.any(area > 0.0):
        raise PhysicsError("ship.draft_aft_m", "at these drafts nothing of the hull is "
                           "submerged")
    mean = 0.5 * (aft + fwd)
    return SectionHull(x_m=x, area_m2=area, beam_m=hull.beam_m, lpp_m=hull.lpp_m,
                       draft_m=mean, keel_depth_m=keel_new, name=hull.name,
                       description=hull.description)


def draft_change_fraction(hull: SectionHull, draft_aft_m: float, draft_fwd_m: float) -> float:
    """Largest draft change of a re-flotation over the hull's own draft."""
    ends = np.array([0.0, hull.lpp_m])
    change = np.abs(np.array([draft_aft_m, draft_fwd_m]) - hull.keel_depth_at(ends))
    return float(change.max() / hull.draft_m)


def transverse_metacentre_m(hull: SectionHull) -> tuple[float, float]:
    """``(KB, BM)`` of the hull upright, m.

    ``BM = I_T / V`` with the waterplane's transverse moment of inertia
    ``I_T = int B(x)^3 / 12 dx`` (:attr:`SectionHull.waterplane_transverse_inertia_m4`);
    ``KB`` by Morrish's formula ``KB = T (5/6 - C_B / (3 C_WP))`` (the sections' vertical
    distribution is not in a section table).
    """
    inertia = hull.waterplane_transverse_inertia_m4
    hydro = hull.hydrostatics
    kb = hydro.draft_m * (5.0 / 6.0 - min(hydro.block_coefficient, 1.0)
                          / (3.0 * min(hydro.waterplane_coefficient, 1.0)))
    return kb, inertia / hydro.displacement_m3


def metacentric_height_m(hull: SectionHull, gm_m: float | None = None,
                         kg_m: float | None = None) -> tuple[float, float]:
    """``(GM, KG)`` from whichever of the two is given, m (``GM = KB + BM - KG``).

    Raises
    ------
    InputError
        Neither given.
    PhysicsError
        A GM that is not positive (the ship is unstable upright: no heel or roll answer).
    """
    kb, bm = transverse_metacentre_m(hull)
    if gm_m is not None:
        gm = finite_number(gm_m, "ship.gm_m")
        kg = kb + bm - gm
        field = "ship.gm_m"
    elif kg_m is not None:
        kg = finite_number(kg_m, "ship.kg_m")
        gm = kb + bm - kg
        field = "ship.kg_m"
    else:
        raise InputError("ship.gm_m", "the metacentric height (gm_m) or the centre of gravity "
                         "above the keel (kg_m) is needed for heel and roll")
    if not gm > 0.0:
        raise PhysicsError(field, f"GM = {gm:.3f} m is not positive: the ship is unstable "
                           "upright (KM = KB + BM = {:.2f} m)".format(kb + bm))
    return gm, kg


def bilge_radius_m(beam_m: float, draft_m: float, midship_coefficient: float) -> float:
    """Bilge radius of a midship section of coefficient ``C_M`` with a flat bottom and
    vertical sides: the area lost to the rounded bilges, ``2 (1 - pi/4) r^2``, equals
    ``(1 - C_M) B T``, m."""
    lost = max(1.0 - min(midship_coefficient, 1.0), 0.0) * beam_m * draft_m
    return min(math.sqrt(lost / (2.0 * (1.0 - math.pi / 4.0))), 0.5 * beam_m, draft_m)
