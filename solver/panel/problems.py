"""Radiation and diffraction of waves by one or two floating bodies, at zero or forward speed.

Forward speed (Yuan, Incecik & Day 2014 eq 4-9, 25-28, 40; ``speed_m_s``): the pieces that change
are in :mod:`solver.panel.forward` -- the m-terms in the body conditions, eq 9's operator on the
free surface with upwind differences (``S_F D_x``, ``S_F D_xx`` built once per mesh), the
Doppler-shifted radiation condition, and ``u0 phi_x`` in the pressure; everything below holds
with ``omega`` the encounter frequency.

The 3-D Rankine source method of Yuan, Incecik & Day (2014) at ``u0 = 0``: the fluid
domain is bounded by the bodies' wetted surfaces ``S_B``, the free surface ``S_F`` (``z = 0``,
truncated), the control surface ``S_C`` (:mod:`solver.panel.freesurface`) and the seabed
``z = -h``, which the Green function's image takes care of (Yuan, Incecik & Day 2014 eq 38-39: ``G =
1/r + 1/r'``, :class:`~solver.panel.influence.ImageSystem` with ``depth_m = h``).  Conventions are
those of :mod:`solver.panel.coefficients`: time factor ``exp(-i omega t)``, pressure ``p = i
omega rho phi`` (eq 28 at ``u0 = 0``), force ``F = -int p n dS`` with ``n`` out of the body into
the fluid, radiation force ``F_i = (omega^2 A_ij + i omega B_ij) eta_j``.

The problems
------------
For each frequency ``omega`` (wavenumber ``k``: ``omega^2 = g k tanh(k h)``) the potentials
``psi_j`` of unit *velocity* in each mode ``j`` of each body, the other body fixed (eq 4-7 at
``u0 = 0``: ``d psi_j / dn = n_j`` on the moving body, 0 on the other), and the diffraction
potential ``phi_7`` of each heading (eq 2-3: ``d phi_7/dn = -d phi_0/dn`` on all bodies) satisfy

- on the free surface eq 9 at ``u0 = 0``, ``g d phi/dz - omega^2 phi = 0``
  (:func:`free_surface_condition`);
- on the control surface a radiation condition (:func:`radiation_condition_operator`):
  ``"eigenfunction"`` (default with a circular control surface), the exact
  Dirichlet-to-Neumann map of the fluid outside the circle, expanded in the finite-depth
  eigenfunctions (propagating and evanescent modes); or the paper's Sommerfeld condition eq 27,
  ``d phi/dR - i k phi = 0`` (``"sommerfeld"``, default with a rectangle); or its
  cylindrical-spreading form ``d phi/dR = (i k - 1/(2R)) phi`` (``"cylindrical"``).

On every boundary the conditions take the form ``d phi/dn = C phi`` with ``n`` into the fluid:
``C = -omega^2/g`` on the free surface (``n = -z``), ``C = -i k`` (eq 27) on the control
surface (``n = -R``), or the eigenfunction operator.

Two discretisations (flat constant panels, :mod:`solver.panel.influence`), one unknown per
panel, collocation at the panel centroids:

- ``"direct"`` (default): Green's second identity with the potential as unknown on all the
  boundaries, free-surface panels on ``z = 0``:
  ``2 pi phi_i - sum_j D_ij phi_j + sum_{j in F, C} S_ij (C phi)_j = -sum_{j in B} S_ij q_j``
  (:mod:`solver.panel.influence`: ``S`` the source, ``D`` the dipole influence, both with the
  seabed image; ``q`` the bodies' normal velocity).  The solid angles of
  the closed boundary add up to ``2 pi`` at every point, and the method converges at second
  order on curved bodies.  Its collocated free surface carries waves 0.6 % too long at 15
  panels per wavelength (1.2 % at 10).
- ``"source"`` (Yuan, Incecik & Day 2014 s. 4, eq 38-41): source strengths on the body panels, on
  the free-surface panels raised by ``sqrt(area)`` above their collocation points on ``z = 0``, and
  on the control surface; ``phi = S sigma``.  The raised sources carry waves with almost no
  numerical dispersion (1e-4), but flat source panels on a curved body converge at first
  order: the added masses of a hemisphere come out about 3 % high at 1000 body panels, 5 % at
  250, which the direct formulation does not suffer.  With forward speed it is
  Yuan, Incecik & Day's (2014) own scheme: ``phi_x`` analytic (the x-derivative of the source
  influence, Hess & Smith), ``phi_xx`` by the upwind differences of eq 40 applied to the free
  surface's potentials ``S_F sigma``, the pressure's ``u0 phi_x`` on the hull analytic too.  Sources
  raised by ``sqrt(area)`` cannot carry waves a few panels long, and the scattered waves astern of a
  ship at ``tau > 1/4`` are shorter than the transverse Kelvin wave (``1/2.8`` of it at
  ``tau = 1.1``): with the Kelvin wave at 4 or 8 panels the Wigley III hull's heave at Fn 0.3
  came out 2.20 and 1.73 with 30 x 6 and 40 x 8 hull panels (lambda/L 1.25; 2.06 at 1.5
  against 1.15 direct), with 12 panels 1.96 and 2.19 (1.16, 1.17 at 1.5), as the direct
  formulation gives (1.95 with 12; 2.31, 1.15 with 4) -- so with speed the source formulation
  needs ``FreeSurfaceOptions.kelvin_panels >= 12`` (:data:`SOURCE_KELVIN_PANELS`).

The influence matrices are built once per mesh and reused for every frequency of a band and
every problem; per frequency only the complex system is formed (vectorised) and factorised once
(LAPACK ``getrf``) for all right-hand sides (``6 n_bodies`` radiation problems and one
diffraction problem per heading).  The free surface is meshed for a band of frequencies at a
time (:class:`~solver.panel.freesurface.FreeSurfaceOptions`, ``band_ratio``): panels sized by
the band's shortest wavelength, a local radiation condition's control surface placed by its
longest.

Accuracy
--------
Measured on the floating hemisphere in deep water against Hulme (1982) and Capytaine, with the
defaults (circle of radius ``2a``, eigenfunction condition, 15 panels per wavelength): with 16 x
64 body panels (2500-3300 unknowns) heave added mass and damping within 1.5 % for ``ka`` 0.1-3,
surge added mass within 3 %, surge damping within 3 % for ``ka <= 2`` and 3.8 % low at ``ka =
3`` -- where the waves are 2 radii long and the free surface needs more panels per wavelength:
2.2 %, 1.6 %, 1.2 % low with 20, 25, 30; with 12 x 48 panels (1700-3800 unknowns) within 3 % but
for the surge damping at ``ka >= 2`` (3-4 % low). Moving the control surface from ``1.5a`` to
``4a`` moves the results by 1-3 % (the discrete reflection at the free surface's outer edge).
With the Sommerfeld condition eq 27 the errors fall only slowly with the control surface's
distance (heave damping at ``ka = 1``: 7 %, 3.5 %, 2 %, 1.2 % at 0.5, 1, 1.5, 2 wavelengths,
with 2 to 4 times the unknowns); its cylindrical form is as good as the eigenfunction condition
half a wavelength away (1-4.5 %) but gains nothing farther out.  See
``tests/test_panel_waves.py``.

Deep water
----------
``depth_m=None`` is modelled as water of depth ``D = max(4 / k_min, 4 T, r)`` (``k_min`` the
band's smallest deep-water wavenumber, ``T`` the bodies' draft, ``r`` half their largest
waterline dimension) with the seabed image: ``tanh(k D) >= tanh 4 = 0.9993``, so that the
waves differ from deep water by less than ``1e-3``, and the seabed lies far enough below the
keel not to change the local flow (at ``D = 2 T`` the heave added mass of a hemisphere rises
by 4 %, at ``4 T`` by 0.1 %), while the fluid domain stays closed (the control surface ends on
the seabed), which the direct formulation needs.  The results are labelled deep water
(``depth_m = None``); their ``wavenumber`` is that of depth ``D``.

Forces
------
``A_ij = -rho Re sum psi_j n_i dS``, ``B_ij = -rho omega Im sum psi_j n_i dS`` (eq 29-32 at
``u0 = 0``), ``F_FK,i = -i omega rho sum phi_0 n_i dS``, ``F_D,i = -i omega rho sum phi_7 n_i
dS`` (eq 33-34), midpoint rule on the panels, per unit wave amplitude of the incident wave of
:mod:`solver.panel.coefficients` (:func:`incident_potential`).  The Haskind relation
(:func:`haskind_excitation`) gives the excitation from the radiation potentials alone, a check
of the diffraction solution.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from scipy.sparse import diags
from scipy.special import hankel1e, kve

from solver.constants import FREQUENCY_RANGE_RAD_S, GRAVITY_M_S2, SEAWATER_DENSITY_KG_M3
from solver.dispersion import evanescent_wavenumbers
from solver.errors import InputError
from solver.panel.coefficients import WaveCoefficients
from solver.panel.forward import (
    doppler_condition,
    m_terms,
    ring_wavelengths,
    surface_gradient_x,
    upstream_edge,
    upwind_operators,
    wave_frequency,
)
from solver.panel.freesurface import (
    CONTROL_FIRST_ROW,
    FreeSurfaceMesh,
    FreeSurfaceOptions,
    free_surface_mesh,
    free_surface_panel_of,
)
from solver.panel.influence import ImageSystem, influence_matrices
from solver.panel.mesh import PanelMesh, _reference_points
from solver.panel.radiation import finite_depth_wavenumber
from solver.validation import finite_number, positive

DEEP_WATER_KH = 4.0
"""Deep water is modelled as a depth ``D`` with ``k_min D`` at least this (module notes) ..."""
DEEP_WATER_DRAFTS = 4.0
"""... and at least this many times the bodies' draft, and their waterline half-extent."""
MEMORY_LIMIT_BYTES = 16 * 2 ** 30
"""Default limit on the memory of the dense matrices of one mesh (16 GiB)."""
BYTES_PER_PANEL_PAIR = 40
"""Two real influence matrices (16 bytes a pair), the complex system (16), and a margin for
the copy made while building them (8)."""
FORMULATIONS = ("direct", "source")
RADIATION_CONDITIONS = ("eigenfunction", "sommerfeld", "cylindrical", "doppler", "doppler-rest",
                        "nakos")
SPEED_CONDITIONS = ("doppler", "doppler-rest", "sommerfeld", "cylindrical", "nakos")
"""Radiation conditions with forward speed (the eigenfunction map is exact at zero speed only)."""
SOURCE_KELVIN_PANELS = 12.0
"""With forward speed the source formulation's free surface must give the transverse Kelvin wave
at least this many panels (module notes)."""
BYTES_PER_FREE_PAIR_WITH_SPEED = 16
"""With forward speed, the source influence of the free surface times ``D_x`` and ``D_xx``
(two more real matrices, per pair of an unknown and a free-surface panel)."""


# ====================================================================== incident wave
def incident_potential(points, omega: float, wavenumber: float, headings, depth_m: float,
                       gravity: float = GRAVITY_M_S2) -> np.ndarray:
    """Potential of the incident wave of unit amplitude, ``phi_0``.

    ``phi_0 = -i (g / omega) cosh(k (z + h)) / cosh(k h) exp(i k (x cos beta + y sin beta))``,
    whose elevation ``(i omega / g) phi_0`` at ``z = 0`` is ``exp(i k (x cos beta + y sin
    beta))`` (:mod:`solver.panel.coefficients`).

    Parameters
    ----------
    points : array_like, shape (n, 3)
        m.
    omega : float
        rad/s.
    wavenumber : float
        ``k`` solving ``omega^2 = g k tanh(k h)``, rad/m.
    headings : array_like, shape (nh,)
        Wave directions ``beta``, rad.
    depth_m : float
        ``h``, m (deep water: a large depth).
    gravity : float
        m/s^2.

    Returns
    -------
    ndarray of complex, shape (n, nh)
        m^2/s per m of wave amplitude.
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    beta = np.atleast_1d(np.asarray(headings, dtype=float))
    k, h = float(wavenumber), float(depth_m)
    z = np.minimum(p[:, 2], 0.0)
    # cosh(k (z + h)) / cosh(k h) without overflow
    profile = np.exp(k * z) * (1.0 + np.exp(-2.0 * k * (z + h))) / (1.0 + np.exp(-2.0 * k * h))
    phase = k * (p[:, 0:1] * np.cos(beta)[None, :] + p[:, 1:2] * np.sin(beta)[None, :])
    return (-1j * gravity / omega) * profile[:, None] * np.exp(1j * phase)


def incident_gradient(points, omega: float, wavenumber: float, headings, depth_m: float,
                      gravity: float = GRAVITY_M_S2) -> np.ndarray:
    """Gradient of :func:`incident_potential`, shape (n, nh, 3), complex, m/s per m."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    beta = np.atleast_1d(np.asarray(headings, dtype=float))
    k, h = float(wavenumber), float(depth_m)
    phi = incident_potential(p, omega, k, beta, h, gravity)
    z = np.minimum(p[:, 2], 0.0)
    e = np.exp(-2.0 * k * (z + h))
    tanh = (1.0 - e) / (1.0 + e)                       # tanh(k (z + h))
    factor = np.stack(np.broadcast_arrays(1j * k * np.cos(beta)[None, :],
                                          1j * k * np.sin(beta)[None, :],
                                          (k * tanh)[:, None]), axis=-1)
    return phi[..., None] * factor


# ====================================================================== boundary conditions
def free_surface_condition(omega: float, gravity: float = GRAVITY_M_S2,
                           speed_m_s: float = 0.0) -> float:
    """Coefficient ``C`` of the free-surface condition ``d phi/dn = C phi`` (``n = -z``).

    Yuan, Incecik & Day 2014 eq 9, ``g phi_z - omega^2 phi + 2 i omega u0 phi_x + u0^2 phi_xx = 0``,
    at ``u0 = 0``: ``phi_z = (omega^2 / g) phi``, so ``C = -omega^2 / g``.  The one place where the
    free-surface condition enters the systems: with forward speed it would return the operator
    ``-(omega^2 - 2 i omega u0 D_x - u0^2 D_xx) / g`` built from the upwind difference
    operators ``D_x``, ``D_xx`` on the free-surface panels (eq 40,
    :func:`solver.panel.forward.upwind_operators`), which the solver applies as ``S_F @ C``
    (:class:`_System`); this function gives its zero-speed part.

    Parameters
    ----------
    omega : float
        Encounter frequency, rad/s.
    gravity : float
        m/s^2.
    speed_m_s : float
        Forward speed ``u0``; only 0 here (the operator's other terms are not diagonal).

    Returns
    -------
    float
        ``C``, 1/m.
    """
    if speed_m_s != 0.0:
        raise InputError("speed_m_s", "with forward speed the free-surface condition is an "
                         "operator (solve_wave_problems builds it)")
    return -omega * omega / gravity


@dataclass(frozen=True, eq=False)
class EigenfunctionCondition:
    """The eigenfunction radiation condition ``d phi/dn = C phi`` on a circular control surface.

    ``C[(c, r), (c', r')] = -sum_n L_n[c, c'] a[r, n] b[n, r']`` for control panels in column
    ``c`` and row ``r`` (:attr:`FreeSurfaceMesh.levels_m`): ``L_n`` the angular part (modes
    ``exp(i m theta)`` fitted to the columns, times ``lambda_mn``), ``b`` the projection of the
    rows' values on the depth eigenfunctions, ``a`` their row averages
    (:func:`radiation_condition_operator`).  Kept factored: applying it costs ``n_columns``
    times less than the dense matrix.
    """

    angular: np.ndarray   # (n_cols, n_cols, n_depth) complex: L_n[c, c'] as [c, c', n]
    average: np.ndarray   # (n_rows, n_depth)
    project: np.ndarray   # (n_depth, n_rows)

    ndim = 2

    @property
    def shape(self) -> tuple[int, int]:
        n = self.angular.shape[0] * self.average.shape[0]
        return n, n

    def dense(self) -> np.ndarray:
        """The matrix ``C``, (n_control, n_control), complex, 1/m."""
        n_cols, n_rows = self.angular.shape[0], self.average.shape[0]
        t = np.einsum("cun,rn,nv->cruv", self.angular, self.average, self.project)
        return -t.reshape(n_cols * n_rows, n_cols * n_rows)

    def left_multiply(self, a: np.ndarray) -> np.ndarray:
        """``a @ C`` for ``a`` of shape (k, n_control)."""
        n_cols, n_rows = self.angular.shape[0], self.average.shape[0]
        k = a.shape[0]
        x = (a.reshape(k * n_cols, n_rows) @ self.average).reshape(k, n_cols, -1)
        y = np.matmul(x.transpose(2, 0, 1), self.angular.transpose(2, 0, 1))  # (n, k, c')
        z = y.transpose(1, 2, 0).reshape(k * n_cols, -1) @ self.project
        return -z.reshape(k, n_cols * n_rows)

    def right_multiply(self, b: np.ndarray) -> np.ndarray:
        """``C @ b`` for ``b`` of shape (n_control, q)."""
        n_cols, n_rows = self.angular.shape[0], self.average.shape[0]
        q = b.shape[1]
        x = np.einsum("nv,uvq->nuq", self.project, b.reshape(n_cols, n_rows, q))
        y = np.matmul(self.angular.transpose(2, 0, 1), x)                     # (n, c, q)
        z = np.einsum("rn,ncq->crq", self.average, y)
        return -z.reshape(n_cols * n_rows, q)


def radiation_condition_operator(domain: FreeSurfaceMesh, omega: float, wavenumber: float,
                                 depth_m: float, condition: str = "eigenfunction",
                                 gravity: float = GRAVITY_M_S2, speed_m_s: float = 0.0):
    """The radiation condition on the control surface as ``d phi/dn = C phi`` (``n`` inwards).

    The one place where the radiation condition enters the systems:

    - ``"doppler"`` -- Yuan, Incecik & Day 2014 eq 25-26 with forward speed: the ring wave's local
      ``k_s`` and rotation ``theta`` (:func:`solver.panel.forward.doppler_condition`, source at the
      domain's centre), and where no scattered wave arrives (``S_c2``) the still-water
      Sommerfeld condition, quiet and non-reflecting; ``"doppler-rest"`` with eq 26 literally,
      ``d phi/dn = 0`` on ``S_c2`` (a wall, which can resonate with the domain); at ``u0 = 0``
      on a circle both are exactly eq 27;
    - ``"nakos"`` -- with forward speed, Yuan, Incecik & Day's (2014) comparison (eq 43, after Nakos
      1990): no condition on the control surface (``d phi/dn = 0`` there: Nakos's domain has none,
      and what reaches it is reflected, as Yuan, Incecik & Day's (2014) figs 17-20 show), and the
      upstream edge of the free surface quiescent,
      ``(i omega - u0 d/dx) phi = (i omega - u0 d/dx)^2 phi = 0``, which turns eq 9 there into
      ``d phi/dn = -4 omega^2 phi / g`` (:func:`solver.panel.forward.upstream_edge`);
    - ``"sommerfeld"`` -- Yuan, Incecik & Day 2014 eq 27, ``d phi/dn_out - i k phi = 0``:
      ``C = -i k``, local (with forward speed, ``k`` of the encounter frequency: the condition
      "without the Doppler correction" of Yuan, Incecik & Day's (2014) figs 15-16);
    - ``"cylindrical"`` -- the spreading of a ring wave ``phi ~ H0(kR) ~ exp(i k R)/sqrt(R)``,
      ``d phi/dR = (i k - 1/(2R)) phi`` along the horizontal direction ``e_R`` from the
      domain's centre, projected on the panel: ``C = (e_R . n)(i k - 1/(2R))``, local (on a
      circle ``e_R . n = -1``; the error left is ``O(1/(kR)^2)`` instead of ``O(1/(kR))``);
    - ``"eigenfunction"`` -- the exact Dirichlet-to-Neumann map of the fluid outside a
      circular control surface of radius ``R`` (no bodies there).  The potential on it is
      expanded in angular modes ``exp(i m theta)`` and in the depth eigenfunctions ``Z_0 =
      cosh(k (z + h))`` (waves) and ``Z_n = cos(k_n (z + h))`` with ``k_n tan(k_n h) =
      -omega^2/g`` (evanescent), each of which continues outwards as ``H_m(k R) Z_0`` or
      ``K_m(k_n R) Z_n`` (John 1950, Comm. Pure Appl. Math. 3, 45-101; as in Yeung's hybrid
      method, 1981, Appl. Ocean Res. 3, 119-133), so that ``d phi/dR = sum a_mn lambda_mn
      exp(i m theta) Z_n`` with ``lambda_m0 = k H_m'(kR)/H_m(kR)`` and ``lambda_mn = k_n
      K_m'(k_n R)/K_m(k_n R)``.  The modes (``|m| <= n_columns / 2``, one depth mode per row)
      are the Galerkin projections of the panels' piecewise-constant values, with exact
      integrals of ``exp(i m theta)`` over the columns and of ``Z_n`` over the rows, evaluated
      as column and row averages: an orthogonal projection, stable for any spacing of the
      columns (a least-squares fit of the modes to the panels' values is exact for smooth
      data but ill-conditioned on the uneven columns around two bodies).  It lets every
      outgoing wave out and carries the evanescent near field, so the control surface may
      stand close to the bodies.

    Parameters
    ----------
    domain : FreeSurfaceMesh
    omega : float
        rad/s.
    wavenumber : float
        ``k``, rad/m.
    depth_m : float
        ``h`` (the seabed image's depth), m.
    condition : {"eigenfunction", "sommerfeld", "cylindrical", "doppler"}
    gravity : float
        m/s^2.
    speed_m_s : float
        Forward speed ``u0``, m/s (``"eigenfunction"`` needs 0).

    Returns
    -------
    ndarray of complex, shape (n_control,), or EigenfunctionCondition
        The diagonal of ``C`` for the local conditions, the operator for ``"eigenfunction"``;
        1/m.
    """
    if condition not in RADIATION_CONDITIONS:
        raise InputError("radiation_condition", f"must be one of {list(RADIATION_CONDITIONS)} "
                         f"(got {condition!r})")
    n = domain.control_surface.n_panels
    if condition in ("doppler", "doppler-rest"):
        return doppler_condition(domain.control_surface, omega, speed_m_s, depth_m,
                                 domain.center_m, gravity,
                                 "rest" if condition == "doppler-rest" else "absorbing")
    if condition == "nakos":
        if speed_m_s == 0.0:
            raise InputError("radiation_condition", "'nakos' is an upstream condition: it "
                             "needs forward speed")
        return np.zeros(n, dtype=complex)
    if condition == "eigenfunction" and speed_m_s != 0.0:
        raise InputError("radiation_condition", "'eigenfunction' is exact at zero speed only: "
                         "with forward speed use 'doppler' (eq 25-26) or 'sommerfeld'")
    if condition == "sommerfeld":
        return np.full(n, -1j * wavenumber)
    if condition == "cylindrical":
        rel = domain.control_surface.centroids[:, :2] - domain.center_m
        radius = np.hypot(*rel.T)
        cosine = np.einsum("kj,kj->k", rel / radius[:, None],
                           domain.control_surface.normals[:, :2])
        return cosine * (1j * wavenumber - 0.5 / radius)
    return _eigenfunction_condition(domain, omega * omega / gravity, wavenumber, depth_m)


def _eigenfunction_condition(domain: FreeSurfaceMesh, big_k: float, k0: float, depth: float
                             ) -> EigenfunctionCondition:
    if domain.shape != "circle":
        raise InputError("radiation_condition", "'eigenfunction' needs a circular control "
                         "surface (free_surface.shape = 'circle')")
    outer, levels = domain.outer_m, domain.levels_m
    n_rows, n_cols = levels.size - 1, outer.shape[0]
    if domain.control_surface.n_panels != n_rows * n_cols:
        raise InputError("domain", "the control surface is not a grid of columns and rows")
    after = np.roll(outer, -1, axis=0)
    middle = 0.5 * (outer + after) - domain.center_m
    radii = np.hypot(*middle.T)
    radius = float(radii.mean())
    if np.ptp(radii) > 0.02 * radius:
        raise InputError("radiation_condition", "'eigenfunction' needs the control surface "
                         "on a circle about the domain's centre")
    rel = outer - domain.center_m
    start = np.arctan2(rel[:, 1], rel[:, 0])
    span = (np.roll(start, -1) - start) % (2.0 * math.pi)              # columns' angles
    height = -np.diff(levels)
    m_max = max(1, n_cols // 2)
    orders = np.arange(-m_max, m_max + 1)
    n_depth = n_rows
    kn = evanescent_wavenumbers(big_k, depth, n_depth - 1)
    # depth: Galerkin projection on the orthogonal Z_0 = cosh(k (z + h)) / cosh(k h) and
    # Z_n = cos(k_n (z + h)), with exact row integrals
    top, bottom = levels[:-1], levels[1:]

    def z0_integral(zz):  # int Z_0 dz = sinh(k (z + h)) / (k cosh(k h)), without overflow
        return np.exp(k0 * zz) * (1.0 - np.exp(-2.0 * k0 * (zz + depth))) \
            / (k0 * (1.0 + np.exp(-2.0 * k0 * depth)))
    integral = np.empty((n_rows, n_depth))
    integral[:, 0] = z0_integral(top) - z0_integral(bottom)
    integral[:, 1:] = (np.sin(kn[None, :] * (top[:, None] + depth))
                       - np.sin(kn[None, :] * (bottom[:, None] + depth))) / kn[None, :]
    e = math.exp(-2.0 * k0 * depth)
    norm = np.empty(n_depth)
    norm[0] = depth * 2.0 * e / (1.0 + e) ** 2 + (1.0 - e) / (1.0 + e) / (2.0 * k0)
    norm[1:] = 0.5 * depth + np.sin(2.0 * kn * depth) / (4.0 * kn)
    lam = np.empty((orders.size, n_depth), dtype=complex)
    lam[:, 0] = k0 * _hankel_ratio(np.abs(orders), k0 * radius)
    if n_depth > 1:
        lam[:, 1:] = kn[None, :] * _bessel_k_ratio(np.abs(orders)[:, None],
                                                  kn[None, :] * radius)
    # angle: Galerkin projection on exp(i m theta) with exact column integrals (stable for any
    # column spacing), evaluated as column averages
    with np.errstate(divide="ignore", invalid="ignore"):
        column = np.where(orders[None, :] == 0, span[:, None],
                          (np.exp(-1j * orders[None, :] * (start + span)[:, None])
                           - np.exp(-1j * orders[None, :] * start[:, None]))
                          / (-1j * orders[None, :]))                  # int exp(-i m theta)
    project_angle = column.T / (2.0 * math.pi)                         # (n_m, n_cols)
    average_angle = np.conj(column) / span[:, None]                    # (n_cols, n_m)
    angular = np.einsum("cm,mn,mu->cun", average_angle, lam, project_angle)
    return EigenfunctionCondition(angular, integral / height[:, None],
                                  (integral / norm[None, :]).T)


def _hankel_ratio(m: np.ndarray, x: float) -> np.ndarray:
    """``H_m'(x) / H_m(x)`` (first kind), ``m >= 0``; Debye's limit where ``H_m`` overflows."""
    with np.errstate(all="ignore"):
        h_m = hankel1e(m, x)
        h_prev = np.where(m == 0, -hankel1e(1, x), hankel1e(np.abs(m - 1), x))
        ratio = h_prev / h_m - np.where(m == 0, 0.0, m / x)
    far = ~np.isfinite(ratio)
    ratio[far] = -np.sqrt(np.maximum(m[far] ** 2 - x * x, 0.0)) / x
    return ratio


def _bessel_k_ratio(m: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``K_m'(x) / K_m(x)``, ``m >= 0``; the uniform asymptotic limit where ``K_m`` overflows."""
    m, x = np.broadcast_arrays(m, x)
    with np.errstate(all="ignore"):
        k_m = kve(m, x)
        k_prev = np.where(m == 0, kve(1, x), kve(np.abs(m - 1), x))
        ratio = np.array(-k_prev / k_m - np.where(m == 0, 0.0, m / x), dtype=float)
    far = ~np.isfinite(ratio)
    ratio[far] = -np.sqrt(m[far] ** 2 + x[far] ** 2) / x[far]
    return ratio


def _apply_condition(condition, values: np.ndarray) -> np.ndarray:
    """``C @ values`` for a diagonal (vector) or an eigenfunction condition."""
    if isinstance(condition, EigenfunctionCondition):
        return condition.right_multiply(values)
    return condition[:, None] * values


# ====================================================================== memory guard
def estimate_memory_bytes(n_panels: int, n_free: int = 0) -> int:
    """Bytes of the dense matrices of ``n_panels`` unknowns (:data:`BYTES_PER_PANEL_PAIR`),
    with forward speed ``n_free`` free-surface panels (:data:`BYTES_PER_FREE_PAIR_WITH_SPEED`).
    """
    return int(BYTES_PER_PANEL_PAIR) * int(n_panels) ** 2 + \
        int(BYTES_PER_FREE_PAIR_WITH_SPEED) * int(n_panels) * int(n_free)


def _check_memory(n_panels: int, limit: float, field_name: str = "free_surface",
                  n_free: int = 0) -> None:
    need = estimate_memory_bytes(n_panels, n_free)
    if need > limit:
        largest = int(math.sqrt(limit / BYTES_PER_PANEL_PAIR))
        raise InputError(field_name, f"{n_panels} panels need about {need / 2 ** 30:.1f} "
                         f"GiB of dense matrices, more than memory_limit_bytes = "
                         f"{limit / 2 ** 30:.1f} GiB (at most about {largest} panels): use "
                         "fewer panels per wavelength, a smaller domain, a coarser body mesh "
                         "or fewer, higher frequencies")


# ====================================================================== mesh plan
@dataclass(frozen=True, eq=False)
class MeshPlan:
    """The mesh of one band of frequencies, before any influence matrix is built.

    Attributes
    ----------
    index : ndarray of int
        Positions of the band's frequencies among the sorted frequencies.
    omega : ndarray
        The band's frequencies, rad/s.
    wavenumber : ndarray
        Their wavenumbers at :attr:`depth_m`, rad/m.
    depth_m : float
        Depth of the seabed image (``D`` for deep water, module notes), m.
    domain : FreeSurfaceMesh
    n_panels : int
        Unknowns: body, free-surface and control-surface panels.
    memory_bytes : int
        Estimated memory of the dense matrices (:func:`estimate_memory_bytes`).
    """

    index: np.ndarray
    omega: np.ndarray
    wavenumber: np.ndarray
    depth_m: float
    domain: FreeSurfaceMesh
    n_panels: int
    memory_bytes: int


def _planning_inputs(bodies, omegas, depth_m, free_surface, radiation_condition, gravity,
                     memory_limit_bytes, speed_m_s, headings, free_surface_speed):
    """The checked inputs of :func:`plan_wave_meshes` and :func:`estimate_wave_meshes`: the
    merged mesh, frequencies, depth, gravity, speed, headings, the ring-wave speed, the
    free-surface options and the memory limit."""
    mesh = _merge(bodies)
    omega = _frequencies(omegas)
    depth = positive(depth_m, "depth_m", optional=True)
    g = positive(gravity, "gravity")
    speed = _speed(speed_m_s)
    beta = _headings(headings)
    ring_speed = speed if free_surface_speed else 0.0
    opts, _ = _resolve(free_surface, radiation_condition, ring_speed)
    limit = positive(memory_limit_bytes, "memory_limit_bytes")
    return mesh, omega, depth, g, speed, beta, ring_speed, opts, limit


def plan_wave_meshes(bodies, omegas, depth_m: float | None = None, *,
                     free_surface: FreeSurfaceOptions | None = None,
                     radiation_condition: str | None = None, gravity: float = GRAVITY_M_S2,
                     memory_limit_bytes: float = MEMORY_LIMIT_BYTES,
                     field: str = "free_surface", speed_m_s: float = 0.0,
                     headings=(0.0,), free_surface_speed: bool = True
                     ) -> tuple[MeshPlan, ...]:
    """The meshes :func:`solve_wave_problems` would solve on, checked against the memory limit.

    Cheap (no influence matrix): meshes the free surface and control surface of each band of
    frequencies, so that a request can be refused before it is queued.

    Parameters
    ----------
    bodies, omegas, depth_m, free_surface, radiation_condition, gravity, memory_limit_bytes
        As for :func:`solve_wave_problems`.
    field : str
        Field named by the memory guard's error.
    speed_m_s, headings, free_surface_speed
        As for :func:`solve_wave_problems`: with forward speed the free surface is meshed for
        the shortest ring wave (:func:`solver.panel.forward.ring_wavelengths`; without the
        free surface's speed terms, the wave of the encounter frequency) and incident wave of
        each encounter frequency, the control surface placed by the longest.

    Returns
    -------
    tuple of MeshPlan

    Raises
    ------
    InputError
        Bad input, or ``field`` when a band's dense matrices would exceed
        ``memory_limit_bytes`` (the message gives the estimate and the limit).
    """
    mesh, omega, depth, g, speed, beta, ring_speed, opts, limit = _planning_inputs(
        bodies, omegas, depth_m, free_surface, radiation_condition, gravity,
        memory_limit_bytes, speed_m_s, headings, free_surface_speed)
    draft = -float(mesh.vertices[:, 2].min())
    if depth is not None and draft > depth * (1.0 + 1e-9):
        raise InputError("depth_m", f"the bodies reach {draft:g} m below the surface, deeper "
                         f"than the water ({depth:g} m)")
    reach = 0.5 * float(np.ptp(mesh.vertices[:, :2], axis=0).max())
    plans = []
    short, long = _wavelengths(omega, depth, g, speed, beta, ring_speed)
    short = _kelvin_limit(short, omega, ring_speed, g, opts)
    for index in _bands(short, opts.band_ratio):
        w_band = omega[index]
        band_depth = depth if depth is not None else max(
            DEEP_WATER_KH * float(long[index].max()) / (2.0 * math.pi),
            DEEP_WATER_DRAFTS * draft, reach)
        k_band = np.array([finite_depth_wavenumber(w, band_depth, g) for w in w_band])
        lam_short, lam_long = _wavelengths(w_band, band_depth, g, speed, beta, ring_speed)
        lam_short = _kelvin_limit(lam_short, w_band, ring_speed, g, opts)
        domain = free_surface_mesh(mesh, float(lam_short.min()), float(lam_long.max()),
                                   band_depth, opts)
        n = mesh.n_panels + domain.n_panels
        n_free = domain.free_surface.n_panels if ring_speed else 0
        _check_memory(n, limit, field, n_free)
        plans.append(MeshPlan(index, w_band, k_band, band_depth, domain, n,
                              estimate_memory_bytes(n, n_free)))
    return tuple(plans)


@dataclass(frozen=True)
class MeshEstimate:
    """What :func:`estimate_wave_meshes` found without meshing: lower bounds of the finest band.

    Attributes
    ----------
    n_panels : int
        Unknowns at least: the body panels and the free-surface panels the domain needs.
    n_free : int
        Free-surface panels at least.
    n_control : int
        Control-surface panels at least.
    memory_bytes : int
        :func:`estimate_memory_bytes` of those counts (with speed, ``n_free`` counted).
    panel_size_m : float
        The largest free-surface panel, m (the shortest wave over the panels per wavelength).
    radius_m : float
        Distance from the centre of the waterlines to the control surface at least, m.
    """

    n_panels: int
    n_free: int
    n_control: int
    memory_bytes: int
    panel_size_m: float
    radius_m: float


def estimate_wave_meshes(bodies, omegas, depth_m: float | None = None, *,
                         free_surface: FreeSurfaceOptions | None = None,
                         radiation_condition: str | None = None,
                         gravity: float = GRAVITY_M_S2,
                         memory_limit_bytes: float = MEMORY_LIMIT_BYTES,
                         field: str = "free_surface", speed_m_s: float = 0.0,
                         headings=(0.0,), free_surface_speed: bool = True) -> MeshEstimate:
    """Bound the dense matrices of :func:`plan_wave_meshes` from below, without meshing.

    Bounded in time whatever the frequencies, headings and mesh density: the wavelengths of the
    highest frequency only (:func:`solver.panel.forward.ring_wavelengths` once, the incident
    waves of each heading), then counts.  The band holding the highest frequency has the
    smallest free-surface panels, at most ``h = lambda_min / panels_per_wavelength`` across,
    out to at least ``margin = max(margin_wavelengths lambda_max, margin_lengths L)`` beyond
    the waterlines (``lambda_max`` that frequency's longest wave, ``L`` the waterlines' largest
    dimension).  Counted from below:

    - free surface: the larger of ``area / h^2`` (the annulus ``pi ((r + margin)^2 - r^2)``
      around the farthest waterline point ``r``; a rectangle: its frame) and ``margin / h``
      rings of at least one panel per waterline vertex (the O-grid's rays start at every
      vertex of the waterline loop and are only added to);
    - control surface: at least ``max(rays, 2 pi (r + margin) / h)`` columns of rows from
      ``0.1 h`` high growing by ``depth_growth`` down to the depth (deep water: the band's
      seabed image, at least ``DEEP_WATER_KH lambda_max / 2 pi``), one row less for the last
      one's trimming.

    The Kelvin-wave refinement, the grading towards the bodies, the fans at corners and the
    join of two waterlines only add panels, so a run refused here would be refused by
    :func:`plan_wave_meshes` too; one passing here may still be (then by
    :func:`plan_wave_meshes` or :func:`solve_wave_problems`, in the job).

    Parameters
    ----------
    bodies, omegas, depth_m, free_surface, radiation_condition, gravity, memory_limit_bytes,
    field, speed_m_s, headings, free_surface_speed
        As for :func:`plan_wave_meshes`.

    Returns
    -------
    MeshEstimate

    Raises
    ------
    InputError
        Bad input, or ``field`` when the lower bound of the finest band's dense matrices
        exceeds ``memory_limit_bytes`` (the message gives the estimate and the limit).
    """
    mesh, omega, depth, g, speed, beta, ring_speed, opts, limit = _planning_inputs(
        bodies, omegas, depth_m, free_surface, radiation_condition, gravity,
        memory_limit_bytes, speed_m_s, headings, free_surface_speed)
    top = omega[-1:]
    short, long = _wavelengths(top, depth, g, speed, beta, ring_speed)
    h = float(short[0]) / opts.panels_per_wavelength
    on_surface = np.abs(mesh.vertices[:, 2]) <= 1e-9 * max(1.0, float(np.abs(
        mesh.vertices).max()))
    waterline = mesh.vertices[on_surface, :2] if on_surface.any() else mesh.vertices[:, :2]
    per_body = [int(np.count_nonzero(on_surface[np.unique(mesh.faces[mesh.body_index == b])]))
                for b in range(mesh.n_bodies)]
    # the join of two waterlines into one loop keeps at least half of either
    rays = max(per_body) // 2 if mesh.n_bodies > 1 else per_body[0]
    lo, hi = waterline.min(axis=0), waterline.max(axis=0)
    size = float(np.max(hi - lo))
    margin = max((opts.margin_wavelengths or 0.0) * float(long[0]), opts.margin_lengths * size)
    if opts.shape == "circle":
        center = 0.5 * (lo + hi)
        reach = float(np.hypot(*(waterline - center).T).max())
        radius = reach + margin if opts.radius_m is None else max(float(opts.radius_m), reach)
        area = math.pi * (radius ** 2 - reach ** 2)
        perimeter = 2.0 * math.pi * radius
        clear = radius - reach
    else:
        sides = np.full(4, margin) if opts.rectangle_m is None else \
            np.array(opts.rectangle_m, dtype=float).reshape(4)
        width, height = hi - lo
        area = float((width + sides[0] + sides[1]) * (height + sides[2] + sides[3])
                     - width * height)
        perimeter = float(2.0 * (width + sides[0] + sides[1] + height + sides[2] + sides[3]))
        reach = 0.5 * float(np.hypot(width, height))
        radius = clear = float(min(sides))
    n_free = max(int(area / h ** 2), int(clear / h) * rays)
    draft = -float(mesh.vertices[:, 2].min())
    seabed = depth if depth is not None else max(
        DEEP_WATER_KH * float(long[0]) / (2.0 * math.pi), DEEP_WATER_DRAFTS * draft, reach)
    first, rows, total = CONTROL_FIRST_ROW * h, 0, 0.0
    while total < seabed * (1.0 - 1e-9):
        total += first * opts.depth_growth ** rows
        rows += 1
    n_control = max(rays, int(perimeter / h)) * max(rows - 1, 1)
    n = mesh.n_panels + n_free + n_control
    need = estimate_memory_bytes(n, n_free if ring_speed else 0)
    if need > limit:
        largest = int(math.sqrt(limit / BYTES_PER_PANEL_PAIR))
        raise InputError(field, f"at least {n} panels ({mesh.n_panels} on the bodies, {n_free} "
                         f"on the free surface for waves of {float(short[0]):.3g} m at "
                         f"{float(top[0]):.4g} rad/s, {n_control} on the control surface) need "
                         f"at least {need / 2 ** 30:.1f} GiB of dense matrices, more than the "
                         f"{limit / 2 ** 30:.1f} GiB allowed (at most about {largest} panels): "
                         "use fewer panels per wavelength, a coarser body mesh or lower "
                         "frequencies")
    return MeshEstimate(n, n_free, n_control, need, h, radius)


def _wavelengths(omega: np.ndarray, depth: float | None, gravity: float, speed: float,
                 headings: np.ndarray, ring_speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Shortest and longest wavelength to mesh for at each frequency, m: the waves of the
    frequency at zero speed; the ring waves (of ``ring_speed``: 0 without the free surface's
    speed terms) and the incident waves with forward speed."""
    if speed == 0.0:
        lam = np.array([2.0 * math.pi / finite_depth_wavenumber(w, depth, gravity)
                        for w in omega])
        return lam, lam
    short, long = np.zeros(omega.size), np.zeros(omega.size)
    for i, w in enumerate(omega):
        ring = ring_wavelengths(w, ring_speed, depth, gravity)
        incident = [2.0 * math.pi / finite_depth_wavenumber(
            wave_frequency(w, speed, b, depth, gravity), depth, gravity) for b in headings]
        short[i] = min(ring[0], min(incident))
        long[i] = max(ring[1], max(incident))
    return short, long


KELVIN_REFINEMENT_MAX = 3.0
"""The Kelvin-wave rule (:attr:`FreeSurfaceOptions.kelvin_panels`) makes the free-surface
panels at most this many times smaller than the ring waves alone would."""


def _kelvin_limit(short: np.ndarray, omega: np.ndarray, speed: float, gravity: float,
                  opts: FreeSurfaceOptions) -> np.ndarray:
    """The wavelengths to mesh for, shortened where ``tau > 1/4`` so that the transverse
    Kelvin wave ``2 pi u0^2 / g`` gets ``kelvin_panels`` panels (at most
    :data:`KELVIN_REFINEMENT_MAX` times finer than the ring waves need).  Below ``tau = 1/4``
    the ring waves reach ahead and dominate; the Kelvin waves are left to the scheme."""
    if not speed or not opts.kelvin_panels:
        return short
    kelvin = 2.0 * math.pi * speed ** 2 / gravity * opts.panels_per_wavelength \
        / opts.kelvin_panels
    limited = np.maximum(np.minimum(short, kelvin), short / KELVIN_REFINEMENT_MAX)
    return np.where(speed * np.asarray(omega) / gravity > 0.25, limited, short)


def _speed(speed_m_s) -> float:
    speed = finite_number(speed_m_s, "speed_m_s")
    if speed < 0.0:
        raise InputError("speed_m_s", "must not be negative (the ships advance in +x)")
    return speed


def _headings(headings) -> np.ndarray:
    try:
        beta = np.atleast_1d(np.array(headings, dtype=float)).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise InputError("headings", "must be angles, rad") from exc
    if beta.size == 0 or not np.isfinite(beta).all():
        raise InputError("headings", "must be one or more finite angles, rad")
    return beta


def _resolve(free_surface, radiation_condition, speed: float = 0.0
             ) -> tuple[FreeSurfaceOptions, str]:
    """Options and radiation condition with their defaults filled in (module notes)."""
    opts = FreeSurfaceOptions() if free_surface is None else free_surface
    if not isinstance(opts, FreeSurfaceOptions):
        raise InputError("free_surface", "must be a FreeSurfaceOptions")
    condition = radiation_condition
    if condition is None:
        condition = "doppler" if speed else \
            "eigenfunction" if opts.shape == "circle" else "sommerfeld"
    if condition not in RADIATION_CONDITIONS:
        raise InputError("radiation_condition", f"must be one of {list(RADIATION_CONDITIONS)} "
                         f"(got {condition!r})")
    if condition == "nakos" and not speed:
        raise InputError("radiation_condition", "'nakos' is an upstream condition: it needs "
                         "forward speed (and eq 9's speed terms)")
    if speed and condition not in SPEED_CONDITIONS:
        raise InputError("radiation_condition", f"with forward speed must be one of "
                         f"{list(SPEED_CONDITIONS)} (the eigenfunction map is exact at zero "
                         f"speed only; got {condition!r})")
    if condition == "eigenfunction" and opts.shape != "circle":
        raise InputError("radiation_condition", "'eigenfunction' needs a circular control "
                         "surface (free_surface.shape = 'circle')")
    if opts.margin_wavelengths is None:
        margin = 0.0 if condition == "eigenfunction" else 0.5 if speed else 1.0
        opts = replace(opts, margin_wavelengths=margin)
    return opts, condition


# ====================================================================== results
@dataclass(frozen=True, eq=False)
class WaveBand:
    """One mesh of the fluid domain and the frequencies solved on it.

    Attributes
    ----------
    index : ndarray of int
        Positions of the band's frequencies in :attr:`WaveSolution.omega`.
    domain : FreeSurfaceMesh
        The free surface and control surface.
    depth_m : float
        Depth of the seabed image (``D`` for deep water), m.
    panels : PanelMesh
        All the unknowns' panels: bodies, then free surface (raised for ``"source"``), then
        control surface.
    n_body, n_free, n_control : int
    wavenumber : ndarray, shape (nf,)
        rad/m.
    unknowns : ndarray of complex, shape (nf, n_panels, 6 nb + nh)
        Per frequency and problem (radiation per unit velocity, then diffraction per unit
        wave amplitude): the potential at the collocation points (``"direct"``) or the source
        strengths (``"source"``).
    normal_velocity : ndarray of complex, shape (nf, n_body, 6 nb + nh)
        The body condition ``d phi/dn`` of each problem.
    seconds_influence : float
        Time to build the influence matrices, s.
    seconds_per_frequency : float
        Mean time to form and solve the system of one frequency, s.
    free_surface_operators : tuple of scipy.sparse matrices, optional
        With forward speed, the upwind ``(D_x, D_xx)`` on the free surface (eq 40) and the
        upstream edge where eq 43 replaces them (``"nakos"``; else None).
    """

    index: np.ndarray
    domain: FreeSurfaceMesh
    depth_m: float
    panels: PanelMesh
    n_body: int
    n_free: int
    n_control: int
    wavenumber: np.ndarray
    unknowns: np.ndarray
    normal_velocity: np.ndarray
    seconds_influence: float
    seconds_per_frequency: float
    free_surface_operators: tuple | None = None

    @property
    def n_panels(self) -> int:
        return self.n_body + self.n_free + self.n_control


@dataclass(frozen=True, eq=False)
class WaveSolution:
    """Solved radiation and diffraction problems: coefficients and what made them.

    Attributes
    ----------
    coefficients : WaveCoefficients
    bodies : PanelMesh
    bands : tuple of WaveBand
    formulation : str
    radiation_condition : str
    depth_m : float or None
    body_potential : ndarray of complex, shape (nw, n_body, 6 nb + nh)
        Potentials at the body panels' centroids: radiation per unit velocity (m^2/s per m/s),
        diffraction per unit wave amplitude (m^2/s per m).
    modes : ndarray, shape (n_body, 6 nb)
        Generalised normals of the rigid-body modes.
    timings : dict
        ``"panels"``, ``"influence_s"`` and ``"per_frequency_s"`` of each band.
    """

    coefficients: WaveCoefficients
    bodies: PanelMesh
    bands: tuple
    formulation: str
    radiation_condition: str
    depth_m: float | None
    body_potential: np.ndarray
    modes: np.ndarray
    timings: dict = field(default_factory=dict)

    @property
    def omega(self) -> np.ndarray:
        return self.coefficients.omega

    @property
    def headings(self) -> np.ndarray:
        return self.coefficients.headings


# ====================================================================== entry points
def solve_waves(bodies, omegas, headings=(0.0,), depth_m: float | None = None, **kwargs
                ) -> WaveCoefficients:
    """Added mass, damping and wave excitation of one or two bodies at zero speed.

    :func:`solve_wave_problems` (same parameters) returning only its coefficients.

    Returns
    -------
    WaveCoefficients
    """
    return solve_wave_problems(bodies, omegas, headings, depth_m, **kwargs).coefficients


def solve_wave_problems(bodies, omegas, headings=(0.0,), depth_m: float | None = None, *,
                        free_surface: FreeSurfaceOptions | None = None,
                        rho: float = SEAWATER_DENSITY_KG_M3, gravity: float = GRAVITY_M_S2,
                        reference_points=None, formulation: str = "direct",
                        radiation_condition: str | None = None,
                        memory_limit_bytes: float = MEMORY_LIMIT_BYTES,
                        speed_m_s: float = 0.0, speed_pressure: str = "direct",
                        free_surface_speed: bool = True,
                        progress: Callable[[int, int], None] | None = None) -> WaveSolution:
    """Solve the radiation and diffraction problems, at zero or forward speed (module notes).

    Parameters
    ----------
    bodies : PanelMesh or sequence of PanelMesh
        Wetted surfaces of one or two surface-piercing bodies (several meshes are merged, in
        order, :meth:`PanelMesh.merged`; their names label the modes ``"name__heave"`` ...).
        A body may stand on the seabed (open there).
    omegas : array_like
        Frequencies of oscillation, rad/s (> 0, distinct; solved and returned in increasing
        order): the wave frequencies at zero speed, the encounter frequencies ``omega_e`` with
        forward speed (each heading's wave frequency follows, :func:`~solver.panel.forward.
        wave_frequency`, in ``coefficients.wave_omega``).
    headings : array_like
        Wave directions ``beta``, rad (``pi`` head seas, :mod:`solver.panel.coefficients`);
        with forward speed head to beam seas (``cos beta <= 0``).
    depth_m : float, optional
        Water depth ``h``, m; None for deep water (module notes).
    free_surface : FreeSurfaceOptions, optional
        Meshing of the free surface and control surface; with ``margin_wavelengths`` unset,
        the control surface stands half the bodies' size away with the eigenfunction
        condition, a wavelength away with a local one.
    rho : float
        Water density, kg/m^3.
    gravity : float
        m/s^2.
    reference_points : array_like, shape (3,) or (nb, 3), optional
        Each body's centre of rotation, m; default the origin.
    formulation : {"direct", "source"}
    radiation_condition : {"eigenfunction", "sommerfeld", "cylindrical", "doppler"}, optional
        Default ``"eigenfunction"`` on a circle, ``"sommerfeld"`` (eq 27) on a rectangle at
        zero speed; ``"doppler"`` (eq 25-26) with forward speed.
    memory_limit_bytes : float
        Refuse meshes whose dense matrices need more (default 16 GiB).
    speed_m_s : float
        Common forward speed ``u0`` of the bodies in +x, m/s (>= 0): body condition with the
        m-terms (eq 4-8), free-surface condition eq 9 with upwind differences (eq 40),
        pressure eq 28 (module notes, :mod:`solver.panel.forward`); in the source
        formulation ``free_surface.kelvin_panels`` must be at least 12.
    speed_pressure : {"direct", "tuck"}
        How the ``u0 phi_x`` part of the pressure (eq 28) enters the forces: ``"direct"``, the
        Yuan, Incecik & Day's (2014) eq 32, ``phi_x`` on the hull
        (:func:`~solver.panel.forward.surface_gradient_x`); ``"tuck"``, Ogilvie & Tuck's theorem as
        strip theory (Salvesen, Tuck & Faltinsen 1970) uses it,
        ``int u0 phi_x n_i dS = u0 int phi m_i dS`` with the m-terms of eq 8 and the waterline
        integral dropped -- exact for a basis flow tangent to the hull, a slender-body approximation
        for the uniform stream (they differ where the hull's ends are full).
    free_surface_speed : bool
        With forward speed, keep eq 9's speed terms (default).  False leaves eq 9 at the
        encounter frequency only, ``g phi_z - omega_e^2 phi = 0`` -- the approximation of
        zero-speed Green-function codes with forward speed (Capytaine's ``forward_speed``:
        encounter frequency, m-terms and ``u0 phi_x`` in the pressure), for comparison; the
        radiation conditions are then those of zero speed at ``omega_e``.
    progress : callable(done, total), optional
        Called after each frequency.

    Returns
    -------
    WaveSolution

    Raises
    ------
    InputError
        Bad input, or ``free_surface`` when a mesh's matrices would exceed
        ``memory_limit_bytes``.
    """
    mesh = _merge(bodies)
    omega = _frequencies(omegas)
    beta = _headings(headings)
    speed = _speed(speed_m_s)
    depth = positive(depth_m, "depth_m", optional=True)
    density = positive(rho, "rho")
    g = positive(gravity, "gravity")
    if formulation not in FORMULATIONS:
        raise InputError("formulation", f"must be one of {list(FORMULATIONS)} "
                         f"(got {formulation!r})")
    if speed_pressure not in ("direct", "tuck"):
        raise InputError("speed_pressure", f"must be 'direct' or 'tuck' (got {speed_pressure!r})")
    ring_speed = speed if free_surface_speed else 0.0
    opts, condition_name = _resolve(free_surface, radiation_condition, ring_speed)
    if ring_speed and formulation == "source" and opts.kelvin_panels < SOURCE_KELVIN_PANELS:
        raise InputError("free_surface.kelvin_panels", f"the source formulation with forward "
                         f"speed needs the Kelvin waves resolved: at least "
                         f"{SOURCE_KELVIN_PANELS:g} panels per Kelvin wavelength (got "
                         f"{opts.kelvin_panels:g}); its raised sources cannot carry the short "
                         "waves astern (module notes)")
    refs = _reference_points(reference_points, mesh.n_bodies)
    plans = plan_wave_meshes(mesh, omega, depth, free_surface=opts,
                             radiation_condition=condition_name, gravity=g,
                             memory_limit_bytes=memory_limit_bytes, speed_m_s=speed,
                             headings=beta, free_surface_speed=free_surface_speed)

    modes = mesh.rigid_body_modes(refs)
    m_modes = m_terms(mesh) if speed else None
    n_modes, nh, nw = modes.shape[1], beta.size, omega.size
    added = np.zeros((nw, n_modes, n_modes))
    damping = np.zeros((nw, n_modes, n_modes))
    fk = np.zeros((nw, nh, n_modes), dtype=complex)
    diffraction = np.zeros((nw, nh, n_modes), dtype=complex)
    wavenumber = np.zeros((nw, nh))
    wave_omega = np.zeros((nw, nh))
    body_potential = np.zeros((nw, mesh.n_panels, n_modes + nh), dtype=complex)
    weights = modes * mesh.areas[:, None]                 # n_i dS
    bands = []
    done = 0
    for plan in plans:
        index, domain, band_depth = plan.index, plan.domain, plan.depth_m
        system = _System(mesh, domain, band_depth, formulation, speed, ring_speed,
                         nakos=condition_name == "nakos")
        unknowns = np.zeros((index.size, system.n, n_modes + nh), dtype=complex)
        normal_velocity = np.zeros((index.size, mesh.n_panels, n_modes + nh), dtype=complex)
        start = time.perf_counter()
        for f, w in enumerate(plan.omega):
            k = float(plan.wavenumber[f])
            w0 = np.array([wave_frequency(w, speed, b, band_depth, g) for b in beta])
            k0 = np.array([k if w0b == w else finite_depth_wavenumber(w0b, band_depth, g)
                           for w0b in w0])
            phi0, grad0 = _incident(mesh.centroids, w0, k0, beta, band_depth, g)
            radiation = modes if not speed else modes + (1j * speed / w) * m_modes
            q = np.concatenate([radiation, -np.einsum("phj,pj->ph", grad0, mesh.normals)],
                               axis=1)
            condition = radiation_condition_operator(domain, w, k, band_depth, condition_name,
                                                     g, ring_speed)
            x, phi_body = system.solve(q, w, g, condition)
            unknowns[f] = x
            normal_velocity[f] = q
            i = index[f]
            body_potential[i] = phi_body
            # eq 28-34: p = rho (i omega phi + u0 phi_x), F = -int p n dS
            pressure = 1j * w * phi_body
            if speed and speed_pressure == "direct":
                pressure = pressure + speed * system.x_derivative(x, phi_body, q)
            integral = weights.T @ pressure[:, :n_modes]        # (i, j): int P_j n_i dS
            scattered = pressure[:, n_modes:].T @ weights          # (h, i)
            if speed and speed_pressure == "tuck":
                m_weights = m_modes * mesh.areas[:, None]
                integral = integral + speed * (m_weights.T @ phi_body[:, :n_modes])
                scattered = scattered + speed * (phi_body[:, n_modes:].T @ m_weights)
            # F_i = -(-i omega eta_j) rho integral = (omega^2 A + i omega B) eta_j
            added[i] = -density * (integral / (1j * w)).real
            damping[i] = density * integral.real
            fk[i] = (-1j * density * w0[:, None]) * (phi0.T @ weights)
            diffraction[i] = -density * scattered
            wavenumber[i] = k0
            wave_omega[i] = w0
            done += 1
            if progress is not None:
                progress(done, nw)
        per_frequency = (time.perf_counter() - start) / index.size
        bands.append(WaveBand(index, domain, band_depth, system.panels, mesh.n_panels,
                              domain.free_surface.n_panels, domain.control_surface.n_panels,
                              plan.wavenumber, unknowns, normal_velocity,
                              system.seconds_influence, per_frequency,
                              system.operators if ring_speed else None))
    coefficients = WaveCoefficients(
        omega=omega, wave_omega=wave_omega, headings=beta,
        dofs=mesh.dof_names, body_names=mesh.body_names, added_mass=added, damping=damping,
        froude_krylov=fk, diffraction=diffraction, reference_points=refs, rho=density,
        gravity=g, depth_m=depth, speed_m_s=speed, wavenumber=wavenumber,
        method=_describe(mesh, bands, formulation, condition_name, depth, speed,
                         free_surface_speed))
    timings = {"panels": [b.n_panels for b in bands],
               "influence_s": [b.seconds_influence for b in bands],
               "per_frequency_s": [b.seconds_per_frequency for b in bands]}
    return WaveSolution(coefficients, mesh, tuple(bands), formulation, condition_name,
                        depth, body_potential, modes, timings)


def _incident(points, omega0: np.ndarray, k0: np.ndarray, headings: np.ndarray, depth: float,
              gravity: float):
    """Incident potentials (n, nh) and gradients (n, nh, 3) of each heading's wave frequency."""
    if np.all(omega0 == omega0[0]):
        return (incident_potential(points, omega0[0], k0[0], headings, depth, gravity),
                incident_gradient(points, omega0[0], k0[0], headings, depth, gravity))
    phi = np.concatenate([incident_potential(points, w, k, [b], depth, gravity)
                          for w, k, b in zip(omega0, k0, headings, strict=True)], axis=1)
    grad = np.concatenate([incident_gradient(points, w, k, [b], depth, gravity)
                           for w, k, b in zip(omega0, k0, headings, strict=True)], axis=1)
    return phi, grad


class _System:
    """The influence matrices of one mesh and the per-frequency solve.

    With forward speed (direct formulation) it also keeps the free surface's source influence
    times the upwind operators, ``S_F D_x`` and ``S_F D_xx`` (frequency-independent: eq 9's
    operator is ``C_F = -(omega^2 - 2 i omega u0 D_x - u0^2 D_xx) / g``), and the hull's
    x-derivative operator for the pressure eq 28.
    """

    def __init__(self, bodies: PanelMesh, domain: FreeSurfaceMesh, depth: float,
                 formulation: str, speed: float = 0.0, free_surface_speed: float = 0.0,
                 nakos: bool = False):
        nb, nf, nc = bodies.n_panels, domain.free_surface.n_panels, \
            domain.control_surface.n_panels
        self.n = nb + nf + nc
        self.nb, self.nf, self.nc = nb, nf, nc
        self.formulation = formulation
        free = domain.raised_panels() if formulation == "source" else domain.free_surface
        self.panels = _combine(bodies, free, domain.control_surface)
        images = ImageSystem(None, depth_m=depth)
        start = time.perf_counter()
        points = np.concatenate([bodies.centroids, domain.free_surface.centroids,
                                 domain.control_surface.centroids])
        if formulation == "direct":
            influence = influence_matrices(self.panels, points, images=images,
                                           self_panel=np.arange(self.n), velocity=False,
                                           dipole=True)
            self.potential = influence.potential
            base = np.negative(influence.dipole)
            del influence
            base[np.diag_indices_from(base)] += 2.0 * math.pi
        else:
            up = np.zeros((nf, 3))
            up[:, 2] = 1.0
            normals = np.concatenate([bodies.normals, up, domain.control_surface.normals])
            own = np.concatenate([np.arange(nb), np.full(nf, -1), nb + nf + np.arange(nc)])
            influence = influence_matrices(self.panels, points, images=images, self_panel=own,
                                           normals=normals, velocity=bool(speed))
            self.potential = influence.potential
            base = influence.normal_derivative(side=1)   # d/dn; d/dz on the free surface
            if speed:
                # phi_x = S_x sigma at the hull and free-surface points (s. 4: analytic, Hess
                # & Smith), on a hull panel's fluid side: the sheet's jump -2 pi n_x sigma
                self.source_dx = np.array(influence.velocity[0, :nb + nf])
                body_rows = np.arange(nb)
                self.source_dx[body_rows, body_rows] -= 2.0 * math.pi * bodies.normals[:, 0]
            del influence
        self.base = base
        self.speed = free_surface_speed           # of eq 9's speed terms
        self.edge = None
        if free_surface_speed:
            d_x, d_xx = upwind_operators(domain.free_surface, free_surface_speed)
            if nakos:                              # eq 43 replaces the differences there
                self.edge = upstream_edge(domain.free_surface, domain.outer_m,
                                          free_surface_speed)
                keep = np.ones(nf)
                keep[self.edge] = 0.0
                d_x, d_xx = diags(keep) @ d_x, diags(keep) @ d_xx
            if formulation == "direct":            # S_F D_x, S_F D_xx
                s_free = self.potential[:, nb:nb + nf]
                self.s_dx = np.asarray((d_x.T @ s_free.T).T)
                self.s_dxx = np.asarray((d_xx.T @ s_free.T).T)
            else:                                  # rows: phi_x = S_x sigma, D_xx S_F sigma
                self.s_dx = self.source_dx[nb:nb + nf]
                if self.edge is not None:
                    self.s_dx = np.asarray(diags(keep) @ self.s_dx)
                self.s_dxx = np.asarray(d_xx @ self.potential[nb:nb + nf])
            self.operators = (d_x, d_xx, self.edge)
        if speed:
            self.body_dx = surface_gradient_x(bodies)
            self.body_nx = bodies.normals[:, 0:1]
        self.seconds_influence = time.perf_counter() - start

    def x_derivative(self, unknowns: np.ndarray, phi_body: np.ndarray, q: np.ndarray
                     ) -> np.ndarray:
        """``d phi/dx`` at the hull's centroids: from the potentials and the body conditions
        (direct), or analytic from the source strengths (source)."""
        if self.formulation == "source":
            return self.source_dx[:self.nb] @ unknowns
        return self.body_dx @ phi_body + self.body_nx * q

    def solve(self, q: np.ndarray, omega: float, gravity: float, condition):
        """Unknowns (n, n_rhs) and body potentials (nb, n_rhs) for body conditions q (nb, n_rhs).

        Eq 9 on the free surface at frequency ``omega`` (with the speed of the system),
        ``condition`` (diagonal vector or :class:`EigenfunctionCondition`) on the control
        surface.
        """
        nb, nf = self.nb, self.nf
        free = slice(nb, nb + nf)
        control = slice(nb + nf, self.n)
        s = self.potential
        c_free = free_surface_condition(omega, gravity)
        matrix = self.base.astype(complex)
        eigen = isinstance(condition, EigenfunctionCondition)
        if self.formulation == "direct":
            # 2 pi phi - D phi + S_F C_F phi_F + S_C C_C phi_C = -S_B q
            matrix[:, free] += c_free * s[:, free]
            if self.speed:
                u = self.speed
                matrix[:, free] += (2j * omega * u / gravity) * self.s_dx + \
                    (u * u / gravity) * self.s_dxx
                if self.edge is not None:          # eq 43: -4 omega^2 / g in all
                    matrix[:, nb + self.edge] += (-3.0 * omega * omega / gravity) * \
                        s[:, nb + self.edge]
            if eigen:
                matrix[:, control] += condition.left_multiply(s[:, control])
            else:
                matrix[:, control] += s[:, control] * condition[None, :]
            rhs = -(s[:, :nb] @ q)
        else:
            # body: dS/dn sigma = q; free surface: phi_z + C_F phi = 0 (eq 9: with speed
            # + (2 i omega u0 phi_x + u0^2 phi_xx) / g); control: phi_n - C phi
            matrix[free] += c_free * s[free]
            if self.speed:
                u = self.speed
                matrix[free] += (2j * omega * u / gravity) * self.s_dx + \
                    (u * u / gravity) * self.s_dxx
                if self.edge is not None:          # eq 43: -4 omega^2 / g in all
                    matrix[nb + self.edge] += (-3.0 * omega * omega / gravity) * \
                        s[nb + self.edge]
            if eigen:
                matrix[control] -= condition.right_multiply(s[control])
            else:
                matrix[control] -= condition[:, None] * s[control]
            rhs = np.zeros((self.n, q.shape[1]), dtype=complex)
            rhs[:nb] = q
        factor = lu_factor(matrix.T, overwrite_a=True, check_finite=False)  # M^T, in place
        x = lu_solve(factor, rhs, trans=1, check_finite=False)
        phi_body = x[:nb] if self.formulation == "direct" else s[:nb] @ x
        return x, phi_body


def _combine(bodies: PanelMesh, free: PanelMesh, control: PanelMesh) -> PanelMesh:
    """One mesh of all the panels: bodies, free surface, control surface."""
    parts = (bodies, free, control)
    offsets = np.cumsum([0] + [p.n_vertices for p in parts])
    vertices = np.concatenate([p.vertices for p in parts])
    faces = np.concatenate([p.faces + o for p, o in zip(parts, offsets[:-1], strict=True)])
    nb = bodies.n_bodies
    body_index = np.concatenate([bodies.body_index, np.full(free.n_panels, nb),
                                 np.full(control.n_panels, nb + 1)])
    names = bodies.body_names + ("__free_surface__", "__control_surface__")
    return PanelMesh(vertices, faces, "fluid domain", body_index, names)


def _merge(bodies) -> PanelMesh:
    if isinstance(bodies, PanelMesh):
        return bodies
    if isinstance(bodies, Sequence) and bodies and all(isinstance(b, PanelMesh) for b in bodies):
        mesh = bodies[0]
        for other in bodies[1:]:
            mesh = mesh.merged(other)
        return mesh
    raise InputError("bodies", "must be a PanelMesh or a sequence of PanelMesh")


def _frequencies(omegas) -> np.ndarray:
    try:
        omega = np.array(omegas, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise InputError("omegas", "must be numbers, rad/s") from exc
    if omega.size == 0 or not np.isfinite(omega).all() or (omega <= 0.0).any():
        raise InputError("omegas", "must be one or more positive frequencies, rad/s")
    low, high = FREQUENCY_RANGE_RAD_S
    outside = np.flatnonzero((omega < low) | (omega > high))
    if outside.size:
        raise InputError(f"omegas[{outside[0]}]", f"must lie in [{low:g}, {high:g}] rad/s (got "
                         f"{omega[outside[0]]:g}): wavelengths from centimetres to "
                         "thousands of kilometres")
    omega = np.sort(omega)
    if (np.diff(omega) <= 0.0).any():
        raise InputError("omegas", "must be distinct")
    return omega


def _bands(lam: np.ndarray, ratio: float):
    """Index arrays of consecutive frequencies whose wavelengths ``lam`` differ by at most
    ``ratio``."""
    start = 0
    for i in range(1, lam.size + 1):
        if i == lam.size or max(lam[start:i + 1]) / min(lam[start:i + 1]) > \
                ratio * (1.0 + 1e-12):
            yield np.arange(start, i)
            start = i


def _describe(mesh, bands, formulation, condition, depth, speed=0.0,
              free_surface_speed=True) -> str:
    def span(values):
        return f"{min(values)}" if min(values) == max(values) else \
            f"{min(values)}-{max(values)}"
    water = "deep water" if depth is None else f"depth {depth:g} m"
    cond = {"sommerfeld": "Sommerfeld condition eq 27",
            "cylindrical": "Sommerfeld condition with cylindrical spreading",
            "eigenfunction": "eigenfunction (exact) radiation condition",
            "doppler": "Doppler-shifted radiation condition eq 25-26",
            "doppler-rest": "Doppler-shifted radiation condition eq 25-26 (wall on S_c2)",
            "nakos": "Nakos's upstream condition eq 43 (no condition on the control surface)",
            }[condition]
    at = "zero speed" if not speed else \
        f"forward speed {speed:g} m/s (m-terms eq 8, upwind free surface eq 9/40)" \
        if free_surface_speed else \
        f"forward speed {speed:g} m/s (m-terms eq 8; eq 9 at the encounter frequency only)"
    return (f"Rankine panel method (Yuan, Incecik & Day 2014) at {at}, {formulation} formulation, "
            f"{cond}; {mesh.n_panels} body, {span([b.n_free for b in bands])} free-surface "
            f"and {span([b.n_control for b in bands])} control-surface panels in "
            f"{len(bands)} mesh(es); {water}")


# ====================================================================== checks and fields
def haskind_excitation(solution: WaveSolution) -> np.ndarray:
    """Wave excitation from the radiation potentials (the Haskind relation).

    ``X_i = -i omega rho sum_bodies int (phi_0 d psi_i/dn - psi_i d phi_0/dn) dS``, ``psi_i``
    the potential of unit velocity in mode ``i`` (``d psi_i/dn = n_i`` on its body, 0 on the
    other, normals into the fluid); equal to the Froude-Krylov plus diffraction force because
    ``int (phi_7 d psi_i/dn - psi_i d phi_7/dn) dS = 0`` (Green's identity: both satisfy the
    free-surface, seabed and radiation conditions), and ``d phi_7/dn = -d phi_0/dn``.

    Returns
    -------
    ndarray of complex, shape (nw, nh, 6 nb)
        N/m, N (per unit wave amplitude).
    """
    c = solution.coefficients
    if c.speed_m_s:
        raise InputError("solution", "the Haskind relation as written holds at zero speed "
                         "(with forward speed it needs the reversed-flow potentials)")
    mesh = solution.bodies
    n_modes = solution.modes.shape[1]
    out = np.zeros((c.omega.size, c.headings.size, n_modes), dtype=complex)
    areas = mesh.areas[:, None]
    for band in solution.bands:
        for f, i in enumerate(band.index):
            w, k = c.omega[i], band.wavenumber[f]
            phi0 = incident_potential(mesh.centroids, w, k, c.headings, band.depth_m, c.gravity)
            grad = incident_gradient(mesh.centroids, w, k, c.headings, band.depth_m, c.gravity)
            dphi0 = np.einsum("phj,pj->ph", grad, mesh.normals)
            psi = solution.body_potential[i][:, :n_modes]
            integral = (phi0 * areas).T @ solution.modes - (dphi0 * areas).T @ psi
            out[i] = -1j * w * c.rho * integral
    return out


def wave_elevation(solution: WaveSolution, points, motions=None, *, incident: bool = True,
                   diffracted: bool = True) -> np.ndarray:
    """Complex wave elevation on ``z = 0``: incident, diffracted and radiated waves.

    Yuan, Incecik & Day 2014 eq 37: ``zeta = (i omega phi + u0 phi_x) / g`` (the sign of
    ``u0 phi_x`` as eq 9 and 28 have it, :mod:`solver.panel.forward`) with ``phi = phi_0 + phi_7 +
    sum_j (-i omega eta_j) psi_j`` per unit wave amplitude, ``omega`` the encounter frequency; with
    forward speed ``phi_x`` is the central difference of the potentials a hundredth of a panel
    either side (the incident wave's exactly: its elevation is ``exp(i k (x cos beta + y sin
    beta))``).  In the direct formulation the
    potential at a point ``x`` of the free surface is ``(1/(2 pi)) [sum_j D_xj phi_j - sum_j
    S_xj (d phi/dn)_j]`` (Green's identity on the boundary, which at a collocation point gives
    back the solved value), in the source formulation ``sum_j S_xj sigma_j``.

    Parameters
    ----------
    solution : WaveSolution
    points : array_like, shape (n, 2) or (n, 3)
        Horizontal positions (a third coordinate must be 0), m.
    motions : array_like of complex, shape (nw, nh, 6 nb), optional
        Motion amplitudes per unit wave amplitude (m/m, rad/m) at each frequency and heading;
        None leaves out the radiated waves (bodies held fixed).
    incident, diffracted : bool
        Include the incident and the diffracted waves.

    Returns
    -------
    ndarray of complex, shape (nw, nh, n)
        Elevation per unit wave amplitude; NaN at points off a band's free surface (inside a
        waterplane or beyond the control surface).
    """
    c = solution.coefficients
    try:
        p = np.array(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError("points", "must be an (n, 2) or (n, 3) array of numbers, m") from exc
    p = p.reshape(1, -1) if p.ndim == 1 else p
    if p.ndim != 2 or p.shape[1] not in (2, 3) or not np.isfinite(p).all():
        raise InputError("points", "must be an (n, 2) or (n, 3) array of finite numbers, m")
    if p.shape[1] == 3:
        if np.abs(p[:, 2]).max() > 1e-9 * max(1.0, float(np.abs(p).max())):
            raise InputError("points", "must lie on the free surface z = 0")
        p = p[:, :2]
    xyz = np.concatenate([p, np.zeros((p.shape[0], 1))], axis=1)
    n_modes = solution.modes.shape[1]
    nw, nh = c.omega.size, c.headings.size
    eta = None
    if motions is not None:
        eta = np.asarray(motions, dtype=complex)
        if eta.shape != (nw, nh, n_modes):
            raise InputError("motions", f"must have shape {(nw, nh, n_modes)}")
    out = np.full((nw, nh, p.shape[0]), np.nan, dtype=complex)
    u = c.speed_m_s
    for band in solution.bands:
        on = free_surface_panel_of(band.domain.free_surface, p)
        idx = np.flatnonzero(on >= 0)
        points = xyz[idx]
        if u:
            step = np.zeros((idx.size, 3))
            step[:, 0] = 0.01 * np.sqrt(band.domain.free_surface.areas[on[idx]])
            points = np.concatenate([xyz[idx], xyz[idx] + step, xyz[idx] - step])
        potentials = _field_potentials(solution, band, points)
        for f, i in enumerate(band.index):
            w = c.omega[i]
            zeta = np.zeros((idx.size, nh), dtype=complex)
            if incident:
                phase = c.wavenumber[i][None, :] * (
                    xyz[idx, 0:1] * np.cos(c.headings)[None, :] +
                    xyz[idx, 1:2] * np.sin(c.headings)[None, :])
                zeta += np.exp(1j * phase)
            if diffracted or eta is not None:
                phi = potentials(f)                      # (n_points, 6 nb + nh)
                total = np.zeros((phi.shape[0], nh), dtype=complex)
                if diffracted:
                    total += phi[:, n_modes:]
                if eta is not None:
                    total += (-1j * w) * phi[:, :n_modes] @ eta[i].T
                n = idx.size
                pressure = 1j * w * total[:n]
                if u:
                    pressure += u * (total[n:2 * n] - total[2 * n:]) / (2.0 * step[:, 0:1])
                zeta += pressure / c.gravity
            out[i][:, idx] = zeta.T
    return out


def _field_potentials(solution: WaveSolution, band: WaveBand, xyz: np.ndarray):
    """A function f -> potentials (n, 6 nb + nh) at free-surface points of one band."""
    if xyz.shape[0] == 0:
        return lambda f: np.zeros((0, band.unknowns.shape[2]), dtype=complex)
    images = ImageSystem(None, depth_m=band.depth_m)
    c = solution.coefficients
    if solution.formulation == "source":
        s = influence_matrices(band.panels, xyz, images=images, velocity=False).potential
        return lambda f: s @ band.unknowns[f]
    influence = influence_matrices(band.panels, xyz, images=images, velocity=False,
                                   dipole=True)
    nb, nf = band.n_body, band.n_free
    s, d = influence.potential, np.array(influence.dipole)
    # the free-surface panels lie in the points' plane: no solid angle (a point on a panel's
    # edge would otherwise see the panel's limit from one side)
    d[:, nb:nb + nf] = 0.0

    def potentials(f):
        w, k = c.omega[band.index[f]], band.wavenumber[f]
        x = band.unknowns[f]
        dn = np.empty_like(x)
        dn[:nb] = band.normal_velocity[f]
        phi_free = x[nb:nb + nf]
        dn[nb:nb + nf] = free_surface_condition(w, c.gravity) * phi_free
        if band.free_surface_operators is not None:
            u = c.speed_m_s
            d_x, d_xx, edge = band.free_surface_operators
            dn[nb:nb + nf] += ((2j * w * u) * (d_x @ phi_free) + u * u * (d_xx @ phi_free)
                               ) / c.gravity
            if edge is not None:
                dn[nb + edge] += (-3.0 * w * w / c.gravity) * phi_free[edge]
        # the condition solved with: of the ring waves' speed (0 without eq 9's speed terms)
        ring_speed = c.speed_m_s if band.free_surface_operators is not None else 0.0
        condition = radiation_condition_operator(band.domain, w, k, band.depth_m,
                                                 solution.radiation_condition, c.gravity,
                                                 ring_speed)
        dn[nb + nf:] = _apply_condition(condition, x[nb + nf:])
        return (d @ x - s @ dn) / (2.0 * math.pi)
    return potentials
