"""A hull as a slender-body source distribution on a uniform fine grid.

Slender-body theory needs the section-area curve ``S(x)``, its derivative (the strength of the
line of sources that displaces the flow around the hull) and the waterline beam ``B(x)`` (over
which the pressure is integrated, Gourlay 2009 eq 6-7).  The hull's shape-preserving cubic curves
are sampled at ``n`` equally spaced nodes between the submerged extremities; between the nodes
``S`` and ``B`` are then taken as piecewise linear, so that ``S'`` is piecewise constant.  With
this representation every integral the squat needs is evaluated exactly (see
:mod:`solver.squat.kernels`), and the only discretisation error is the O(h^2) one of the
piecewise-linear resampling of a smooth curve -- about 1e-5 at the default 400 nodes, far below
the interpolation uncertainty of a coarse table (which the cubic curves minimise).

Open ends
---------
- **Transom stern** (``S > 0`` at the aft end): the flow is taken to leave the transom cleanly,
  the "hydrodynamic" section area continuing constant in the dead-water region behind it
  (Tuck 1966 for non-closing sterns; Gourlay 2008).  So there is *no* source at the transom:
  ``S'`` is integrated over the hull only and the jump of ``S`` to zero behind the transom is
  not a sink.
- **Open forward end** (``S > 0`` at the foremost station, e.g. a table that stops at the FP
  although a bulb protrudes ahead of it): water must be displaced there, and a jump of ``S`` would
  be a concentrated source whose pressure integral diverges wherever ``B > 0``.  The section
  area and beam are therefore closed linearly to zero ahead of the last station, over the length
  at which the table's own end slope reaches zero (at least 1 % and at most 5 % of the
  submerged length); the result carries a warning saying so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

DEFAULT_NODES = 400
OPEN_END_FRACTION = 0.01  # an end whose area exceeds 1 % of the largest is "open"


@dataclass(frozen=True, eq=False)
class SourceDistribution:
    """Slender-body representation of a hull on ``n`` uniform nodes.

    Attributes
    ----------
    x : ndarray, shape (n,)
        Nodes, m from the AP, from the aft extremity to the (possibly closed) forward end.
    spacing : float
        Node spacing ``dx``, m.
    area, beam : ndarray, shape (n,)
        ``S`` (m^2) and ``B`` (m) at the nodes.
    weights : ndarray, shape (n,)
        Integral of each node's hat function, m (trapezoid weights).
    d_area : ndarray, shape (n-1,)
        Change of ``S`` across each cell, m^2 (``S'`` times the cell length).
    cell_mid : ndarray, shape (n-1,)
        Cell midpoints, m.
    lcf : float
        Longitudinal centre of flotation, m from the AP.
    waterplane_area, waterplane_inertia : float
        ``A`` (m^2) and ``I_LCF`` (m^4) of the hull's hydrostatics (Gourlay 2009, eq 8-10).
    bow_closure_m : float
        Length over which an open forward end was closed (0 when the table closes), m.
    midships : float
        Submerged midships of the hull (halfway between its submerged extremities), m.
    """

    x: np.ndarray
    spacing: float
    area: np.ndarray
    beam: np.ndarray
    weights: np.ndarray
    d_area: np.ndarray
    cell_mid: np.ndarray
    lcf: float
    waterplane_area: float
    waterplane_inertia: float
    bow_closure_m: float
    midships: float

    @property
    def n(self) -> int:
        return int(self.x.size)

    @property
    def length(self) -> float:
        return float(self.x[-1] - self.x[0])

    @property
    def lever(self) -> np.ndarray:
        """Lever ``x - x_LCF`` of each node, m."""
        return self.x - self.lcf


def _bow_closure(hull) -> float:
    """Length ahead of the last station over which an open forward end is closed, m."""
    area = hull.area_m2
    if area[-1] <= OPEN_END_FRACTION * area.max():
        return 0.0
    length = hull.submerged_length_m
    slope = float(hull.area_curve(hull.x_fwd_m, 1))  # dS/dx at the forward end
    natural = area[-1] / -slope if slope < 0.0 else np.inf
    return float(np.clip(natural, 0.01 * length, 0.05 * length))


def _hydrodynamic_curves(hull, x: np.ndarray, closure: float):
    """``S`` and ``B`` at ``x`` with an open forward end closed linearly over ``closure``."""
    area = hull.area_at(x)
    beam = hull.beam_at(x)
    if closure > 0.0:
        x_end = hull.x_fwd_m + closure
        ahead = x > hull.x_fwd_m
        fraction = np.clip((x_end - x[ahead]) / closure, 0.0, 1.0)
        area[ahead] = hull.area_m2[-1] * fraction
        beam[ahead] = hull.beam_m[-1] * fraction
    return area, beam


def source_distribution(hull, n: int = DEFAULT_NODES,
                        spacing: float | None = None) -> SourceDistribution:
    """Sample ``hull`` as a slender-body source distribution on uniform nodes.

    Parameters
    ----------
    hull : SectionHull
    n : int
        Number of nodes (>= 20) spanning the hull exactly, when ``spacing`` is not given.
    spacing : float, optional
        Node spacing, m: nodes start at the aft extremity and continue past the (closed)
        forward end to the first node at or beyond it, where ``S = B = 0``.  Used to put two
        hulls on grids of one spacing (:mod:`solver.passing`).

    Returns
    -------
    SourceDistribution
    """
    key = ("n", int(n)) if spacing is None else ("spacing", float(spacing))
    cache = hull.__dict__.setdefault("_source_cache", {})
    if key in cache:
        return cache[key]
    closure = _bow_closure(hull)
    x_end = hull.x_fwd_m + closure
    if spacing is None:
        x = np.linspace(hull.x_aft_m, x_end, int(max(n, 20)))
    else:
        count = int(np.ceil((x_end - hull.x_aft_m) / spacing - 1e-9)) + 1
        x = hull.x_aft_m + spacing * np.arange(max(count, 20))
    area, beam = _hydrodynamic_curves(hull, x, closure)
    if closure > 0.0:
        area[x >= x_end] = 0.0
        beam[x >= x_end] = 0.0
    n = x.size
    step = float(x[1] - x[0])
    weights = np.full(n, step)
    weights[[0, -1]] = 0.5 * step
    hydro = hull.hydrostatics
    dist = SourceDistribution(
        x=x, spacing=step, area=area, beam=beam, weights=weights,
        d_area=np.diff(area), cell_mid=0.5 * (x[1:] + x[:-1]),
        lcf=hydro.lcf_m, waterplane_area=hydro.waterplane_area_m2,
        waterplane_inertia=hydro.waterplane_inertia_lcf_m4, bow_closure_m=closure,
        midships=hull.submerged_midships_m,
    )
    for array in (x, area, beam, weights, dist.d_area, dist.cell_mid):
        array.setflags(write=False)
    cache[key] = dist
    return dist
