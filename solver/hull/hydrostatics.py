"""Hydrostatics of a :class:`~solver.hull.sections.SectionHull`.

Integrals of the section-area and waterline-beam curves (the shape-preserving cubic
interpolants of the station data), taken exactly by 4-point Gauss--Legendre quadrature on each
interval between stations (exact for the cubic times a quadratic weight):

- displacement volume  ``V = int S dx``,               LCB ``= int x S dx / V``;
- waterplane area      ``A = int B dx``,               LCF ``= int x B dx / A``;
- longitudinal second moment of the waterplane about the LCF,
  ``I_LCF = int (x - x_LCF)^2 B dx``  (Gourlay 2009, eq 10).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

_GAUSS_U, _GAUSS_W = np.polynomial.legendre.leggauss(4)


def quadrature_nodes(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gauss--Legendre nodes and weights (4 per interval) covering the stations ``x``.

    Returns
    -------
    nodes, weights : ndarray
        Flattened nodes (m) and weights (m) such that ``sum(w * f(nodes))`` integrates a
        piecewise polynomial of degree <= 7 between the stations exactly.
    """
    left, right = x[:-1, None], x[1:, None]
    half = 0.5 * (right - left)
    nodes = (left + half * (1.0 + _GAUSS_U[None, :])).ravel()
    weights = (half * _GAUSS_W[None, :]).ravel()
    return nodes, weights


@dataclass(frozen=True)
class Hydrostatics:
    """Hydrostatic particulars at the static floating position (SI; x forward from the AP)."""

    displacement_m3: float
    lcb_m: float
    waterplane_area_m2: float
    lcf_m: float
    waterplane_inertia_lcf_m4: float
    lpp_m: float
    ap_m: float
    fp_m: float
    x_aft_m: float
    x_fwd_m: float
    submerged_length_m: float
    beam_m: float
    draft_m: float
    max_section_area_m2: float
    x_max_section_m: float
    block_coefficient: float
    prismatic_coefficient: float
    midship_coefficient: float
    waterplane_coefficient: float
    wetted_surface_estimate_m2: float

    def as_dict(self) -> dict:
        return asdict(self)


def compute_hydrostatics(hull) -> Hydrostatics:
    """Compute the hydrostatics of ``hull`` (a :class:`SectionHull`).

    Coefficients use the length between perpendiculars, the largest waterline beam and the
    draft amidships: ``Cb = V / (Lpp B T)``, ``Cm = S(Lpp/2) / (B T)``,
    ``Cp = V / (S(Lpp/2) Lpp)``, ``Cwp = A / (Lpp B)``.  The wetted surface is Denny--Mumford's
    estimate ``1.7 Lpp T + V / T`` (for reference only).
    """
    nodes, weights = quadrature_nodes(hull.x_m)
    area = hull.area_at(nodes)
    beam = hull.beam_at(nodes)
    volume = float(weights @ area)
    waterplane = float(weights @ beam)
    lcb = float(weights @ (nodes * area)) / volume
    lcf = float(weights @ (nodes * beam)) / waterplane
    inertia = float(weights @ ((nodes - lcf) ** 2 * beam))
    # The shape-preserving interpolant takes its extreme values at the stations.
    i_max = int(np.argmax(hull.area_m2))
    beam_max = float(hull.beam_m.max())
    lpp, draft = hull.lpp_m, hull.draft_m
    midship_area = float(hull.area_at(0.5 * lpp))
    return Hydrostatics(
        displacement_m3=volume,
        lcb_m=lcb,
        waterplane_area_m2=waterplane,
        lcf_m=lcf,
        waterplane_inertia_lcf_m4=inertia,
        lpp_m=lpp,
        ap_m=0.0,
        fp_m=lpp,
        x_aft_m=hull.x_aft_m,
        x_fwd_m=hull.x_fwd_m,
        submerged_length_m=hull.submerged_length_m,
        beam_m=beam_max,
        draft_m=draft,
        max_section_area_m2=float(hull.area_m2[i_max]),
        x_max_section_m=float(hull.x_m[i_max]),
        block_coefficient=volume / (lpp * beam_max * draft),
        prismatic_coefficient=volume / (midship_area * lpp) if midship_area > 0 else float("nan"),
        midship_coefficient=midship_area / (beam_max * draft),
        waterplane_coefficient=waterplane / (lpp * beam_max),
        wetted_surface_estimate_m2=1.7 * lpp * draft + volume / draft,
    )
